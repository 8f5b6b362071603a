#include "nn/action_decoding.h"

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/shape_ops.h"
#include "nn/attention_mask.h"

namespace rynn::nn {

namespace {

// Greedy choice for each row of logits (N, V) within [lo, hi).
std::vector<int64_t> argmax_rows(const Tensor& logits, int64_t lo, int64_t hi) {
  Tensor l = logits.contiguous();
  int64_t N = l.size(0), V = l.size(1);
  if (hi <= 0 || hi > V) hi = V;
  std::vector<int64_t> out(N);
  for (int64_t n = 0; n < N; ++n) {
    const float* r = l.data() + n * V;
    int64_t best = lo;
    for (int64_t j = lo + 1; j < hi; ++j)
      if (r[j] > r[best]) best = j;
    out[n] = best;
  }
  return out;
}

// A token list per sample: ids, positions, block ids (storage order is free: the mask follows positions).
struct Seq {
  std::vector<std::vector<int64_t>> ids, pos, blk;
  explicit Seq(int64_t B) : ids(B), pos(B), blk(B) {}
  void push(int64_t b, int64_t id, int64_t p, int64_t k) {
    ids[b].push_back(id);
    pos[b].push_back(p);
    blk[b].push_back(k);
  }
  Tensor tensor(const std::vector<std::vector<int64_t>>& v) const {
    int64_t B = v.size(), T = v[0].size();
    std::vector<int64_t> flat;
    for (auto& r : v) flat.insert(flat.end(), r.begin(), r.end());
    return Tensor::from_i64(flat, {B, T});
  }
};

// Logits (B, S, V) -> rows picked at per-sample indices `at` (S' each) -> (B*S', V).
Tensor pick_rows(const Tensor& logits, const std::vector<int64_t>& at) {
  int64_t B = logits.size(0), S = logits.size(1), V = logits.size(2);
  std::vector<int64_t> idx;
  for (int64_t b = 0; b < B; ++b)
    for (int64_t a : at) idx.push_back(b * S + a);
  return index_select(reshape(logits, {B * S, V}), 0, Tensor::from_i64(idx, {(int64_t)idx.size()}));
}

}  // namespace

ActionDecodeResult decode_actions(const Decoder& model, const Tensor& prefix, const ActionDecodeSpec& spec,
                                  DecodeMode mode, bool use_cache) {
  RYNN_CHECK(prefix.dim() == 2 && prefix.dtype() == DType::I64) << "decode_actions: prefix (B, P) I64";
  NoGradGuard no_grad;
  const int64_t B = prefix.size(0), P = prefix.size(1), K = spec.blocks, D = spec.dims, L = D + 2;
  std::vector<int64_t> out(B * K * D);
  ActionDecodeResult res;
  Tensor pre = prefix.contiguous();

  Seq seq(B);  // full token list (no-cache mode), or the tokens to feed next (cache mode)
  for (int64_t b = 0; b < B; ++b)
    for (int64_t t = 0; t < P; ++t) seq.push(b, pre.data_i64()[b * P + t], t, -1);
  KVCache cache;
  if (use_cache) {
    model.forward_cached(seq.tensor(seq.ids), seq.tensor(seq.pos), seq.tensor(seq.blk), cache);
    seq = Seq(B);
  }

  // One decoder call on the pending tokens; returns the logits of the rows listed in `at` (indices into the
  // tokens fed by this call, the same for each sample) as (B*|at|, V).
  auto step = [&](const std::vector<int64_t>& at) {
    Tensor ids = seq.tensor(seq.ids), pos = seq.tensor(seq.pos), blk = seq.tensor(seq.blk);
    DecoderOutput o = use_cache ? model.forward_cached(ids, pos, blk, cache)
                                : model.forward(ids, rule_mask(pos, blk, pos, blk), pos);
    ++res.forward_calls;
    if (use_cache) seq = Seq(B);
    return pick_rows(o.logits, at);
  };
  // In no-cache mode the sequence keeps everything; the rows to read are at the end of each block's tokens.
  auto len = [&]() { return (int64_t)seq.ids[0].size(); };

  if (mode == DecodeMode::BlockByBlock || mode == DecodeMode::Causal) {
    for (int64_t k = 0; k < K; ++k) {
      const int64_t base = P + k * L, blk = mode == DecodeMode::Causal ? -1 : k;  // -1: seen by every later token
      for (int64_t b = 0; b < B; ++b) seq.push(b, spec.start_id, base, blk);
      for (int64_t d = 0; d < D; ++d) {
        auto best = argmax_rows(step({len() - 1}), spec.value_lo, spec.value_hi);
        for (int64_t b = 0; b < B; ++b) {
          out[(b * K + k) * D + d] = best[b];
          seq.push(b, best[b], base + 1 + d, blk);
        }
      }
      for (int64_t b = 0; b < B; ++b) seq.push(b, spec.end_id, base + D + 1, blk);
    }
  } else {
    // Storage order in no-cache mode: prefix, then each block's tokens grouped per step
    // (step s holds token s of every block), so the newest K rows are always the last K.
    for (int64_t k = 0; k < K; ++k)
      for (int64_t b = 0; b < B; ++b) seq.push(b, spec.start_id, P + k * L, k);
    for (int64_t d = 0; d < D; ++d) {
      std::vector<int64_t> at(K);
      for (int64_t k = 0; k < K; ++k) at[k] = len() - K + k;
      auto best = argmax_rows(step(at), spec.value_lo, spec.value_hi);  // (B*K)
      for (int64_t k = 0; k < K; ++k)
        for (int64_t b = 0; b < B; ++b) {
          out[(b * K + k) * D + d] = best[b * K + k];
          seq.push(b, best[b * K + k], P + k * L + 1 + d, k);
        }
    }
  }
  res.tokens = Tensor::from_i64(out, {B, K, D});
  return res;
}

}  // namespace rynn::nn
