#pragma once
// Reductions over dimensions.
#include <vector>

#include "core/tensor.h"

namespace rynn {

// dims empty = all dimensions.
Tensor sum(const Tensor& x, std::vector<int64_t> dims = {}, bool keepdim = false);
Tensor mean(const Tensor& x, std::vector<int64_t> dims = {}, bool keepdim = false);
// Max over one dim; gradient flows to the first maximal element.
Tensor max(const Tensor& x, int64_t dim, bool keepdim = false);
Tensor argmax(const Tensor& x, int64_t dim, bool keepdim = false);  // I64, no gradient
// Sum x down to `shape` (the inverse of broadcasting): used by backward passes of broadcasting ops.
Tensor sum_to(const Tensor& x, const Shape& shape);

}  // namespace rynn
