// 2-D convolution (im2col + GEMM) and nearest upsampling, NCHW, forward and backward side by side.
//
// Per image n: col (C*kh*kw, Ho*Wo) = im2col(x[n]); out[n] (O, Ho*Wo) = W (O, C*kh*kw) . col + bias.
// Backward per image: dW += g[n] . col^T, dcol = W^T . g[n], dx[n] = col2im(dcol), dbias = sum g.
// The columns are rebuilt in the backward instead of being kept. With at least as many images as threads the
// images run in parallel (single-threaded GEMM each); otherwise the images run in turn with a threaded GEMM.
// A 1x1, stride-1, unpadded convolution uses x[n] itself as the column matrix.
#include "core/ops/conv.h"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/matmul.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {

struct ConvGeo {
  int64_t N, C, H, W, O, kh, kw, Ho, Wo;
  Conv2dOptions opt;
  int64_t rows() const { return C * kh * kw; }  // of the column matrix
  int64_t cols() const { return Ho * Wo; }
  bool direct() const {
    return kh == 1 && kw == 1 && opt.stride == 1 && opt.pad_top == 0 && opt.pad_bottom == 0 && opt.pad_left == 0 &&
           opt.pad_right == 0;
  }
};

// col[(c*kh + i)*kw + j][oy*Wo + ox] = x[c][oy*s - pt + i][ox*s - pl + j], 0 outside the image.
void im2col(const float* x, float* col, const ConvGeo& g) {
  const int64_t s = g.opt.stride;
  for (int64_t c = 0; c < g.C; ++c)
    for (int64_t i = 0; i < g.kh; ++i)
      for (int64_t j = 0; j < g.kw; ++j) {
        float* row = col + ((c * g.kh + i) * g.kw + j) * g.cols();
        const float* xc = x + c * g.H * g.W;
        for (int64_t oy = 0; oy < g.Ho; ++oy) {
          int64_t iy = oy * s - g.opt.pad_top + i;
          float* r = row + oy * g.Wo;
          if (iy < 0 || iy >= g.H) {
            std::fill(r, r + g.Wo, 0.0f);
            continue;
          }
          const float* xr = xc + iy * g.W;
          for (int64_t ox = 0; ox < g.Wo; ++ox) {
            int64_t ix = ox * s - g.opt.pad_left + j;
            r[ox] = (ix >= 0 && ix < g.W) ? xr[ix] : 0.0f;
          }
        }
      }
}

// dx (C, H, W) += the transpose of im2col applied to dcol.
void col2im(const float* col, float* dx, const ConvGeo& g) {
  const int64_t s = g.opt.stride;
  for (int64_t c = 0; c < g.C; ++c)
    for (int64_t i = 0; i < g.kh; ++i)
      for (int64_t j = 0; j < g.kw; ++j) {
        const float* row = col + ((c * g.kh + i) * g.kw + j) * g.cols();
        float* xc = dx + c * g.H * g.W;
        for (int64_t oy = 0; oy < g.Ho; ++oy) {
          int64_t iy = oy * s - g.opt.pad_top + i;
          if (iy < 0 || iy >= g.H) continue;
          const float* r = row + oy * g.Wo;
          float* xr = xc + iy * g.W;
          for (int64_t ox = 0; ox < g.Wo; ++ox) {
            int64_t ix = ox * s - g.opt.pad_left + j;
            if (ix >= 0 && ix < g.W) xr[ix] += r[ox];
          }
        }
      }
}

bool batch_parallel(int64_t N) { return N > 1 && N >= omp_get_max_threads() && !omp_in_parallel(); }

}  // namespace

