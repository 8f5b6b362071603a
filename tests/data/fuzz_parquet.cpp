// Drives LLVMFuzzerTestOneInput for a few seconds over random mutations of the DuckDB parquet fixtures
// (byte flips, overwritten runs, truncations, splices). Failures are crashes, sanitizer reports or any
// exception other than rynn::Error escaping the entry.
#include <gtest/gtest.h>

#include <chrono>

#include "core/rng.h"
#include "tests/data/test_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace rynn::data {
namespace {

std::vector<uint8_t> mutate(const std::vector<uint8_t>& src, Rng& rng) {
  std::vector<uint8_t> b = src;
  const int edits = 1 + int(rng.randint(8));
  for (int e = 0; e < edits && !b.empty(); ++e) {
    const size_t at = size_t(rng.randint(int64_t(b.size())));
    switch (rng.randint(6)) {
      case 0: b[at] ^= uint8_t(1u << rng.randint(8)); break;
      case 1: b[at] = uint8_t(rng.randint(256)); break;
      case 2: {  // interesting values into a 4-byte field
        const uint32_t v[] = {0, 1, 0x7fffffff, 0xffffffff, 0x80000000, 15, 16, 255};
        uint32_t x = v[rng.randint(8)];
        for (int k = 0; k < 4 && at + k < b.size(); ++k) b[at + k] = uint8_t(x >> (8 * k));
        break;
      }
      case 3: b.resize(at); break;
      case 4: {  // copy a run from elsewhere
        const size_t from = size_t(rng.randint(int64_t(b.size())));
        const size_t n = std::min<size_t>(size_t(rng.randint(64)), std::min(b.size() - at, b.size() - from));
        std::copy(b.begin() + from, b.begin() + from + n, b.begin() + at);
        break;
      }
      default: b.insert(b.begin() + at, size_t(rng.randint(16)), uint8_t(rng.randint(256))); break;
    }
  }
  // Mutations near the footer hit the metadata decoder; keep the tail magic half the time so they get past it.
  if (rng.randint(2) && b.size() >= 4 && src.size() >= 4) std::copy(src.end() - 4, src.end(), b.end() - 4);
  return b;
}

TEST(ParquetFuzz, MutatedFixturesNeverCrash) {
  const char* files[] = {"v1_snappy_dict.parquet", "v1_zstd_plain.parquet", "v2_snappy_dict.parquet", "v2_zstd_plain.parquet",
                         "v1_uncompressed_dict.parquet", "../lerobot_v30/meta/episodes/chunk-000/file-000.parquet"};
  std::vector<std::vector<uint8_t>> seeds;
  for (const char* f : files) seeds.push_back(test::read_file(test::fixture(std::string("parquet/") + f)));
  for (auto& s : seeds) {
    ASSERT_GT(s.size(), 100u);
    LLVMFuzzerTestOneInput(s.data(), s.size());  // the seeds themselves decode
  }
  Rng rng(1234);
  const auto start = std::chrono::steady_clock::now();
  int64_t runs = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(3)) {
    auto b = mutate(seeds[size_t(rng.randint(int64_t(seeds.size())))], rng);
    LLVMFuzzerTestOneInput(b.data(), b.size());
    ++runs;
  }
  std::printf("parquet fuzz: %lld mutated inputs in 3 s\n", (long long)runs);
  EXPECT_GT(runs, 20);
}

}  // namespace
}  // namespace rynn::data
