#include "nn/image_position.h"

#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"

namespace rynn::nn {

void image_code_places(const Tensor& ids, const ImagePositionConfig& cfg, std::vector<ImageScan>& scan,
                       std::vector<int64_t>& rows, std::vector<int64_t>& cols) {
  RYNN_CHECK(ids.dim() == 2 && ids.dtype() == DType::I64) << "image_pos: ids must be I64 (B, T), got "
                                                          << to_string(ids.shape());
  const int64_t B = ids.size(0), T = ids.size(1);
  if (scan.empty()) scan.resize(B);
  RYNN_CHECK((int64_t)scan.size() == B) << "image_pos: scan has " << scan.size() << " rows, ids " << B;
  const std::vector<int64_t> v = ids.to_vector_i64();
  rows.assign(B * T, -1);
  cols.assign(B * T, -1);
  for (int64_t b = 0; b < B; ++b) {
    ImageScan& s = scan[b];
    for (int64_t t = 0; t < T; ++t) {
      const int64_t id = v[b * T + t];
      if (id == cfg.img_start) {
        s = ImageScan{true, 0, 0};
      } else if (id == cfg.img_end) {
        s.inside = false;
      } else if (s.inside && id == cfg.row_break) {
        ++s.row;
        s.col = 0;
      } else if (s.inside && id >= cfg.code_lo && id < cfg.code_hi) {
        if (s.row >= cfg.max_grid || s.col >= cfg.max_grid)
          throw_error("image_pos: the image code at batch row ", b, ", token ", t, " sits at (", s.row, ", ", s.col,
                      "), outside the ", cfg.max_grid, "x", cfg.max_grid, " table (model.image_pos)");
        rows[b * T + t] = s.row;
        cols[b * T + t] = s.col++;
      }
    }
  }
}

ImagePosition::ImagePosition(const ImagePositionConfig& cfg, int64_t d_model, Rng& rng, float init_std)
    : cfg_(cfg), row(cfg.max_grid, d_model, rng, init_std), col(cfg.max_grid, d_model, rng, init_std) {
  RYNN_CHECK(cfg.max_grid > 0) << "image_pos: max_grid must be > 0";
  register_module("row", row);
  register_module("col", col);
}

Tensor ImagePosition::forward(const Tensor& ids, std::vector<ImageScan>& scan) const {
  std::vector<int64_t> r, c;
  image_code_places(ids, cfg_, scan, r, c);
  const int64_t B = ids.size(0), T = ids.size(1), d = row.weight.size(1);
  // Row 0 of each padded table is a constant zero: index p + 1, so -1 (not an image code) adds nothing.
  for (auto& x : r) ++x;
  for (auto& x : c) ++x;
  const Tensor zero = Tensor::zeros({1, d});
  Tensor rt = concat({zero, row.weight}, 0), ct = concat({zero, col.weight}, 0);  // (max_grid + 1, d)
  return add(embedding(rt, Tensor::from_i64(r, {B, T})), embedding(ct, Tensor::from_i64(c, {B, T})));
}

}  // namespace rynn::nn
