// Fused scaled-dot-product attention with a boolean mask, forward and backward side by side.
//
// q (B, H, Tq, Dh), k and v (B, H, Tk, Dh), any strides with a unit last stride (a permuted (B, T, H, Dh)
// projection is read in place); mask u8 (B or 1, Tq, Tk) or (Tq, Tk), 1 = may attend; output (B, H, Tq, Dh).
//
// Each (b, h) is one task of an OpenMP loop; inside it the query rows are processed in blocks of kRowBlock rows,
// and only the key columns [c0, c1) that some row of the block may see are touched (a causal mask skips the
// upper triangle). Per block:
//   forward:  S = scale Q K^T (core GEMM, single-threaded inside the parallel loop), masked, P = softmax(S),
//             O = P V, lse = max + log(sum) saved per row.
//   backward: P = exp(scale Q K^T - lse) recomputed, D = rowsum(dO * O),
//             dV += P^T dO, dP = dO V^T, dS = P * (dP - D), dQ = scale dS K, dK += scale dS^T Q.
// So a thread holds at most two (kRowBlock x Tk) blocks, never a (Tq x Tk) one. A fully masked row has
// lse = -inf, outputs 0 and passes no gradient.
#include "core/ops/attention.h"

#include <omp.h>

#include "core/ops/row_math.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/matmul.h"
#include "core/ops/shape_ops.h"
#include "core/ops/softmax.h"

