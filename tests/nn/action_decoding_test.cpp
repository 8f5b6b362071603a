// Mask rule, KV cache and parallel block decoding.
#include <gtest/gtest.h>

#include <cmath>

#include "core/autograd.h"
#include "core/rng.h"
#include "core/ops/shape_ops.h"
#include "nn/action_decoding.h"
#include "nn/attention_mask.h"

using namespace rynn;
using namespace rynn::nn;

namespace {
DecoderConfig tiny() {
  DecoderConfig c;
  c.vocab = 64;
  c.d_model = 32;
  c.layers = 2;
  c.heads = 4;
  c.ffn = 48;
  c.init_std = 0.2f;  // peaky logits: greedy choices far from ties
  return c;
}
// 4 blocks of 3 values in ids [10, 42), start 60 and end 61, in tiny()'s 64-id vocabulary.
ActionDecodeSpec four_blocks_of_three() {
  ActionDecodeSpec spec;
  spec.blocks = 4;
  spec.dims = 3;
  spec.start_id = 60;
  spec.end_id = 61;
  spec.value_lo = 10;
  spec.value_hi = 42;
  return spec;
}
Tensor random_ids(int64_t B, int64_t T, int64_t V, Rng& rng) {
  std::vector<int64_t> v(B * T);
  for (auto& x : v) x = rng.randint(V);
  return Tensor::from_i64(v, {B, T});
}
}  // namespace

TEST(AttentionMask, ActionBlocksNeverSeeEachOther) {
  // prefix 3 tokens, 2 blocks of length 2: positions 0..6, blocks -1 -1 -1 0 0 1 1.
  Tensor blk = action_block_ids(7, {3}, {2}, 2);
  EXPECT_EQ(blk.to_vector_i64(), (std::vector<int64_t>{-1, -1, -1, 0, 0, 1, 1}));
  Tensor pos = default_positions(1, 7);
  Tensor m = rule_mask(pos, blk, pos, blk);
  auto at = [&](int i, int j) { return (int)m.data_u8()[i * 7 + j]; };
  EXPECT_EQ(at(5, 0), 1);  // block 1 sees the prefix
  EXPECT_EQ(at(5, 2), 1);
  EXPECT_EQ(at(5, 3), 0);  // ... never block 0 (start token included)
  EXPECT_EQ(at(6, 4), 0);
  EXPECT_EQ(at(6, 5), 1);  // its own earlier token
  EXPECT_EQ(at(4, 3), 1);
  EXPECT_EQ(at(3, 4), 0);  // causal
  Tensor c = causal_mask(1, 7), none = action_block_ids(7, {-1}, {0}, 2);
  for (int i = 0; i < 49; ++i) EXPECT_EQ(rule_mask(pos, none, pos, none).data_u8()[i], c.data_u8()[i]);
}

TEST(KVCache, CachedStepsEqualTheFullForward) {
  Rng rng(3);
  Decoder m(tiny(), rng);
  NoGradGuard ng;
  const int64_t B = 2, T = 12;
  Tensor ids = random_ids(B, T, 64, rng);
  Tensor blk = action_block_ids(T, {4, 6}, {2, 1}, 4);  // action mask, per-sample layout
  Tensor pos = default_positions(B, T);
  Tensor full = m.forward(ids, rule_mask(pos, blk, pos, blk), pos).logits;  // (B, T, V)
  KVCache cache;
  std::vector<Tensor> parts;
  for (int64_t s : {0, 5, 6, 9}) {  // uneven chunks: 5, 1, 3, 3 tokens
    int64_t e = s == 0 ? 5 : s == 5 ? 6 : s == 6 ? 9 : 12;
    parts.push_back(m.forward_cached(slice(ids, 1, s, e).contiguous(), slice(pos, 1, s, e).contiguous(),
                                     slice(blk, 1, s, e).contiguous(), cache).logits);
  }
  EXPECT_EQ(cache.length(), T);
  Tensor inc = concat(parts, 1);
  auto a = full.to_vector(), b = inc.to_vector();
  ASSERT_EQ(a.size(), b.size());
  double md = 0;
  for (size_t i = 0; i < a.size(); ++i) md = std::max(md, (double)std::fabs(a[i] - b[i]));
  EXPECT_LT(md, 1e-4);
}

