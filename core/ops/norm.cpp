// Normalisations (RMSNorm, LayerNorm, GroupNorm), forward and backward side by side.
// Statistics are accumulated in double; per-row rstd (and mean) are saved for the backward.
#include "core/ops/norm.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {
constexpr int64_t kParallelMin = 1 << 14;

// Per-thread accumulators for parameter gradients (summed over rows in parallel), reduced at the end.
struct ParamGradAcc {
  int64_t n;
  std::vector<std::vector<double>> parts;
  explicit ParamGradAcc(int64_t n_) : n(n_), parts(omp_get_max_threads(), std::vector<double>(n_, 0.0)) {}
  double* mine() { return parts[omp_get_thread_num()].data(); }
  Tensor reduce() const {
    Tensor t = Tensor::zeros({n});
    for (auto& p : parts)
      for (int64_t i = 0; i < n; ++i) t.data()[i] += (float)p[i];
    return t;
  }
};

Tensor as_f32(const Tensor& t) { return t.defined() ? contiguous(t.detach()) : Tensor(); }
}  // namespace

// x (..., D), weight (D) or undefined. y = x * r * w with r = rsqrt(mean(x^2) + eps) per row.
// Backward: xhat = x r, a = g w; dx = r (a - xhat mean(a xhat)); dw = sum_rows g xhat.
Tensor rms_norm(const Tensor& x_in, const Tensor& weight, float eps) {
  RYNN_CHECK(x_in.dtype() == DType::F32 && x_in.dim() >= 1) << "rms_norm: f32 input of rank >= 1 expected";
  const int64_t D = x_in.size(-1), rows = x_in.numel() / std::max<int64_t>(D, 1);
  if (weight.defined()) {
    RYNN_CHECK(weight.dim() == 1 && weight.size(0) == D)
        << "rms_norm: weight " << to_string(weight.shape()) << " for x " << to_string(x_in.shape());
  }
  Tensor x = contiguous(x_in.detach()), w = as_f32(weight);
  Tensor out = Tensor::empty(x.shape());
  Tensor rstd = Tensor::empty({rows});
  const float *xp = x.data(), *wp = w.defined() ? w.data() : nullptr;
  float *yp = out.data(), *rp = rstd.data();
#pragma omp parallel for if (x.numel() > kParallelMin)
  for (int64_t i = 0; i < rows; ++i) {
    const float* xr = xp + i * D;
    float* yr = yp + i * D;
    double ss = 0;
    for (int64_t j = 0; j < D; ++j) ss += (double)xr[j] * xr[j];
    float r = (float)(1.0 / std::sqrt(ss / D + eps));
    rp[i] = r;
    for (int64_t j = 0; j < D; ++j) yr[j] = xr[j] * r * (wp ? wp[j] : 1.0f);
  }
  if (needs_grad({&x_in, &weight})) {
    bool gw = weight.defined() && weight.requires_grad();
    record(out, "rms_norm", {x_in, weight}, [x, w, rstd, rows, D, gw](const Tensor& g_in) {
      Tensor g = contiguous(g_in);
      Tensor dx = Tensor::empty(x.shape());
      const float *xp = x.data(), *wp = w.defined() ? w.data() : nullptr, *gp = g.data(), *rp = rstd.data();
      float* dp = dx.data();
      ParamGradAcc dw(gw ? D : 0);
#pragma omp parallel if (x.numel() > kParallelMin)
      {
        double* dwp = gw ? dw.mine() : nullptr;
#pragma omp for
        for (int64_t i = 0; i < rows; ++i) {
          const float *xr = xp + i * D, *gr = gp + i * D;
          float* dr = dp + i * D;
          float r = rp[i];
          double dot = 0;
          for (int64_t j = 0; j < D; ++j) dot += (double)gr[j] * (wp ? wp[j] : 1.0f) * xr[j] * r;
          float c = (float)(dot / D);
          for (int64_t j = 0; j < D; ++j) {
            float xh = xr[j] * r;
            dr[j] = r * (gr[j] * (wp ? wp[j] : 1.0f) - xh * c);
            if (dwp) dwp[j] += (double)gr[j] * xh;
          }
        }
      }
      return std::vector<Tensor>{dx, gw ? dw.reduce() : Tensor()};
    });
  }
  return out;
}

