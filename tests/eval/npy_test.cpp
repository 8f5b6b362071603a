// The .npy reader/writer: round trips, numpy-written fixtures, and a clear rynn::Error naming the file for
// every kind of bad input (wrong dtype, rank, order, endianness, truncation, garbage).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

#include "core/check.h"
#include "core/rng.h"
#include "eval/npy.h"

namespace rynn::eval {
namespace {

std::string fixture(const std::string& name) { return std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/eval/" + name; }

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rynn_eval_npy_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string read_bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The message of the rynn::Error that `f` throws ("" if it does not throw one).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Npy, ReadsNumpyFloat64AndFloat32) {
  // fd_a_x.npy: (300, 8) float64; fd_b_x.npy: (120, 32) float32 (written by numpy).
  NpyArray a = read_npy(fixture("fd_a_x.npy"));
  EXPECT_EQ(a.shape, (std::vector<int64_t>{300, 8}));
  EXPECT_FALSE(a.float32);
  EXPECT_EQ(a.shape_str(), "(300, 8)");
  NpyArray b = read_npy(fixture("fd_b_x.npy"));
  EXPECT_EQ(b.shape, (std::vector<int64_t>{120, 32}));
  EXPECT_TRUE(b.float32);
  // 3-D float32 image fixture: (40, 36, 3).
  NpyArray c = read_npy(fixture("float0_a.npy"));
  EXPECT_EQ(c.shape, (std::vector<int64_t>{40, 36, 3}));
  for (double v : c.data) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
}

TEST(Npy, RoundTripsExactly) {
  Rng rng(3);
  Eigen::MatrixXd m(7, 5);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j) m(i, j) = rng.normal() * 1e3;
  const std::string p64 = temp_path("rt64.npy"), p32 = temp_path("rt32.npy");
  write_npy(p64, m);
  write_npy(p32, m, true);
  const Eigen::MatrixXd r64 = read_npy_matrix(p64), r32 = read_npy_matrix(p32);
  EXPECT_EQ((r64 - m).cwiseAbs().maxCoeff(), 0.0);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j) EXPECT_EQ(r32(i, j), double(float(m(i, j))));
  // Row-major: element (2, 3) is value 2*5+3 of the file.
  NpyArray raw = read_npy(p64);
  EXPECT_EQ(raw.data[2 * 5 + 3], m(2, 3));
  // Header padded so the data starts on a 64-byte boundary, as numpy does.
  const std::string bytes = read_bytes(p64);
  EXPECT_EQ((bytes.size() - 7 * 5 * 8) % 64, 0u);
  EXPECT_EQ(bytes.substr(0, 6), std::string("\x93NUMPY", 6));
  // 1-D shape is written as "(n,)" and read back.
  write_npy(p64, {4}, {1, 2, 3, 4});
  EXPECT_EQ(read_npy(p64).shape, (std::vector<int64_t>{4}));
  EXPECT_NE(read_bytes(p64).find("(4,)"), std::string::npos);
  std::remove(p64.c_str());
  std::remove(p32.c_str());
}

TEST(Npy, BadFilesGiveAClearErrorNamingTheFile) {
  struct Case {
    std::string file, needle;
  };
  const std::vector<Case> cases = {
      {"bad_int32.npy", "dtype '<i4' is not supported"},
      {"bad_bigendian.npy", "dtype '>f8' is not supported"},
      {"bad_fortran.npy", "Fortran-order"},
      {"bad_truncated.npy", "truncated: shape (10, 8) float64 needs 640 data bytes, file has 100"},
      {"not_npy.npy", "not a .npy file"},
      {"does_not_exist.npy", "cannot open"},
  };
  for (const auto& c : cases) {
    const std::string path = fixture(c.file);
    const std::string msg = error_of([&] { read_npy(path); });
    EXPECT_NE(msg.find(path + ": "), std::string::npos) << c.file << ": " << msg;
    EXPECT_NE(msg.find(c.needle), std::string::npos) << c.file << ": " << msg;
  }
  // Rank is checked where a matrix is needed.
  for (const std::string f : {"bad_rank3.npy", "bad_rank1.npy"}) {
    const std::string msg = error_of([&] { read_npy_matrix(fixture(f)); });
    EXPECT_NE(msg.find(fixture(f) + ": expected a 2-D array"), std::string::npos) << msg;
  }
  EXPECT_NE(error_of([&] { read_npy_matrix(fixture("bad_rank3.npy")); }).find("(2, 3, 4)"), std::string::npos);
}

// Every prefix of a valid file and random byte corruptions of its header either parse or throw rynn::Error
// (never crash, never another exception). Run under the sanitizers as part of `unit`.
TEST(Npy, TruncationsAndCorruptionsNeverCrash) {
  const std::string good = read_bytes(fixture("bad_rank3.npy"));  // a valid (2, 3, 4) float32 file
  int errors = 0;
  for (size_t n = 0; n < good.size(); ++n) {
    try {
      parse_npy(good.substr(0, n), "prefix.npy");
    } catch (const Error& e) {
      errors += std::string(e.what()).rfind("prefix.npy: ", 0) == 0;
    }
  }
  EXPECT_EQ(errors, int(good.size()));  // every proper prefix is short of data
  Rng rng(11);
  for (int it = 0; it < 2000; ++it) {
    std::string b = good;
    const int flips = 1 + int(rng.randint(4));
    for (int k = 0; k < flips; ++k) b[size_t(rng.randint(128))] = char(rng.randint(256));
    try {
      NpyArray a = parse_npy(b, "fuzz.npy");
      size_t count = 1;
      for (int64_t d : a.shape) count *= size_t(d);
      EXPECT_EQ(a.data.size(), count);
    } catch (const Error&) {
    }
  }
}

}  // namespace
}  // namespace rynn::eval
