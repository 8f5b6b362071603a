#pragma once
// Learned 2-D position of image codes (model.image_pos: learned_2d; not in Chameleon or the paper, which give
// image tokens RoPE sequence positions only). With RoPE alone a value vector carries what a code is, not where:
// a query that attends to "the soup's code" reads its content, and its row and column only through what earlier
// layers managed to compute from the row breaks. Here every image-code token gets
//   x = embed_tokens(id) + row.weight[r] + col.weight[c]
// where (r, c) is its place in its image block, counted from the ids alone:
//   img_start opens a block (r = c = 0), each code takes (r, c) and moves c on, row_break moves r on and sets
//   c = 0, img_end closes the block. Every other token (text, state, actions, the block markers, grid-size
//   tokens) gets nothing added. The count runs on across decoding steps through ImageScan (one per batch row,
//   kept in the KV cache), so cached generation adds the same vectors as a full forward.
// Parameters (only when enabled): model.image_pos.row.weight (max_grid, d), model.image_pos.col.weight
// (max_grid, d), N(0, init_std), drawn from a stream of their own (nn/decoder.cpp), so that a model with them
// starts every other weight where the same seed without them does.
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "nn/embedding.h"
#include "nn/module.h"

namespace rynn::nn {

struct ImagePositionConfig {
  int64_t max_grid = 0;  // rows / cols of the largest image block; 0 = off
  int64_t img_start = -1, img_end = -1, row_break = -1;  // special ids
  int64_t code_lo = 0, code_hi = 0;                      // image-code ids [lo, hi)
  bool enabled() const { return max_grid > 0; }
};

// Where one batch row's scan stands between decoding steps.
struct ImageScan {
  bool inside = false;
  int64_t row = 0, col = 0;
};

// rows / cols (B * T) for ids (B, T) I64, continuing from scan (B entries, updated; empty = fresh, resized):
// the code's row / column, or -1 for a token that is not an image code inside a block. A code outside
// [0, max_grid) in either direction: rynn::Error naming the place.
void image_code_places(const Tensor& ids, const ImagePositionConfig& cfg, std::vector<ImageScan>& scan,
                       std::vector<int64_t>& rows, std::vector<int64_t>& cols);

class ImagePosition : public Module {
 public:
  ImagePosition(const ImagePositionConfig& cfg, int64_t d_model, Rng& rng, float init_std);
  // (B, T, d): row.weight[r] + col.weight[c] at image codes, 0 elsewhere; ids (B, T) I64; scan as above.
  Tensor forward(const Tensor& ids, std::vector<ImageScan>& scan) const;

 private:
  ImagePositionConfig cfg_;

 public:
  Embedding row, col;
};

}  // namespace rynn::nn
