#pragma once
// Softmax and log-softmax over one dimension (numerically stable: max subtracted).
#include "core/tensor.h"

namespace rynn {
Tensor softmax(const Tensor& x, int64_t dim = -1);
Tensor log_softmax(const Tensor& x, int64_t dim = -1);
}  // namespace rynn
