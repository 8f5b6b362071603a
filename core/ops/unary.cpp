#include "core/ops/unary.h"

#include <cmath>

#include "core/autograd.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {
constexpr int64_t kParallelMin = 1 << 15;

// out = f(x); if recording, grad_in = g * df(x, y) with x the input and y the output.
template <class F, class DF>
Tensor unary(const Tensor& x, const char* name, F f, DF df) {
  Tensor c = contiguous(x.detach());
  Tensor out = Tensor::empty(x.shape());
  const float* p = c.data();
  float* o = out.data();
  int64_t n = out.numel();
#pragma omp parallel for simd if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) o[i] = f(p[i]);
  if (needs_grad({&x})) {
    Tensor y = out.detach();
    record(out, name, {x}, [c, y, df](const Tensor& g) {
      Tensor gc = contiguous(g);
      Tensor gi = Tensor::empty(g.shape());
      const float *xp = c.data(), *yp = y.data(), *gp = gc.data();
      float* op = gi.data();
      int64_t n = gi.numel();
#pragma omp parallel for simd if (n > kParallelMin)
      for (int64_t i = 0; i < n; ++i) op[i] = gp[i] * df(xp[i], yp[i]);
      return std::vector<Tensor>{gi};
    });
  }
  return out;
}

inline float sigm(float x) { return 1.0f / (1.0f + std::exp(-x)); }
}  // namespace

Tensor exp(const Tensor& x) {
  return unary(x, "exp", [](float v) { return std::exp(v); }, [](float, float y) { return y; });
}
Tensor log(const Tensor& x) {
  return unary(x, "log", [](float v) { return std::log(v); }, [](float v, float) { return 1.0f / v; });
}
Tensor sqrt(const Tensor& x) {
  return unary(x, "sqrt", [](float v) { return std::sqrt(v); }, [](float, float y) { return 0.5f / y; });
}
Tensor rsqrt(const Tensor& x) {
  return unary(x, "rsqrt", [](float v) { return 1.0f / std::sqrt(v); },
               [](float v, float y) { return -0.5f * y / v; });
}
Tensor abs(const Tensor& x) {
  return unary(x, "abs", [](float v) { return std::fabs(v); },
               [](float v, float) { return v > 0 ? 1.0f : (v < 0 ? -1.0f : 0.0f); });
}
Tensor tanh(const Tensor& x) {
  return unary(x, "tanh", [](float v) { return std::tanh(v); }, [](float, float y) { return 1.0f - y * y; });
}
Tensor sigmoid(const Tensor& x) {
  return unary(x, "sigmoid", [](float v) { return sigm(v); }, [](float, float y) { return y * (1.0f - y); });
}
Tensor relu(const Tensor& x) {
  return unary(x, "relu", [](float v) { return v > 0 ? v : 0.0f; }, [](float v, float) { return v > 0 ? 1.0f : 0.0f; });
}
Tensor silu(const Tensor& x) {
  return unary(x, "silu", [](float v) { return v * sigm(v); },
               [](float v, float) {
                 float s = sigm(v);
                 return s * (1.0f + v * (1.0f - s));
               });
}
Tensor gelu(const Tensor& x, bool tanh_approx) {
  if (tanh_approx) {
    constexpr float k = 0.7978845608028654f;  // sqrt(2/pi)
    return unary(x, "gelu",
                 [](float v) { return 0.5f * v * (1.0f + std::tanh(k * (v + 0.044715f * v * v * v))); },
                 [](float v, float) {
                   float u = k * (v + 0.044715f * v * v * v);
                   float t = std::tanh(u);
                   return 0.5f * (1.0f + t) + 0.5f * v * (1.0f - t * t) * k * (1.0f + 3.0f * 0.044715f * v * v);
                 });
  }
  return unary(x, "gelu", [](float v) { return 0.5f * v * (1.0f + std::erf(v * 0.7071067811865476f)); },
               [](float v, float) {
                 float cdf = 0.5f * (1.0f + std::erf(v * 0.7071067811865476f));
                 float pdf = 0.3989422804014327f * std::exp(-0.5f * v * v);
                 return cdf + v * pdf;
               });
}

}  // namespace rynn
