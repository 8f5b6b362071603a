#pragma once
// State/action bin tokenizer: per-dimension statistics, normalise to [-1,1], 256 uniform bins.
//
// Normalise (as the reference): u = clip(2 (x - lo) / (hi - lo + 1e-8) - 1, -1, 1), in double.
// Bins, numpy's digitize convention (the reference calls np.digitize(u, edges) with
// edges = linspace(-1, 1, n_bins), right=False): digitize returns i with edges[i-1] <= u < edges[i],
// so for u in [-1, 1] it gives i in [1, n_bins]. rynn stores bin = i - 1 in [0, n_bins - 1]:
//   bin b < n_bins - 1  <=>  edges[b] <= u < edges[b+1]     (n_bins - 1 intervals of width 2/(n_bins-1))
//   bin n_bins - 1      <=>  u == 1 exactly (the top edge; only reached by clipped / maximal values)
// (The reference's token is action_start + 1 + i; rynn's bin is a bijection of i.)
// Decode (as the reference): centre(b) = (edges[k] + edges[k+1]) / 2 with k = min(b, n_bins - 2), then
// x = (centre + 1) / 2 * (hi - lo + 1e-8) + lo. So |decode(encode(x)) - clip(x)| <= half a bin width,
// i.e. 1/(n_bins-1) in normalised units, (hi - lo + 1e-8) / (2 (n_bins-1)) in raw units.
//
// Statistics: per dimension min/max, or the p_lo/p_hi percentiles (numpy's default "linear"
// interpolation: value at fractional index p/100 * (N-1) of the sorted column). A dimension with
// hi == lo (or hi < lo, or non-finite) is an error: rynn::Error naming the dimension.
// JSON (bins.json, saved next to the tokenizer):
//   {"format": "rynn.bins", "version": 1, "name": "action", "n_bins": 256, "mode": "min_max"|"percentile",
//    "p_lo": 1, "p_hi": 99, "min": [D floats], "max": [D floats]}
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace rynn::tok {

enum class BinStatsMode { kMinMax, kPercentile };

struct BinStatsConfig {
  BinStatsMode mode = BinStatsMode::kMinMax;
  double p_lo = 1.0;  // percentile mode only, in [0, 100]
  double p_hi = 99.0;
};

struct BinStats {
  std::string name;  // "state" or "action": only for messages and the JSON
  BinStatsConfig config;
  std::vector<double> lo, hi;  // (D)
  int dim() const { return int(lo.size()); }
};

// x is (N, D) row-major. `name` labels errors ("action", "state").
BinStats compute_bin_stats(const float* x, int64_t n, int64_t d, const BinStatsConfig& cfg = {},
                           const std::string& name = "values");

class BinTokenizer {
 public:
  // Validates the statistics (hi > lo in every dimension); `source` names the origin in errors.
  explicit BinTokenizer(BinStats stats, int n_bins = 256, const std::string& source = "bin statistics");
  static BinTokenizer load(const std::string& path);
  static BinTokenizer from_json(const nlohmann::json& j, const std::string& source);
  void save(const std::string& path) const;
  nlohmann::json to_json() const;

  int dim() const { return stats_.dim(); }
  int n_bins() const { return n_bins_; }
  const BinStats& stats() const { return stats_; }
  double bin_width() const { return 2.0 / (n_bins_ - 1); }  // normalised units

  double normalise(double x, int d) const;      // clipped to [-1, 1]
  double unnormalise(double u, int d) const;    // inverse of the affine part (no clip)
  int32_t bin_of_normalised(double u) const;    // digitize convention above; u is clipped first
  double centre(int32_t bin) const;             // normalised bin centre

  // x is (D); returns D bins. Non-finite x: rynn::Error.
  std::vector<int32_t> encode(const float* x) const;
  // bins is (D); returns D raw values (bin centres mapped back).
  std::vector<float> decode(const int32_t* bins) const;
  // x is (D); the clipped normalised values, or (centres = true) the centres of their bins.
  std::vector<float> normalised(const float* x, bool centres = false) const;

 private:
  static BinTokenizer from_json_checked(const nlohmann::json& j, const std::string& source);
  BinStats stats_;
  int n_bins_;
  std::vector<double> edges_;  // linspace(-1, 1, n_bins)
};

}  // namespace rynn::tok
