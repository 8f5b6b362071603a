// Straight-through estimator: the forward value is `hard`, the gradient goes to `soft` unchanged
// (soft + stop_gradient(hard - soft) in one op, without the rounding of that sum).
#include "core/ops/gradient_tricks.h"

#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/shape_ops.h"

namespace rynn {

Tensor straight_through(const Tensor& soft, const Tensor& hard) {
  RYNN_CHECK(soft.shape() == hard.shape() && soft.dtype() == DType::F32 && hard.dtype() == DType::F32)
      << "straight_through: soft " << to_string(soft.shape()) << " and hard " << to_string(hard.shape())
      << " must be f32 of one shape";
  Tensor out = clone(hard.detach());
  if (needs_grad({&soft}))
    record(out, "straight_through", {soft}, [](const Tensor& g) { return std::vector<Tensor>{g}; });
  return out;
}

}  // namespace rynn