namespace {
// Normalise `rows` rows of length D: y = (x - mu) r * w[p] + b[p], with p = (row % prows) * D + j, i.e. the affine
// parameters cover `prows` consecutive rows (1 for weight (D), H for a per-head weight (H, D)).
struct RowNorm {
  int64_t rows, D, prows;
};

Tensor layer_norm_rows(const Tensor& x_in, const Tensor& weight, const Tensor& bias, float eps, RowNorm geo,
                       const char* name) {
  Tensor x = contiguous(x_in.detach()), w = as_f32(weight), b = as_f32(bias);
  const int64_t rows = geo.rows, D = geo.D, prows = geo.prows;
  Tensor out = Tensor::empty(x.shape());
  Tensor mean_t = Tensor::empty({rows}), rstd = Tensor::empty({rows});
  const float *xp = x.data(), *wp = w.defined() ? w.data() : nullptr, *bp = b.defined() ? b.data() : nullptr;
  float *yp = out.data(), *mp = mean_t.data(), *rp = rstd.data();
#pragma omp parallel for if (x.numel() > kParallelMin)
  for (int64_t i = 0; i < rows; ++i) {
    const float* xr = xp + i * D;
    float* yr = yp + i * D;
    double s = 0, ss = 0;
    for (int64_t j = 0; j < D; ++j) s += xr[j];
    double mu = s / D;
    for (int64_t j = 0; j < D; ++j) ss += (xr[j] - mu) * (xr[j] - mu);
    float r = (float)(1.0 / std::sqrt(ss / D + eps)), m = (float)mu;
    mp[i] = m;
    rp[i] = r;
    int64_t po = (i % prows) * D;
    for (int64_t j = 0; j < D; ++j)
      yr[j] = (xr[j] - m) * r * (wp ? wp[po + j] : 1.0f) + (bp ? bp[po + j] : 0.0f);
  }
  if (needs_grad({&x_in, &weight, &bias})) {
    bool gw = weight.defined() && weight.requires_grad(), gb = bias.defined() && bias.requires_grad();
    Shape wshape = weight.defined() ? weight.shape() : Shape{}, bshape = bias.defined() ? bias.shape() : Shape{};
    record(out, name, {x_in, weight, bias},
           [x, w, mean_t, rstd, rows, D, prows, gw, gb, wshape, bshape](const Tensor& g_in) {
             // xhat = (x - mu) r, a = g w:  dx = r (a - mean(a) - xhat mean(a xhat)); dw = sum g xhat; db = sum g.
             Tensor g = contiguous(g_in);
             Tensor dx = Tensor::empty(x.shape());
             const float *xp = x.data(), *wp = w.defined() ? w.data() : nullptr, *gp = g.data();
             const float *mp = mean_t.data(), *rp = rstd.data();
             float* dp = dx.data();
             ParamGradAcc dw(gw ? prows * D : 0), db(gb ? prows * D : 0);
#pragma omp parallel if (x.numel() > kParallelMin)
             {
               double* dwp = gw ? dw.mine() : nullptr;
               double* dbp = gb ? db.mine() : nullptr;
#pragma omp for
               for (int64_t i = 0; i < rows; ++i) {
                 const float *xr = xp + i * D, *gr = gp + i * D;
                 float* dr = dp + i * D;
                 float m = mp[i], r = rp[i];
                 int64_t po = (i % prows) * D;
                 double sa = 0, sax = 0;
                 for (int64_t j = 0; j < D; ++j) {
                   float a = gr[j] * (wp ? wp[po + j] : 1.0f);
                   sa += a;
                   sax += (double)a * (xr[j] - m) * r;
                 }
                 float ca = (float)(sa / D), cax = (float)(sax / D);
                 for (int64_t j = 0; j < D; ++j) {
                   float xh = (xr[j] - m) * r;
                   float a = gr[j] * (wp ? wp[po + j] : 1.0f);
                   dr[j] = r * (a - ca - xh * cax);
                   if (dwp) dwp[po + j] += (double)gr[j] * xh;
                   if (dbp) dbp[po + j] += gr[j];
                 }
               }
             }
             return std::vector<Tensor>{dx, gw ? reshape(dw.reduce(), wshape) : Tensor(),
                                        gb ? reshape(db.reduce(), bshape) : Tensor()};
           });
  }
  return out;
}
}  // namespace

Tensor layer_norm(const Tensor& x, const Tensor& weight, const Tensor& bias, float eps) {
  RYNN_CHECK(x.dtype() == DType::F32 && x.dim() >= 1) << "layer_norm: f32 input of rank >= 1 expected";
  const int64_t D = x.size(-1);
  // weight/bias: the shape of x's trailing dims, (D) or (H, D).
  const Tensor& p = weight.defined() ? weight : bias;
  int64_t prows = 1;
  if (p.defined()) {
    RYNN_CHECK(p.dim() >= 1 && p.dim() <= x.dim() && p.size(-1) == D)
        << "layer_norm: weight/bias " << to_string(p.shape()) << " must be x's trailing dims, x " << to_string(x.shape());
    for (int64_t i = 1; i <= p.dim(); ++i)
      RYNN_CHECK(p.size(-i) == x.size(-i))
          << "layer_norm: weight/bias " << to_string(p.shape()) << " must be x's trailing dims, x " << to_string(x.shape());
    prows = p.numel() / D;
  }
  if (weight.defined() && bias.defined()) {
    RYNN_CHECK(weight.shape() == bias.shape())
        << "layer_norm: weight " << to_string(weight.shape()) << " vs bias " << to_string(bias.shape());
  }
  return layer_norm_rows(x, weight, bias, eps, {x.numel() / std::max<int64_t>(D, 1), D, prows}, "layer_norm");
}