namespace rynn {

namespace {

constexpr int64_t kRowBlock = 64;
constexpr float kNegInf = -std::numeric_limits<float>::infinity();

// One of q, k, v: element (b, h, t, d) at p[b * sb + h * sh + t * st + d].
struct HeadMat {
  const float* p;
  int64_t sb, sh, st;
  const float* at(int64_t b, int64_t h) const { return p + b * sb + h * sh; }
};

Tensor unit_last_stride(const Tensor& t) {
  Tensor d = t.detach();
  return d.strides()[3] == 1 || d.size(3) == 1 ? d : contiguous(d);
}

HeadMat head_mat(const Tensor& t) {
  return {t.data(), t.strides()[0], t.strides()[1], t.strides()[2]};
}

// The geometry shared by forward and backward: sizes, the mask and, per (mask batch, row block), the
// range [c0, c1) of key columns that some row of the block may attend to (c0 >= c1: the block sees nothing).
struct AttnPlan {
  int64_t B, H, Tq, Tk, Dh, nblk, mb;  // mb: batches of the mask (1 = shared)
  float scale;
  Tensor mask;                   // u8 (mb, Tq, Tk) contiguous, or undefined (all visible)
  std::vector<int64_t> c0, c1;  // (mb, nblk)
  const uint8_t* mask_row(int64_t b, int64_t i) const {
    return mask.defined() ? mask.data_u8() + ((mb == 1 ? 0 : b) * Tq + i) * Tk : nullptr;
  }
};

AttnPlan make_plan(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask, float scale) {
  RYNN_CHECK(q.dim() == 4 && k.dim() == 4 && v.dim() == 4 && q.dtype() == DType::F32 && k.dtype() == DType::F32 &&
             v.dtype() == DType::F32)
      << "attention: q, k, v must be f32 (B, H, T, Dh), got " << to_string(q.shape()) << ", " << to_string(k.shape())
      << ", " << to_string(v.shape());
  AttnPlan pl;
  pl.B = q.size(0), pl.H = q.size(1), pl.Tq = q.size(2), pl.Dh = q.size(3), pl.Tk = k.size(2);
  RYNN_CHECK(k.shape() == v.shape() && k.size(0) == pl.B && k.size(1) == pl.H && k.size(3) == pl.Dh)
      << "attention: q " << to_string(q.shape()) << ", k " << to_string(k.shape()) << ", v " << to_string(v.shape());
  pl.scale = scale != 0.0f ? scale : 1.0f / std::sqrt((float)pl.Dh);
  pl.nblk = (pl.Tq + kRowBlock - 1) / kRowBlock;
  pl.mb = 1;
  if (mask.defined()) {
    bool ok = mask.dtype() == DType::U8 && (mask.dim() == 2 || mask.dim() == 3) && mask.size(-2) == pl.Tq &&
              mask.size(-1) == pl.Tk && (mask.dim() == 2 || mask.size(0) == 1 || mask.size(0) == pl.B);
    RYNN_CHECK(ok) << "attention: mask must be u8 (B, Tq, Tk) or (Tq, Tk) for q " << to_string(q.shape()) << ", k "
                   << to_string(k.shape()) << ", got " << dtype_name(mask.dtype()) << " " << to_string(mask.shape());
    pl.mask = contiguous(mask);
    pl.mb = mask.dim() == 3 ? mask.size(0) : 1;
  }
  pl.c0.assign(pl.mb * pl.nblk, pl.Tk);
  pl.c1.assign(pl.mb * pl.nblk, 0);
  for (int64_t b = 0; b < pl.mb; ++b)
    for (int64_t i = 0; i < pl.Tq; ++i) {
      int64_t blk = b * pl.nblk + i / kRowBlock;
      const uint8_t* m = pl.mask_row(b, i);
      if (!m) {
        pl.c0[blk] = 0, pl.c1[blk] = pl.Tk;
        continue;
      }
      int64_t lo = 0, hi = pl.Tk;
      while (lo < pl.Tk && !m[lo]) ++lo;
      while (hi > lo && !m[hi - 1]) --hi;
      if (lo < hi) pl.c0[blk] = std::min(pl.c0[blk], lo), pl.c1[blk] = std::max(pl.c1[blk], hi);
    }
  return pl;
}

// Row i of the block: s (nc) holds scale q.k for columns [c0, c0 + nc). Masked entries become exactly 0.
// Forward (lse_in == nullptr): s = softmax(s), returns lse. Backward: s = exp(s - *lse_in).
float probabilities(float* s, const uint8_t* m, int64_t nc, const float* lse_in) {
  if (lse_in) {
    if (*lse_in == kNegInf) {
      std::fill(s, s + nc, 0.0f);
      return kNegInf;
    }
    exp_shift(s, *lse_in, 1.0f, s, nc);
    if (m)
      for (int64_t j = 0; j < nc; ++j) s[j] = m[j] ? s[j] : 0.0f;
    return *lse_in;
  }
  float mx = kNegInf;
  if (m) {
    for (int64_t j = 0; j < nc; ++j) {
      s[j] = m[j] ? s[j] : kNegInf;
      mx = std::max(mx, s[j]);
    }
  } else {
    mx = max_f32(s, nc);
  }
  if (mx == kNegInf) {  // fully masked row
    std::fill(s, s + nc, 0.0f);
    return kNegInf;
  }
  exp_shift(s, mx, 1.0f, s, nc);
  if (m)
    for (int64_t j = 0; j < nc; ++j) s[j] = m[j] ? s[j] : 0.0f;
  float sum = (float)sum_f64(s, nc);
  float inv = 1.0f / sum;
  for (int64_t j = 0; j < nc; ++j) s[j] *= inv;
  return mx + std::log(sum);
}

bool run_parallel(const AttnPlan& pl) { return pl.B * pl.H > 1 && omp_get_max_threads() > 1 && !omp_in_parallel(); }

}  // namespace

Tensor attention(const Tensor& q_in, const Tensor& k_in, const Tensor& v_in, const Tensor& mask, float scale) {
  AttnPlan pl = make_plan(q_in, k_in, v_in, mask, scale);
  Tensor q = unit_last_stride(q_in), k = unit_last_stride(k_in), v = unit_last_stride(v_in);
  const int64_t B = pl.B, H = pl.H, Tq = pl.Tq, Dh = pl.Dh;
  Tensor out = Tensor::empty({B, H, Tq, Dh});
  Tensor lse = Tensor::empty({B, H, Tq});
  HeadMat Q = head_mat(q), K = head_mat(k), V = head_mat(v);
  float* op = out.data();
  float* lp = lse.data();
#pragma omp parallel if (run_parallel(pl))
  {
    std::vector<float> sbuf(kRowBlock * pl.Tk);
#pragma omp for schedule(static)
    for (int64_t bh = 0; bh < B * H; ++bh) {
      int64_t b = bh / H, h = bh % H, mbi = pl.mb == 1 ? 0 : b;
      const float *qh = Q.at(b, h), *kh = K.at(b, h), *vh = V.at(b, h);
      float* oh = op + bh * Tq * Dh;
      float* lh = lp + bh * Tq;
      for (int64_t blk = 0; blk < pl.nblk; ++blk) {
        int64_t r0 = blk * kRowBlock, nr = std::min(kRowBlock, Tq - r0);
        int64_t c0 = pl.c0[mbi * pl.nblk + blk], nc = pl.c1[mbi * pl.nblk + blk] - c0;
        if (nc <= 0) {
          std::fill(oh + r0 * Dh, oh + (r0 + nr) * Dh, 0.0f);
          std::fill(lh + r0, lh + r0 + nr, kNegInf);
          continue;
        }
        float* S = sbuf.data();
        gemm(false, true, nr, nc, Dh, pl.scale, qh + r0 * Q.st, Q.st, kh + c0 * K.st, K.st, 0.0f, S, nc);
        for (int64_t i = 0; i < nr; ++i) {
          const uint8_t* m = pl.mask_row(b, r0 + i);
          lh[r0 + i] = probabilities(S + i * nc, m ? m + c0 : nullptr, nc, nullptr);
        }
        gemm(false, false, nr, Dh, nc, 1.0f, S, nc, vh + c0 * V.st, V.st, 0.0f, oh + r0 * Dh, Dh);
      }
    }
  }

  if (needs_grad({&q_in, &k_in, &v_in})) {
    bool gq = q_in.requires_grad(), gk = k_in.requires_grad(), gv = v_in.requires_grad();
    Tensor o = out.detach();
    record(out, "attention", {q_in, k_in, v_in}, [pl, q, k, v, o, lse, gq, gk, gv](const Tensor& g_in) {
      const int64_t B = pl.B, H = pl.H, Tq = pl.Tq, Tk = pl.Tk, Dh = pl.Dh;
      Tensor g = contiguous(g_in);
      Tensor dq = Tensor::empty({B, H, Tq, Dh}), dk = Tensor::zeros({B, H, Tk, Dh}), dv = Tensor::zeros({B, H, Tk, Dh});
      HeadMat Q = head_mat(q), K = head_mat(k), V = head_mat(v);
      const float *gp = g.data(), *opp = o.data(), *lp = lse.data();
      float *dqp = dq.data(), *dkp = dk.data(), *dvp = dv.data();
#pragma omp parallel if (run_parallel(pl))
      {
        std::vector<float> pbuf(kRowBlock * Tk), dpbuf(kRowBlock * Tk), dvec(Tq);
#pragma omp for schedule(static)
        for (int64_t bh = 0; bh < B * H; ++bh) {
          int64_t b = bh / H, h = bh % H, mbi = pl.mb == 1 ? 0 : b;
          const float *qh = Q.at(b, h), *kh = K.at(b, h), *vh = V.at(b, h);
          const float *doh = gp + bh * Tq * Dh, *oh = opp + bh * Tq * Dh, *lh = lp + bh * Tq;
          float *dqh = dqp + bh * Tq * Dh, *dkh = dkp + bh * Tk * Dh, *dvh = dvp + bh * Tk * Dh;
          for (int64_t i = 0; i < Tq; ++i) {  // D = rowsum(dO * O)
            float acc = 0;
            for (int64_t d = 0; d < Dh; ++d) acc += doh[i * Dh + d] * oh[i * Dh + d];
            dvec[i] = acc;
          }
          for (int64_t blk = 0; blk < pl.nblk; ++blk) {
            int64_t r0 = blk * kRowBlock, nr = std::min(kRowBlock, Tq - r0);
            int64_t c0 = pl.c0[mbi * pl.nblk + blk], nc = pl.c1[mbi * pl.nblk + blk] - c0;
            if (nc <= 0) {
              std::fill(dqh + r0 * Dh, dqh + (r0 + nr) * Dh, 0.0f);
              continue;
            }
            float *P = pbuf.data(), *dP = dpbuf.data();
            gemm(false, true, nr, nc, Dh, pl.scale, qh + r0 * Q.st, Q.st, kh + c0 * K.st, K.st, 0.0f, P, nc);
            for (int64_t i = 0; i < nr; ++i) {
              const uint8_t* m = pl.mask_row(b, r0 + i);
              probabilities(P + i * nc, m ? m + c0 : nullptr, nc, lh + r0 + i);
            }
            const float* dob = doh + r0 * Dh;
            gemm(true, false, nc, Dh, nr, 1.0f, P, nc, dob, Dh, 1.0f, dvh + c0 * Dh, Dh);           // dV += P^T dO
            gemm(false, true, nr, nc, Dh, 1.0f, dob, Dh, vh + c0 * V.st, V.st, 0.0f, dP, nc);        // dP = dO V^T
            for (int64_t i = 0; i < nr; ++i) {                                                        // dS
              float* ds = dP + i * nc;
              const float* pr = P + i * nc;
              const float dv = dvec[r0 + i];
              for (int64_t j = 0; j < nc; ++j) ds[j] = pr[j] * (ds[j] - dv);
            }
            gemm(false, false, nr, Dh, nc, pl.scale, dP, nc, kh + c0 * K.st, K.st, 0.0f, dqh + r0 * Dh, Dh);
            gemm(true, false, nc, Dh, nr, pl.scale, dP, nc, qh + r0 * Q.st, Q.st, 1.0f, dkh + c0 * Dh, Dh);
          }
        }
      }
      return std::vector<Tensor>{gq ? dq : Tensor(), gk ? dk : Tensor(), gv ? dv : Tensor()};
    });
  }
  return out;
}

// softmax(masked_fill(scale q k^T, !mask, -1e30)) * mask . v: the multiply by the mask makes fully masked
// rows 0, as in the fused kernel.
Tensor attention_reference(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask, float scale) {
  AttnPlan pl = make_plan(q, k, v, mask, scale);
  Tensor s = rynn::scale(matmul(q, transpose(k, -1, -2)), pl.scale);  // (B, H, Tq, Tk)
  if (!mask.defined()) return matmul(softmax(s, -1), v);
  Tensor m = contiguous(mask);
  Tensor inv = Tensor::empty(m.shape(), DType::U8), mf = Tensor::empty(m.shape());
  for (int64_t i = 0; i < m.numel(); ++i) {
    inv.data_u8()[i] = m.data_u8()[i] ? 0 : 1;
    mf.data()[i] = m.data_u8()[i] ? 1.0f : 0.0f;
  }
  Shape ms = m.dim() == 3 ? Shape{m.size(0), 1, pl.Tq, pl.Tk} : Shape{pl.Tq, pl.Tk};
  Tensor p = mul(softmax(masked_fill(s, reshape(inv, ms), -1e30f), -1), reshape(mf, ms));
  return matmul(p, v);
}

}  // namespace rynn
