// Rotary position embedding, rotate-half convention, forward and backward side by side.
// For i < Dh/2 with angle a = pos * theta^(-2i/Dh) (computed in double):
//   y[i]        = x[i] cos a - x[i + Dh/2] sin a
//   y[i + Dh/2] = x[i + Dh/2] cos a + x[i] sin a
// The backward applies the inverse rotation (angle -a) to the gradient.
#include "core/ops/rope.h"

#include <cmath>
#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {
constexpr int64_t kParallelMin = 1 << 14;

// cos/sin tables (PB, T, half) with PB = 1 (positions (T)) or B (positions (B, T)).
struct RopeTable {
  int64_t pb, T, half;
  std::vector<float> cos, sin;
};

RopeTable make_table(const Tensor& positions, int64_t T, int64_t Dh, float theta) {
  Tensor p = contiguous(positions);
  RopeTable tab{p.dim() == 2 ? p.size(0) : 1, T, Dh / 2, {}, {}};
  const int64_t* pp = p.data_i64();
  tab.cos.resize(tab.pb * T * tab.half);
  tab.sin.resize(tab.pb * T * tab.half);
  for (int64_t i = 0; i < tab.half; ++i) {
    double inv_freq = std::pow((double)theta, -2.0 * (double)i / (double)Dh);
    for (int64_t r = 0; r < tab.pb * T; ++r) {
      double a = (double)pp[r] * inv_freq;
      tab.cos[r * tab.half + i] = (float)std::cos(a);
      tab.sin[r * tab.half + i] = (float)std::sin(a);
    }
  }
  return tab;
}

// out = rotate(x, sign * angle) over x (B, H, T, Dh) contiguous.
void rotate(const float* x, float* y, int64_t B, int64_t H, const RopeTable& tab, float sign) {
  const int64_t T = tab.T, half = tab.half, Dh = 2 * half;
  const int64_t rows = B * H * T;
#pragma omp parallel for if (rows * Dh > kParallelMin)
  for (int64_t r = 0; r < rows; ++r) {
    int64_t b = r / (H * T), t = r % T;
    int64_t trow = ((tab.pb == 1 ? 0 : b) * T + t) * half;
    const float *c = tab.cos.data() + trow, *s = tab.sin.data() + trow;
    const float* xr = x + r * Dh;
    float* yr = y + r * Dh;
    for (int64_t i = 0; i < half; ++i) {
      float x1 = xr[i], x2 = xr[i + half], si = sign * s[i];
      yr[i] = x1 * c[i] - x2 * si;
      yr[i + half] = x2 * c[i] + x1 * si;
    }
  }
}
}  // namespace

Tensor rope(const Tensor& x_in, const Tensor& positions, float theta) {
  RYNN_CHECK(x_in.dtype() == DType::F32 && x_in.dim() == 4 && x_in.size(3) % 2 == 0)
      << "rope: x must be f32 (B, H, T, Dh) with even Dh, got " << to_string(x_in.shape());
  const int64_t B = x_in.size(0), H = x_in.size(1), T = x_in.size(2), Dh = x_in.size(3);
  RYNN_CHECK(positions.dtype() == DType::I64 &&
             ((positions.dim() == 1 && positions.size(0) == T) ||
              (positions.dim() == 2 && positions.size(0) == B && positions.size(1) == T)))
      << "rope: positions must be i64 (T) or (B, T) for x " << to_string(x_in.shape()) << ", got "
      << dtype_name(positions.dtype()) << " " << to_string(positions.shape());
  RopeTable tab = make_table(positions, T, Dh, theta);
  Tensor x = contiguous(x_in.detach());
  Tensor out = Tensor::empty(x.shape());
  rotate(x.data(), out.data(), B, H, tab, 1.0f);
  if (needs_grad({&x_in})) {
    record(out, "rope", {x_in}, [tab = std::move(tab), B, H](const Tensor& g_in) {
      Tensor g = contiguous(g_in);
      Tensor dx = Tensor::empty(g.shape());
      rotate(g.data(), dx.data(), B, H, tab, -1.0f);
      return std::vector<Tensor>{dx};
    });
  }
  return out;
}

}  // namespace rynn
