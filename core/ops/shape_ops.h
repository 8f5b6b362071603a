#pragma once
// Geometry ops: views where cheap (reshape of contiguous data, permute, transpose, slice), copies otherwise.
#include <vector>

#include "core/tensor.h"

namespace rynn {

Tensor contiguous(const Tensor& x);  // x itself when already contiguous
Tensor clone(const Tensor& x);       // always a fresh contiguous copy (keeps history)
Tensor reshape(const Tensor& x, Shape shape);  // one dim may be -1
Tensor permute(const Tensor& x, const std::vector<int64_t>& order);
Tensor transpose(const Tensor& x, int64_t a, int64_t b);
Tensor slice(const Tensor& x, int64_t dim, int64_t start, int64_t end);  // [start, end) along dim, view
Tensor concat(const std::vector<Tensor>& xs, int64_t dim);
Tensor stack(const std::vector<Tensor>& xs, int64_t dim);
// out = x.index_select(dim, index): index is I64 of rank 1. Backward scatter-adds (repeated indices sum).
Tensor index_select(const Tensor& x, int64_t dim, const Tensor& index);
// Embedding lookup: weight (V, D), ids I64 of any shape -> (ids..., D).
Tensor embedding(const Tensor& weight, const Tensor& ids);
// out[i][j] = x[i][index[i][j]] along dim (torch.gather semantics); index I64 with x's rank.
Tensor gather(const Tensor& x, int64_t dim, const Tensor& index);

// Copy any strided tensor into contiguous memory `dst` (numel elements of x's dtype).
void copy_to_contiguous(const Tensor& x, void* dst);

}  // namespace rynn
