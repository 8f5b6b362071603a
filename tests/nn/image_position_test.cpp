// Learned 2-D image positions (nn/image_position.h): the places counted from the ids, what is added, its
// gradient, and cached decoding against the full forward.
#include <gtest/gtest.h>

#include <cmath>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/reduce.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"
#include "core/rng.h"
#include "nn/attention_mask.h"
#include "nn/decoder.h"

using namespace rynn;
using namespace rynn::nn;

namespace {
// Vocabulary of 64: codes [20, 36), img_start 60, img_end 61, row_break 62; 3x3 table.
ImagePositionConfig places() {
  ImagePositionConfig c;
  c.max_grid = 3;
  c.img_start = 60;
  c.img_end = 61;
  c.row_break = 62;
  c.code_lo = 20;
  c.code_hi = 36;
  return c;
}
// text 5, then a 2x3 block, an action-ish id, a code id outside any block (not an image code there), a 1x2 block.
const std::vector<int64_t> kIds = {5, 60, 20, 21, 22, 62, 23, 24, 25, 62, 61, 7, 30, 60, 31, 32, 62, 61};
const std::vector<int64_t> kRows = {-1, -1, 0, 0, 0, -1, 1, 1, 1, -1, -1, -1, -1, -1, 0, 0, -1, -1};
const std::vector<int64_t> kCols = {-1, -1, 0, 1, 2, -1, 0, 1, 2, -1, -1, -1, -1, -1, 0, 1, -1, -1};
DecoderConfig tiny_with_places() {
  DecoderConfig c;
  c.vocab = 64;
  c.d_model = 16;
  c.layers = 2;
  c.heads = 2;
  c.ffn = 24;
  c.init_std = 0.2f;
  c.image_pos = places();
  return c;
}
double max_diff(const Tensor& a, const Tensor& b) {
  auto x = a.to_vector(), y = b.to_vector();
  EXPECT_EQ(x.size(), y.size());
  double m = 0;
  for (size_t i = 0; i < x.size(); ++i) m = std::max(m, (double)std::fabs(x[i] - y[i]));
  return m;
}
}  // namespace

TEST(ImagePosition, PlacesAreCountedFromTheIdsAndCarryAcrossCalls) {
  const int64_t T = (int64_t)kIds.size();
  std::vector<ImageScan> scan;
  std::vector<int64_t> rows, cols;
  image_code_places(Tensor::from_i64(kIds, {1, T}), places(), scan, rows, cols);
  EXPECT_EQ(rows, kRows);
  EXPECT_EQ(cols, kCols);
  // The same ids fed in three uneven pieces (cut inside the first block's rows) give the same places.
  scan.clear();
  std::vector<int64_t> r_all, c_all;
  for (auto [s, e] : {std::pair<int64_t, int64_t>{0, 4}, {4, 7}, {7, T}}) {
    std::vector<int64_t> piece(kIds.begin() + s, kIds.begin() + e), r, c;
    image_code_places(Tensor::from_i64(piece, {1, e - s}), places(), scan, r, c);
    r_all.insert(r_all.end(), r.begin(), r.end());
    c_all.insert(c_all.end(), c.begin(), c.end());
  }
  EXPECT_EQ(r_all, kRows);
  EXPECT_EQ(c_all, kCols);
  // A fourth code in a row of a 3-wide table: a clear error naming where.
  scan.clear();
  try {
    image_code_places(Tensor::from_i64({60, 20, 21, 22, 23}, {1, 5}), places(), scan, rows, cols);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("token 4 sits at (0, 3), outside the 3x3 table"), std::string::npos) << e.what();
  }
}

