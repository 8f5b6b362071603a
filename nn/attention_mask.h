#pragma once
// Attention-mask rule shared by training (full sequences) and decoding (KV cache):
// query i may attend key j iff  pos[j] <= pos[i]  and not (block[i] >= 0 and block[j] >= 0 and block[i] != block[j]).
// block[t] is the index of the action block holding token t (its start/end tokens included) or -1 for every
// other token (text, state, image). With every block -1 this is the plain causal mask (WM samples, Fig. 5c);
// with action blocks it is the action mask of Fig. 5b: an action token never sees an earlier action block.
// Because the rule is written over positions, not over storage order, the tokens of a sequence may be stored
// in any order (parallel block decoding stores the partial blocks side by side).
#include "core/tensor.h"

namespace rynn::nn {

// positions, blocks I64 (B, Tq) for the queries and (B, Tk) for the keys -> mask u8 (B, Tq, Tk), 1 = may attend.
Tensor rule_mask(const Tensor& q_pos, const Tensor& q_block, const Tensor& k_pos, const Tensor& k_block);
// Plain causal mask u8 (B, T, T).
Tensor causal_mask(int64_t batch, int64_t T);
// Block ids (B, T) for sequences whose action blocks are laid out contiguously: block b of sample s spans
// [first[s] + b*block_len, first[s] + (b+1)*block_len) for b < num_blocks[s]; first[s] < 0 means no blocks.
Tensor action_block_ids(int64_t T, const std::vector<int64_t>& first, const std::vector<int64_t>& num_blocks,
                        int64_t block_len);
// Positions 0..T-1 for every sample, I64 (B, T).
Tensor default_positions(int64_t batch, int64_t T);

}  // namespace rynn::nn
