#pragma once
// Greedy decoding of K discrete action blocks after a prefix, under the action mask (Fig. 5b).
// Block k occupies positions P + k*(D+2) ... P + k*(D+2) + D + 1: [start, D value tokens, end].
// Because a block never sees another block, block k's tokens depend only on the prefix, its positions and its
// own earlier tokens, so all K blocks can be decoded together: D steps of K tokens each (parallel) instead of
// K*D steps of one token (block by block). Both give the same tokens (tests/nn/action_decoding_test.cpp).
// A model trained with the plain causal mask instead (sequence.action_mask: false) must be decoded as it was
// trained: block by block, each block seeing the blocks before it (DecodeMode::Causal).
#include "core/tensor.h"
#include "nn/decoder.h"

namespace rynn::nn {

struct ActionDecodeSpec {
  int64_t blocks = 5;          // K
  int64_t dims = 7;            // D values per block
  int64_t start_id = 0;        // the block's start token
  int64_t end_id = 1;          // the block's end token
  int64_t value_lo = 0;        // argmax over ids [value_lo, value_hi); value_hi <= 0: the whole vocabulary
  int64_t value_hi = 0;
};

// BlockByBlock, Parallel: under the action mask (the same tokens). Causal: block by block under the plain causal
// mask (every token sees all earlier ones), for models trained without the action mask.
enum class DecodeMode { BlockByBlock, Parallel, Causal };

struct ActionDecodeResult {
  Tensor tokens;         // I64 (B, K, D)
  int64_t forward_calls = 0;  // decoder forward passes after the prefix
};

// prefix I64 (B, P), every sample the same length P, causally masked (no action blocks in the prefix).
// use_cache: decode with a KV cache (the prefix is run once); otherwise every step recomputes the whole
// sequence from the tokens so far.
ActionDecodeResult decode_actions(const Decoder& model, const Tensor& prefix, const ActionDecodeSpec& spec,
                                  DecodeMode mode, bool use_cache);

}  // namespace rynn::nn