// x (N, C, *spatial), G groups of C/G channels. Stats per (n, g) over C/G * spatial values; affine per channel.
Tensor group_norm(const Tensor& x_in, int64_t groups, const Tensor& weight, const Tensor& bias, float eps) {
  RYNN_CHECK(x_in.dtype() == DType::F32 && x_in.dim() >= 2) << "group_norm: f32 (N, C, ...) expected, got "
                                                            << to_string(x_in.shape());
  const int64_t N = x_in.size(0), C = x_in.size(1);
  RYNN_CHECK(groups > 0 && C % groups == 0) << "group_norm: " << C << " channels in " << groups << " groups";
  for (const Tensor* p : {&weight, &bias})
    if (p->defined()) {
      RYNN_CHECK(p->dim() == 1 && p->size(0) == C)
          << "group_norm: weight/bias " << to_string(p->shape()) << " for " << C << " channels";
    }
  const int64_t S = x_in.numel() / std::max<int64_t>(N * C, 1), cg = C / groups, L = cg * S;
  const int64_t rows = N * groups;
  Tensor x = contiguous(x_in.detach()), w = as_f32(weight), b = as_f32(bias);
  Tensor out = Tensor::empty(x.shape());
  Tensor mean_t = Tensor::empty({rows}), rstd = Tensor::empty({rows});
  const float *xp = x.data(), *wp = w.defined() ? w.data() : nullptr, *bp = b.defined() ? b.data() : nullptr;
  float *yp = out.data(), *mp = mean_t.data(), *rp = rstd.data();
  // Row i = (n, g) is the contiguous block x[i * L, (i + 1) * L); channel of element k is g * cg + k / S.
#pragma omp parallel for if (x.numel() > kParallelMin)
  for (int64_t i = 0; i < rows; ++i) {
    const float* xr = xp + i * L;
    float* yr = yp + i * L;
    double s = 0, ss = 0;
    for (int64_t k = 0; k < L; ++k) s += xr[k];
    double mu = s / L;
    for (int64_t k = 0; k < L; ++k) ss += (xr[k] - mu) * (xr[k] - mu);
    float r = (float)(1.0 / std::sqrt(ss / L + eps)), m = (float)mu;
    mp[i] = m;
    rp[i] = r;
    int64_t c0 = (i % groups) * cg;
    for (int64_t c = 0; c < cg; ++c) {
      float wc = wp ? wp[c0 + c] : 1.0f, bc = bp ? bp[c0 + c] : 0.0f;
      for (int64_t s2 = 0; s2 < S; ++s2) yr[c * S + s2] = (xr[c * S + s2] - m) * r * wc + bc;
    }
  }
  if (needs_grad({&x_in, &weight, &bias})) {
    bool gw = weight.defined() && weight.requires_grad(), gb = bias.defined() && bias.requires_grad();
    record(out, "group_norm", {x_in, weight, bias},
           [x, w, mean_t, rstd, rows, groups, cg, S, L, C, gw, gb](const Tensor& g_in) {
             // Same as layer_norm over each (n, g) block, with a = g * w[channel].
             Tensor g = contiguous(g_in);
             Tensor dx = Tensor::empty(x.shape());
             const float *xp = x.data(), *wp = w.defined() ? w.data() : nullptr, *gp = g.data();
             const float *mp = mean_t.data(), *rp = rstd.data();
             float* dp = dx.data();
             ParamGradAcc dw(gw ? C : 0), db(gb ? C : 0);
#pragma omp parallel if (x.numel() > kParallelMin)
             {
               double* dwp = gw ? dw.mine() : nullptr;
               double* dbp = gb ? db.mine() : nullptr;
#pragma omp for
               for (int64_t i = 0; i < rows; ++i) {
                 const float *xr = xp + i * L, *gr = gp + i * L;
                 float* dr = dp + i * L;
                 float m = mp[i], r = rp[i];
                 int64_t c0 = (i % groups) * cg;
                 double sa = 0, sax = 0;
                 for (int64_t c = 0; c < cg; ++c) {
                   float wc = wp ? wp[c0 + c] : 1.0f;
                   double sg = 0, sgx = 0;
                   for (int64_t k = c * S; k < (c + 1) * S; ++k) {
                     float xh = (xr[k] - m) * r;
                     sg += gr[k];
                     sgx += (double)gr[k] * xh;
                   }
                   sa += wc * sg;
                   sax += wc * sgx;
                   if (dwp) dwp[c0 + c] += sgx;
                   if (dbp) dbp[c0 + c] += sg;
                 }
                 float ca = (float)(sa / L), cax = (float)(sax / L);
                 for (int64_t c = 0; c < cg; ++c) {
                   float wc = wp ? wp[c0 + c] : 1.0f;
                   for (int64_t k = c * S; k < (c + 1) * S; ++k) {
                     float xh = (xr[k] - m) * r;
                     dr[k] = r * (gr[k] * wc - ca - xh * cax);
                   }
                 }
               }
             }
             return std::vector<Tensor>{dx, gw ? dw.reduce() : Tensor(), gb ? db.reduce() : Tensor()};
           });
  }
  return out;
}

}  // namespace rynn
