#pragma once
// Attention masks over a sample's positions, from its segments.
//
// Output: a dense (T, T) uint8 matrix, row-major, row = query position, column = key position,
// 1 = the query may attend to the key, 0 = blocked.
//   causal:  m[q][k] = (k <= q)
//   action (Fig. 5b): causal, except that a query inside an action block never sees another, earlier
//            action block (none of its tokens, act_start and act_end included). It sees the text, state,
//            all images and the earlier tokens of its own block. Non-action queries stay causal.
// World-model samples use plain causal attention (Fig. 5c); build_mask() applies that.
// RoPE positions are unchanged by either mask (0..T-1).
#include <cstdint>
#include <vector>

#include "tokenizers/sequence.h"

namespace rynn::tok {

enum class MaskKind : uint8_t { kCausal, kAction };

std::vector<uint8_t> causal_mask(int32_t T);
// segments must cover [0, T) in order.
std::vector<uint8_t> action_mask(const std::vector<Segment>& segments, int32_t T);
// kAction on a WM sample gives causal (one action block: the rule never triggers, and Fig. 5c is causal).
std::vector<uint8_t> build_mask(const Sample& s, MaskKind kind);

// Grey image (T*scale, T*scale) row-major: 255 where attending, 0 where blocked, 96 on the
// blocked cells that fall on a segment boundary row/column (so blocks can be told apart by eye).
// PNG writing is left to apps/ (OpenCV).
std::vector<uint8_t> render_mask(const std::vector<uint8_t>& mask, int32_t T, const std::vector<Segment>& segments,
                                 int32_t scale = 1);

}  // namespace rynn::tok
