#pragma once
// The closed formulas behind the fixtures written by tests/reference/data_libero_fixtures.py (h5py) and
// tests/reference/data_lerobot_fixtures.mjs (DuckDB + ffmpeg). Keep in sync with those scripts.
#include <cmath>
#include <cstdint>
#include <string>

namespace rynn::data::fixture {

// ---- LIBERO (h5py): demo index d, frame t; images 16x16 ----
constexpr int kLiberoHW = 16;
inline int64_t libero_length(int d) { return 6 + d; }
inline double libero_action(int d, int t, int k) { return double((t * 7 + k * 3 + d) % 19) / 9.0 - 1.0; }
inline double libero_ee_pos(int d, int t, int k) { return 0.1 * k + 0.01 * t + 0.001 * d; }
inline double libero_ee_ori(int d, int t, int k) { return 0.5 - 0.05 * k - 0.02 * t; }
inline double libero_gripper(int d, int t, int j) { return 0.02 * (t % 3) * (j == 0 ? 1.0 : -1.0); }
inline double libero_joint(int d, int t, int k) { return 0.1 * k - 0.03 * t + 0.002 * d; }
inline double libero_sim_state(int d, int t, int k) { return t + k / 8.0 + d * 100.0; }
// Upright pixel (top row first), as the policy sees it; the file stores img[::-1, ::-1].
inline uint8_t libero_front(int d, int t, int y, int x, int c) { return uint8_t((t * 31 + y * 7 + x * 3 + c * 11 + d * 5) % 256); }
inline uint8_t libero_wrist(int d, int t, int y, int x, int c) { return uint8_t((t * 17 + y * 5 + x * 13 + c * 29 + d * 3) % 256); }
inline const char* kLiberoInstruction = "put the bowl on the plate";

// ---- parquet files (DuckDB): row i of 4500, row groups of 2048 ----
constexpr int64_t kParquetRows = 4500;
inline int64_t pq_i32(int64_t i) { return (i * 7) % 1000 - 500; }
inline float pq_f(int64_t i) { return float(double((i * 13) % 97) / 8.0); }
inline double pq_d(int64_t i) { return double(i) / 1000.0; }
inline std::string pq_s(int64_t i) { return "row" + std::to_string(i % 17); }
inline bool pq_l_null(int64_t i) { return i % 11 == 0; }
inline int pq_l_len(int64_t i) { return int(i % 4); }
inline float pq_l(int64_t i, int j) { return float(double(i) + 0.25 * j); }
inline bool pq_o_null(int64_t i) { return i % 5 == 0; }
inline double pq_o(int64_t i) { return double(i) / 4.0; }

// ---- LeRobot (DuckDB + ffmpeg): global frame g, dim k; 64x64 video ----
constexpr int kVideoHW = 64;
inline float lr_state(int64_t g, int k) { return float(double((g * 5 + k * 11) % 23) * 0.5 - 3.0); }
inline float lr_action(int64_t g, int k) { return float(double((g * 5 + k * 11) % 23) * 0.5 - 3.0 + 0.25); }
// Frame t of an episode whose pattern phase is `phase` (episode e, camera c: phase = e + 2c).
inline double lr_pixel(int t, int y, int x, int c, int phase) {
  return std::trunc(128 + 90 * std::sin(0.15 * x + 0.1 * y + 0.4 * t + c + phase));
}

}  // namespace rynn::data::fixture
