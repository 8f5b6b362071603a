// Inverted dropout, forward and backward side by side: out = x * keep / (1 - p), keep ~ Bernoulli(1 - p) drawn
// from `rng` in row-major element order (so a seeded Rng gives the same mask on every machine).
#include "core/ops/dropout.h"

#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/shape_ops.h"

namespace rynn {

Tensor dropout(const Tensor& x_in, float p, bool training, Rng& rng) {
  RYNN_CHECK(p >= 0.0f && p <= 1.0f) << "dropout: p = " << p << " must be in [0, 1]";
  RYNN_CHECK(x_in.dtype() == DType::F32) << "dropout: f32 input expected";
  if (!training || p == 0.0f) return x_in;
  Tensor x = contiguous(x_in.detach());
  const int64_t n = x.numel();
  // The multiplier per element: 0 or 1 / (1 - p) (all 0 when p == 1).
  Tensor scale_t = Tensor::empty(x.shape());
  float* sp = scale_t.data();
  const float keep_scale = p < 1.0f ? 1.0f / (1.0f - p) : 0.0f;
  for (int64_t i = 0; i < n; ++i) sp[i] = rng.uniform() >= (double)p ? keep_scale : 0.0f;
  Tensor out = Tensor::empty(x.shape());
  const float* xp = x.data();
  float* op = out.data();
#pragma omp parallel for simd if (n > (1 << 16))
  for (int64_t i = 0; i < n; ++i) op[i] = xp[i] * sp[i];
  if (needs_grad({&x_in})) {
    record(out, "dropout", {x_in}, [scale_t](const Tensor& gin) {
      Tensor g = contiguous(gin);
      Tensor dx = Tensor::empty(g.shape());
      const float *gp = g.data(), *sp = scale_t.data();
      float* dp = dx.data();
      int64_t n = g.numel();
#pragma omp parallel for simd if (n > (1 << 16))
      for (int64_t i = 0; i < n; ++i) dp[i] = gp[i] * sp[i];
      return std::vector<Tensor>{dx};
    });
  }
  return out;
}

}  // namespace rynn