TEST(ImagePosition, AddsTheRowAndColumnVectorsAtCodesOnlyAndItsGradientLandsThere) {
  Rng rng(5);
  ImagePosition ip(places(), 4, rng, 0.5f);
  const int64_t T = (int64_t)kIds.size();
  std::vector<ImageScan> scan;
  Tensor add_ = ip.forward(Tensor::from_i64(kIds, {1, T}), scan);  // (1, T, 4)
  ASSERT_EQ(add_.shape(), (Shape{1, T, 4}));
  const auto a = add_.to_vector(), R = ip.row.weight.to_vector(), C = ip.col.weight.to_vector();
  for (int64_t t = 0; t < T; ++t)
    for (int64_t j = 0; j < 4; ++j) {
      const float want = kRows[t] < 0 ? 0.0f : R[kRows[t] * 4 + j] + C[kCols[t] * 4 + j];
      EXPECT_FLOAT_EQ(a[t * 4 + j], want) << "t " << t << " j " << j;
    }
  // loss = sum(add * W): d loss / d row[r] = sum of W over the tokens in row r; row 2 (unused) gets 0.
  Tensor W = Tensor::randn({1, T, 4}, rng);
  scan.clear();
  sum(mul(ip.forward(Tensor::from_i64(kIds, {1, T}), scan), W)).backward();
  const auto gr = ip.row.weight.grad().to_vector(), gc = ip.col.weight.grad().to_vector(), w = W.to_vector();
  for (int64_t r = 0; r < 3; ++r)
    for (int64_t j = 0; j < 4; ++j) {
      double want_r = 0, want_c = 0;
      for (int64_t t = 0; t < T; ++t) {
        if (kRows[t] == r) want_r += w[t * 4 + j];
        if (kCols[t] == r) want_c += w[t * 4 + j];
      }
      EXPECT_NEAR(gr[r * 4 + j], want_r, 1e-5) << "row " << r;
      EXPECT_NEAR(gc[r * 4 + j], want_c, 1e-5) << "col " << r;
    }
  for (int64_t j = 0; j < 4; ++j) EXPECT_EQ(gr[2 * 4 + j], 0.0f);
}

TEST(ImagePosition, DecoderParametersAndCachedStepsEqualTheFullForward) {
  Rng rng(9);
  Decoder m(tiny_with_places(), rng);
  bool row = false, col = false;
  for (const auto& [name, p] : m.named_parameters()) {
    row |= name == "model.image_pos.row.weight" && p.shape() == (Shape{3, 16});
    col |= name == "model.image_pos.col.weight" && p.shape() == (Shape{3, 16});
  }
  EXPECT_TRUE(row && col);
  EXPECT_EQ(m.num_parameters(), tiny_with_places().num_parameters());
  NoGradGuard ng;
  const int64_t T = (int64_t)kIds.size();
  Tensor ids = Tensor::from_i64(kIds, {1, T}), pos = default_positions(1, T), blk = action_block_ids(T, {-1}, {0}, 1);
  Tensor full = m.forward(ids, causal_mask(1, T), pos).logits;
  KVCache cache;
  std::vector<Tensor> parts;
  for (auto [s, e] : {std::pair<int64_t, int64_t>{0, 3}, {3, 4}, {4, 8}, {8, 15}, {15, T}})
    parts.push_back(m.forward_cached(slice(ids, 1, s, e).contiguous(), slice(pos, 1, s, e).contiguous(),
                                     slice(blk, 1, s, e).contiguous(), cache).logits);
  EXPECT_LT(max_diff(full, concat(parts, 1)), 1e-4);
  // The same seed without the places starts every other weight the same (the tables draw from their own
  // stream), so the two differ only by the places, and those matter.
  DecoderConfig plain = tiny_with_places();
  plain.image_pos = ImagePositionConfig{};
  Rng rng2(9);
  Decoder p(plain, rng2);
  const auto with_places = m.state_dict();
  for (const auto& [name, w] : p.named_parameters()) {
    ASSERT_TRUE(with_places.count(name)) << name;
    EXPECT_EQ(w.to_vector(), with_places.at(name).to_vector()) << name;
  }
  EXPECT_EQ(with_places.size(), p.named_parameters().size() + 2);
  Tensor without = p.forward(ids, causal_mask(1, T), pos).logits;
  EXPECT_GT(max_diff(full, without), 1e-3);
  // ... but only from the first image code on: the text token's logits are the same.
  EXPECT_LT(max_diff(slice(full, 1, 0, 2), slice(without, 1, 0, 2)), 1e-6);
}
