#include "nn/attention_mask.h"

#include "core/check.h"

namespace rynn::nn {

Tensor rule_mask(const Tensor& q_pos, const Tensor& q_block, const Tensor& k_pos, const Tensor& k_block) {
  RYNN_CHECK(q_pos.dim() == 2 && q_pos.shape() == q_block.shape() && k_pos.dim() == 2 &&
             k_pos.shape() == k_block.shape() && q_pos.size(0) == k_pos.size(0))
      << "rule_mask: query " << to_string(q_pos.shape()) << "/" << to_string(q_block.shape()) << ", key "
      << to_string(k_pos.shape()) << "/" << to_string(k_block.shape());
  int64_t B = q_pos.size(0), Tq = q_pos.size(1), Tk = k_pos.size(1);
  Tensor qp = q_pos.contiguous(), qb = q_block.contiguous(), kp = k_pos.contiguous(), kb = k_block.contiguous();
  Tensor m = Tensor::empty({B, Tq, Tk}, DType::U8);
  uint8_t* o = m.data_u8();
  for (int64_t b = 0; b < B; ++b)
    for (int64_t i = 0; i < Tq; ++i) {
      int64_t pi = qp.data_i64()[b * Tq + i], bi = qb.data_i64()[b * Tq + i];
      for (int64_t j = 0; j < Tk; ++j) {
        int64_t pj = kp.data_i64()[b * Tk + j], bj = kb.data_i64()[b * Tk + j];
        bool ok = pj <= pi && !(bi >= 0 && bj >= 0 && bi != bj);
        o[(b * Tq + i) * Tk + j] = ok ? 1 : 0;
      }
    }
  return m;
}

Tensor causal_mask(int64_t batch, int64_t T) {
  Tensor m = Tensor::empty({batch, T, T}, DType::U8);
  uint8_t* o = m.data_u8();
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t i = 0; i < T; ++i)
      for (int64_t j = 0; j < T; ++j) o[(b * T + i) * T + j] = j <= i;
  return m;
}

Tensor action_block_ids(int64_t T, const std::vector<int64_t>& first, const std::vector<int64_t>& num_blocks,
                        int64_t block_len) {
  RYNN_CHECK(first.size() == num_blocks.size() && block_len > 0) << "action_block_ids";
  int64_t B = first.size();
  Tensor ids = Tensor::empty({B, T}, DType::I64);
  int64_t* o = ids.data_i64();
  for (int64_t b = 0; b < B; ++b)
    for (int64_t t = 0; t < T; ++t) {
      int64_t r = t - first[b];
      o[b * T + t] = (first[b] >= 0 && r >= 0 && r < num_blocks[b] * block_len) ? r / block_len : -1;
    }
  return ids;
}

Tensor default_positions(int64_t batch, int64_t T) {
  Tensor p = Tensor::empty({batch, T}, DType::I64);
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t t = 0; t < T; ++t) p.data_i64()[b * T + t] = t;
  return p;
}

}  // namespace rynn::nn