TEST(ActionDecoding, ParallelEqualsBlockByBlockWithAndWithoutCache) {
  Rng rng(11);
  Decoder m(tiny(), rng);
  m.eval();
  const ActionDecodeSpec spec = four_blocks_of_three();
  Tensor prefix = random_ids(2, 9, 60, rng);
  auto seq_nc = decode_actions(m, prefix, spec, DecodeMode::BlockByBlock, false);
  auto seq_c = decode_actions(m, prefix, spec, DecodeMode::BlockByBlock, true);
  auto par_nc = decode_actions(m, prefix, spec, DecodeMode::Parallel, false);
  auto par_c = decode_actions(m, prefix, spec, DecodeMode::Parallel, true);
  auto ref = seq_nc.tokens.to_vector_i64();
  ASSERT_EQ(ref.size(), 2u * 4u * 3u);
  EXPECT_EQ(seq_c.tokens.to_vector_i64(), ref);
  EXPECT_EQ(par_nc.tokens.to_vector_i64(), ref);
  EXPECT_EQ(par_c.tokens.to_vector_i64(), ref);
  EXPECT_EQ(seq_c.forward_calls, 4 * 3);
  EXPECT_EQ(par_c.forward_calls, 3);
  for (auto t : ref) EXPECT_TRUE(t >= 10 && t < 42) << t;
  // The blocks differ from one another (positions differ), so the test is not trivially satisfied.
  bool differ = false;
  for (int d = 0; d < 3; ++d) differ |= ref[d] != ref[3 + d] || ref[3 + d] != ref[6 + d];
  EXPECT_TRUE(differ);
}

// A model trained with the plain causal mask (sequence.action_mask: false) is decoded block by block with every
// block seeing the earlier ones. Reference: greedy decoding that re-runs the whole sequence under causal_mask()
// each step (no block ids, no cache). It must differ from the action-mask decoding, or the mode would be a no-op.
TEST(ActionDecoding, CausalModeEqualsGreedyUnderThePlainCausalMask) {
  Rng rng(12);
  Decoder m(tiny(), rng);
  m.eval();
  const ActionDecodeSpec spec = four_blocks_of_three();
  const int64_t B = 2, P = 9, K = spec.blocks, D = spec.dims;
  Tensor prefix = random_ids(B, P, 60, rng);
  auto causal_nc = decode_actions(m, prefix, spec, DecodeMode::Causal, false);
  auto causal_c = decode_actions(m, prefix, spec, DecodeMode::Causal, true);
  auto masked = decode_actions(m, prefix, spec, DecodeMode::BlockByBlock, true);

  std::vector<int64_t> ref;  // (B, K, D)
  NoGradGuard ng;
  for (int64_t b = 0; b < B; ++b) {
    std::vector<int64_t> seq(prefix.data_i64() + b * P, prefix.data_i64() + (b + 1) * P);
    for (int64_t k = 0; k < K; ++k) {
      seq.push_back(spec.start_id);
      for (int64_t d = 0; d < D; ++d) {
        const int64_t T = (int64_t)seq.size();
        Tensor logits = m.forward(Tensor::from_i64(seq, {1, T}), causal_mask(1, T), default_positions(1, T)).logits.contiguous();
        const float* row = logits.data() + (T - 1) * logits.size(2);
        int64_t best = spec.value_lo;
        for (int64_t j = spec.value_lo + 1; j < spec.value_hi; ++j)
          if (row[j] > row[best]) best = j;
        ref.push_back(best);
        seq.push_back(best);
      }
      seq.push_back(spec.end_id);
    }
  }
  EXPECT_EQ(causal_nc.tokens.to_vector_i64(), ref);
  EXPECT_EQ(causal_c.tokens.to_vector_i64(), ref);
  EXPECT_EQ(causal_c.forward_calls, K * D);
  // Block 0 sees only the prefix under both masks; later blocks see block 0 only under the causal one.
  auto mk = masked.tokens.to_vector_i64();
  for (int64_t b = 0; b < B; ++b)
    for (int64_t d = 0; d < D; ++d) EXPECT_EQ(mk[b * K * D + d], ref[b * K * D + d]);
  EXPECT_NE(mk, ref);
}