Tensor conv2d(const Tensor& x_in, const Tensor& weight, const Tensor& bias, const Conv2dOptions& opt) {
  RYNN_CHECK(x_in.dim() == 4 && weight.dim() == 4 && x_in.dtype() == DType::F32 && weight.dtype() == DType::F32 &&
             x_in.size(1) == weight.size(1))
      << "conv2d: x (N, C, H, W) " << to_string(x_in.shape()) << " with weight (O, C, kh, kw) "
      << to_string(weight.shape());
  RYNN_CHECK(opt.stride >= 1 && opt.pad_top >= 0 && opt.pad_bottom >= 0 && opt.pad_left >= 0 && opt.pad_right >= 0)
      << "conv2d: stride " << opt.stride << " and paddings must be positive / non-negative";
  ConvGeo g{x_in.size(0), x_in.size(1), x_in.size(2), x_in.size(3), weight.size(0), weight.size(2), weight.size(3),
            0, 0, opt};
  g.Ho = (g.H + opt.pad_top + opt.pad_bottom - g.kh) / opt.stride + 1;
  g.Wo = (g.W + opt.pad_left + opt.pad_right - g.kw) / opt.stride + 1;
  RYNN_CHECK(g.H + opt.pad_top + opt.pad_bottom >= g.kh && g.W + opt.pad_left + opt.pad_right >= g.kw)
      << "conv2d: kernel " << g.kh << "x" << g.kw << " larger than the padded input " << to_string(x_in.shape());
  if (bias.defined()) {
    RYNN_CHECK(bias.dim() == 1 && bias.size(0) == g.O)
        << "conv2d: bias " << to_string(bias.shape()) << " for " << g.O << " output channels";
  }
  Tensor x = contiguous(x_in.detach()), w = contiguous(weight.detach());
  Tensor b = bias.defined() ? contiguous(bias.detach()) : Tensor();
  Tensor out = Tensor::empty({g.N, g.O, g.Ho, g.Wo});
  const int64_t R = g.rows(), P = g.cols(), xs = g.C * g.H * g.W;
  const float *xp = x.data(), *wp = w.data(), *bp = b.defined() ? b.data() : nullptr;
  float* op = out.data();
#pragma omp parallel if (batch_parallel(g.N))
  {
    std::vector<float> col(g.direct() ? 0 : R * P);
#pragma omp for schedule(static)
    for (int64_t n = 0; n < g.N; ++n) {
      const float* cm = xp + n * xs;
      if (!g.direct()) {
        im2col(cm, col.data(), g);
        cm = col.data();
      }
      float* on = op + n * g.O * P;
      gemm(false, false, g.O, P, R, 1.0f, wp, R, cm, P, 0.0f, on, P);
      if (bp)
        for (int64_t o = 0; o < g.O; ++o)
          for (int64_t p = 0; p < P; ++p) on[o * P + p] += bp[o];
    }
  }

  if (needs_grad({&x_in, &weight, &bias})) {
    bool gx = x_in.requires_grad(), gw = weight.requires_grad(), gb = bias.defined() && bias.requires_grad();
    record(out, "conv2d", {x_in, weight, bias}, [x, w, g, gx, gw, gb](const Tensor& gin) {
      Tensor go = contiguous(gin);
      const int64_t R = g.rows(), P = g.cols(), xs = g.C * g.H * g.W;
      const float *xp = x.data(), *wp = w.data(), *gp = go.data();
      Tensor dx = gx ? Tensor::zeros(x.shape()) : Tensor();
      bool par = batch_parallel(g.N);
      int nthreads = par ? omp_get_max_threads() : 1;
      // Per-thread dW partial sums (O, R), added up after the loop.
      std::vector<std::vector<float>> dw_part(gw ? nthreads : 0, std::vector<float>(g.O * R, 0.0f));
#pragma omp parallel if (par)
      {
        std::vector<float> col((gw && !g.direct()) || (gx && !g.direct()) ? R * P : 0);
        float* dwt = gw ? dw_part[omp_get_thread_num()].data() : nullptr;
#pragma omp for schedule(static)
        for (int64_t n = 0; n < g.N; ++n) {
          const float* gn = gp + n * g.O * P;
          if (gw) {  // dW += g[n] (O, P) . col^T (P, R)
            const float* cm = xp + n * xs;
            if (!g.direct()) {
              im2col(cm, col.data(), g);
              cm = col.data();
            }
            gemm(false, true, g.O, R, P, 1.0f, gn, P, cm, P, 1.0f, dwt, R);
          }
          if (gx) {  // dcol = W^T (R, O) . g[n] (O, P)
            float* dxn = dx.data() + n * xs;
            if (g.direct()) {
              gemm(true, false, R, P, g.O, 1.0f, wp, R, gn, P, 0.0f, dxn, P);
            } else {
              gemm(true, false, R, P, g.O, 1.0f, wp, R, gn, P, 0.0f, col.data(), P);
              col2im(col.data(), dxn, g);
            }
          }
        }
      }
      Tensor dw, db;
      if (gw) {
        dw = Tensor::zeros(w.shape());
        for (auto& part : dw_part)
          for (int64_t i = 0; i < g.O * R; ++i) dw.data()[i] += part[i];
      }
      if (gb) {
        db = Tensor::zeros({g.O});
        for (int64_t n = 0; n < g.N; ++n)
          for (int64_t o = 0; o < g.O; ++o) {
            const float* r = gp + (n * g.O + o) * P;
            double acc = 0;
            for (int64_t p = 0; p < P; ++p) acc += r[p];
            db.data()[o] += (float)acc;
          }
      }
      return std::vector<Tensor>{dx, dw, db};
    });
  }
  return out;
}

// out[n, c, y, x] = x[n, c, y / f, x / f]; backward sums each f x f block.
Tensor upsample_nearest(const Tensor& x_in, int64_t f) {
  RYNN_CHECK(x_in.dim() == 4 && x_in.dtype() == DType::F32 && f >= 1)
      << "upsample_nearest: x must be f32 (N, C, H, W) and factor >= 1, got " << to_string(x_in.shape())
      << " factor " << f;
  const int64_t NC = x_in.size(0) * x_in.size(1), H = x_in.size(2), W = x_in.size(3);
  Tensor x = contiguous(x_in.detach());
  Tensor out = Tensor::empty({x.size(0), x.size(1), H * f, W * f});
  const float* xp = x.data();
  float* op = out.data();
#pragma omp parallel for if (out.numel() > (1 << 16))
  for (int64_t p = 0; p < NC; ++p)
    for (int64_t y = 0; y < H * f; ++y) {
      const float* xr = xp + (p * H + y / f) * W;
      float* orow = op + (p * H * f + y) * W * f;
      for (int64_t xx = 0; xx < W * f; ++xx) orow[xx] = xr[xx / f];
    }
  if (needs_grad({&x_in})) {
    Shape in_shape = x.shape();
    record(out, "upsample_nearest", {x_in}, [in_shape, NC, H, W, f](const Tensor& gin) {
      Tensor g = contiguous(gin);
      Tensor dx = Tensor::zeros(in_shape);
      const float* gp = g.data();
      float* dp = dx.data();
#pragma omp parallel for if (g.numel() > (1 << 16))
      for (int64_t p = 0; p < NC; ++p)
        for (int64_t y = 0; y < H * f; ++y) {
          const float* gr = gp + (p * H * f + y) * W * f;
          float* dr = dp + (p * H + y / f) * W;
          for (int64_t xx = 0; xx < W * f; ++xx) dr[xx / f] += gr[xx];
        }
      return std::vector<Tensor>{dx};
    });
  }
  return out;
}

}  // namespace rynn
