#include "nn/rms_norm.h"

#include "core/ops/norm.h"

namespace rynn::nn {

RMSNorm::RMSNorm(int64_t dim, float eps_) : eps(eps_) { weight = register_parameter("weight", Tensor::ones({dim})); }

Tensor RMSNorm::forward(const Tensor& x) const { return rms_norm(x, weight, eps); }

}  // namespace rynn::nn
