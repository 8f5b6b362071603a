// safetensors: round trip, dtype widening against PyTorch-written values, shards, and hostile input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/check.h"
#include "core/rng.h"
#include "core/safetensors.h"

using namespace rynn;
namespace fs = std::filesystem;

static std::string fixture(const std::string& name) { return std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/core/" + name; }

static fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("rynn_st_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

static std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Safetensors, RoundTripKeepsValuesShapesAndMetadata) {
  Rng rng(1);
  std::map<std::string, Tensor> t{{"a.weight", Tensor::randn({3, 4}, rng)},
                                  {"ids", Tensor::from_i64({1, -5, 7}, {3})},
                                  {"mask", Tensor::from_u8({1, 0}, {2})},
                                  {"scalar", Tensor::scalar(2.5f)}};
  std::string path = (temp_dir() / "rt.safetensors").string();
  save_safetensors(path, t, {{"format", "pt"}});
  std::map<std::string, std::string> meta;
  auto back = load_safetensors(path, &meta);
  EXPECT_EQ(meta["format"], "pt");
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back["a.weight"].shape(), (Shape{3, 4}));
  EXPECT_EQ(back["a.weight"].to_vector(), t["a.weight"].to_vector());
  EXPECT_EQ(back["ids"].to_vector_i64(), (std::vector<int64_t>{1, -5, 7}));
  EXPECT_EQ(back["mask"].data_u8()[0], 1);
  EXPECT_EQ(back["scalar"].shape(), Shape{});
  EXPECT_EQ(back["scalar"].item(), 2.5f);
  // The header is 8-byte aligned so the data section is too.
  std::string raw = slurp(path);
  uint64_t hl = 0;
  std::memcpy(&hl, raw.data(), 8);
  EXPECT_EQ((8 + hl) % 8, 0u);
}

TEST(Safetensors, HalfAndBfloatWidenLikePyTorch) {
  auto t = load_safetensors(fixture("dtypes.safetensors"));
  EXPECT_EQ(t["f16"].dtype(), DType::F32);
  EXPECT_EQ(t["f16"].to_vector(), t["f16_as_f32"].to_vector());  // torch's own widening, bit for bit
  EXPECT_EQ(t["bf16"].to_vector(), t["bf16_as_f32"].to_vector());
  EXPECT_EQ(t["i64"].to_vector_i64(), (std::vector<int64_t>{1, -2, 3, int64_t(1) << 40}));
}

TEST(Safetensors, ShardedIndexLoadsEveryShard) {
  fs::path d = temp_dir() / "sharded";
  fs::create_directories(d);
  save_safetensors((d / "model-00001-of-00002.safetensors").string(), {{"x", Tensor::from({1, 2}, {2})}});
  save_safetensors((d / "model-00002-of-00002.safetensors").string(), {{"y", Tensor::from({3}, {1})}});
  std::ofstream(d / "model.safetensors.index.json")
      << R"({"metadata":{},"weight_map":{"x":"model-00001-of-00002.safetensors","y":"model-00002-of-00002.safetensors"}})";
  auto t = load_safetensors((d / "model.safetensors.index.json").string());
  EXPECT_EQ(t["x"].to_vector(), (std::vector<float>{1, 2}));
  EXPECT_EQ(t["y"].to_vector(), (std::vector<float>{3}));
}

static std::string error_of(const std::string& bytes) {
  try {
    parse_safetensors_header(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "bad.safetensors");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Safetensors, TruncatedOrGarbageIsOneClearError) {
  std::string good = slurp(fixture("dtypes.safetensors"));
  EXPECT_NE(error_of(good.substr(0, 5)).find("bad.safetensors"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, good.size() - 3)).find("outside the data section"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, 40)).find("exceeds the file size"), std::string::npos);
  EXPECT_NE(error_of(std::string(8, '\0') + "").find("not valid JSON"), std::string::npos);
  std::string garbage(200, 'x');
  EXPECT_NE(error_of(garbage), "");
  // A lying shape.
  std::string h = R"({"t":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})";
  std::string f(8, '\0');
  f[0] = (char)h.size();
  f += h + std::string(8, '\0');
  EXPECT_NE(error_of(f).find("tensor t"), std::string::npos);
  // Through the file API: the message names the file.
  std::string path = (temp_dir() / "trunc.safetensors").string();
  std::ofstream(path, std::ios::binary) << good.substr(0, good.size() / 2);
  try {
    load_safetensors(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(load_safetensors((temp_dir() / "missing.safetensors").string()), Error);
}

TEST(Safetensors, AtomicWriteLeavesOldFileOnFailureAndNoTemporaries) {
  fs::path d = temp_dir() / "atomic";
  fs::create_directories(d);
  std::string path = (d / "w.safetensors").string();
  save_safetensors(path, {{"a", Tensor::from({1}, {1})}});
  save_safetensors(path, {{"a", Tensor::from({2}, {1})}});
  EXPECT_EQ(load_safetensors(path)["a"].item(), 2.0f);
  size_t files = 0;
  for (auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  EXPECT_THROW(save_safetensors((d / "no/such/dir/x.safetensors").string(), {{"a", Tensor::from({1}, {1})}}), Error);
}

// Fuzz: random mutations of a valid file must give a parsed header or rynn::Error, nothing else (run under
// ASan/UBSan in CI). A fixed seed keeps it repeatable; the budget keeps it short.
TEST(SafetensorsFuzz, MutatedHeadersNeverCrash) {
  std::string seed = slurp(fixture("dtypes.safetensors"));
  Rng rng(42);
  auto t0 = std::chrono::steady_clock::now();
  int parsed = 0, rejected = 0;
  for (int it = 0; it < 20000; ++it) {
    std::string s = seed;
    int edits = 1 + (int)rng.randint(8);
    for (int e = 0; e < edits; ++e) {
      size_t pos = (size_t)rng.randint((int64_t)std::min<size_t>(s.size(), 400));
      switch (rng.randint(4)) {
        case 0: s[pos] = (char)rng.randint(256); break;
        case 1: s.erase(pos, 1 + rng.randint(4)); break;
        case 2: s.insert(pos, 1, "0123456789[]{}\",:-e"[rng.randint(19)]); break;
        case 3: s.resize(pos); break;
      }
      if (s.empty()) break;
    }
    try {
      auto h = parse_safetensors_header(reinterpret_cast<const uint8_t*>(s.data()), s.size(), "fuzz");
      for (auto& e : h.entries) ASSERT_LE(e.end, s.size() - h.data_start);
      ++parsed;
    } catch (const Error&) {
      ++rejected;
    }
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(3)) break;
  }
  EXPECT_GT(rejected, 0);
  RecordProperty("parsed", parsed);
}
