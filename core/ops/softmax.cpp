// Softmax and log-softmax over one dimension, forward and backward side by side.
// x is viewed as (outer, n, inner) around `dim`; every (outer, inner) pair is one softmax of length n.
#include "core/ops/softmax.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/row_math.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {

constexpr int64_t kParallelMin = 1 << 14;

struct Split {
  int64_t outer = 1, n = 1, inner = 1;
};

Split split_at(const Shape& s, int64_t d) {
  Split r;
  for (int64_t i = 0; i < d; ++i) r.outer *= s[i];
  for (int64_t i = d + 1; i < (int64_t)s.size(); ++i) r.inner *= s[i];
  r.n = s[d];
  return r;
}

// One softmax row of length n with element stride `st`: y = exp(x - max) / sum (log: x - max - log(sum)).
// Contiguous rows (st == 1) use the vectorised, address-independent row kernels (core/ops/row_math.h).
void softmax_row(const float* x, float* y, int64_t n, int64_t st, bool log_out) {
  float m = -std::numeric_limits<float>::infinity();
  for (int64_t j = 0; j < n; ++j) m = std::max(m, x[j * st]);
  double s = 0;
  if (st == 1) {
    exp_shift(x, m, 1.0f, y, n);
    s = sum_f64(y, n);
  } else {
    for (int64_t j = 0; j < n; ++j) {
      float e = std::exp(x[j * st] - m);
      y[j * st] = e;
      s += e;
    }
  }
  if (log_out) {  // (x - m) is exact; subtracting m + log(s) in one go would lose digits for large x
    float ls = (float)std::log(s);
    for (int64_t j = 0; j < n; ++j) y[j * st] = (x[j * st] - m) - ls;
  } else {
    float inv = (float)(1.0 / s);
    for (int64_t j = 0; j < n; ++j) y[j * st] *= inv;
  }
}

Tensor softmax_impl(const Tensor& x_in, int64_t dim, bool log_out, const char* name) {
  RYNN_CHECK(x_in.dtype() == DType::F32) << name << ": f32 expected, got " << dtype_name(x_in.dtype());
  RYNN_CHECK(x_in.dim() >= 1) << name << ": needs rank >= 1";
  int64_t d = wrap_dim(dim, x_in.dim(), name);
  Tensor x = contiguous(x_in.detach());
  Split sp = split_at(x.shape(), d);
  Tensor out = Tensor::empty(x.shape());
  const float* xp = x.data();
  float* yp = out.data();
  int64_t rows = sp.outer * sp.inner;
#pragma omp parallel for if (x.numel() > kParallelMin)
  for (int64_t r = 0; r < rows; ++r) {
    int64_t o = r / sp.inner, i = r % sp.inner;
    int64_t base = o * sp.n * sp.inner + i;
    softmax_row(xp + base, yp + base, sp.n, sp.inner, log_out);
  }
  if (needs_grad({&x_in})) {
    Tensor y = out.detach();
    record(out, name, {x_in}, [y, sp, log_out](const Tensor& g_in) {
      // softmax:     dx = y * (g - sum(g * y))
      // log_softmax: dx = g - exp(y) * sum(g)
      Tensor g = contiguous(g_in);
      Tensor gx = Tensor::empty(y.shape());
      const float *yp = y.data(), *gp = g.data();
      float* op = gx.data();
      int64_t rows = sp.outer * sp.inner, st = sp.inner;
#pragma omp parallel for if (y.numel() > kParallelMin)
      for (int64_t r = 0; r < rows; ++r) {
        int64_t o = r / sp.inner, i = r % sp.inner;
        int64_t base = o * sp.n * sp.inner + i;
        const float *yr = yp + base, *gr = gp + base;
        float* dr = op + base;
        double acc = 0;
        if (log_out) {
          for (int64_t j = 0; j < sp.n; ++j) acc += gr[j * st];
          float a = (float)acc;
          for (int64_t j = 0; j < sp.n; ++j) dr[j * st] = gr[j * st] - std::exp(yr[j * st]) * a;
        } else {
          for (int64_t j = 0; j < sp.n; ++j) acc += (double)gr[j * st] * yr[j * st];
          float a = (float)acc;
          for (int64_t j = 0; j < sp.n; ++j) dr[j * st] = yr[j * st] * (gr[j * st] - a);
        }
      }
      return std::vector<Tensor>{gx};
    });
  }
  return out;
}

}  // namespace

Tensor softmax(const Tensor& x, int64_t dim) { return softmax_impl(x, dim, false, "softmax"); }
Tensor log_softmax(const Tensor& x, int64_t dim) { return softmax_impl(x, dim, true, "log_softmax"); }

}  // namespace rynn
