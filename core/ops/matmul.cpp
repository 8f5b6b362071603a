#include "core/ops/matmul.h"

#include <omp.h>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {
// How a 2-D slice of a tensor is laid out: row-major with leading dim ld, or transposed (column-major).
struct MatLayout {
  bool trans;  // true: element (i,j) at i + j*ld
  int64_t ld;
};

bool layout_of(const Tensor& t, MatLayout* l) {
  int64_t r = t.dim();
  int64_t rows = t.shape()[r - 2], cols = t.shape()[r - 1];
  int64_t s0 = t.strides()[r - 2], s1 = t.strides()[r - 1];
  if ((s1 == 1 || cols == 1) && s0 >= cols) {
    *l = {false, std::max<int64_t>(s0, 1)};
    return true;
  }
  if ((s0 == 1 || rows == 1) && s1 >= rows) {
    *l = {true, std::max<int64_t>(s1, 1)};
    return true;
  }
  return false;
}

// Batch offsets (in elements) of every matrix of t over its leading dims.
std::vector<int64_t> batch_offsets(const Tensor& t, int64_t batch) {
  std::vector<int64_t> offs(batch);
  int64_t r = t.dim() - 2;
  for (int64_t b = 0; b < batch; ++b) {
    int64_t rem = b, off = t.offset();
    for (int64_t d = r - 1; d >= 0; --d) {
      off += (rem % t.shape()[d]) * t.strides()[d];
      rem /= t.shape()[d];
    }
    offs[b] = off;
  }
  return offs;
}

void gemm_layout(const float* A, MatLayout la, const float* B, MatLayout lb, float* C, int64_t M, int64_t N,
                 int64_t K) {
  gemm(la.trans, lb.trans, M, N, K, 1.0f, A, la.ld, B, lb.ld, 0.0f, C, N);
}
}  // namespace

Tensor matmul(const Tensor& a_in, const Tensor& b_in) {
  RYNN_CHECK(a_in.dim() >= 2 && b_in.dim() >= 2)
      << "matmul: need rank >= 2, got " << to_string(a_in.shape()) << " . " << to_string(b_in.shape());
  int64_t M = a_in.shape()[a_in.dim() - 2], K = a_in.shape()[a_in.dim() - 1];
  int64_t K2 = b_in.shape()[b_in.dim() - 2], N = b_in.shape()[b_in.dim() - 1];
  RYNN_CHECK(K == K2) << "matmul: " << to_string(a_in.shape()) << " . " << to_string(b_in.shape());
  bool shared_b = b_in.dim() == 2;
  Shape batch_shape(a_in.shape().begin(), a_in.shape().end() - 2);
  if (!shared_b) {
    Shape bb(b_in.shape().begin(), b_in.shape().end() - 2);
    RYNN_CHECK(bb == batch_shape) << "matmul: batch dims differ: " << to_string(a_in.shape()) << " . "
                                  << to_string(b_in.shape());
  }
  int64_t batch = numel(batch_shape);
  Tensor a = a_in.detach(), b = b_in.detach();
  MatLayout la, lb;
  if (!layout_of(a, &la)) {
    a = contiguous(a);
    layout_of(a, &la);
  }
  if (!layout_of(b, &lb)) {
    b = contiguous(b);
    layout_of(b, &lb);
  }
  Shape out_shape = batch_shape;
  out_shape.push_back(M);
  out_shape.push_back(N);
  Tensor out = Tensor::empty(out_shape);
  const float* pa = static_cast<const float*>(a.impl()->storage->data());
  const float* pb = static_cast<const float*>(b.impl()->storage->data());
  float* pc = out.data();

  // A batch of row-major A's times one B: one big GEMM when the batch is evenly strided.
  bool flat = shared_b && !la.trans && (batch == 1 || (a.is_contiguous()));
  if (flat) {
    gemm_layout(pa + a.offset(), {false, la.ld}, pb + b.offset(), lb, pc, batch * M, N, K);
  } else {
    auto oa = batch_offsets(a, batch);
    std::vector<int64_t> ob = shared_b ? std::vector<int64_t>(batch, b.offset()) : batch_offsets(b, batch);
    bool par = batch >= 2 && batch * M * N * K >= (1 << 18) && omp_get_max_threads() > 1 && !omp_in_parallel();
#pragma omp parallel for if (par) schedule(static)
    for (int64_t i = 0; i < batch; ++i) gemm_layout(pa + oa[i], la, pb + ob[i], lb, pc + i * M * N, M, N, K);
  }

  if (needs_grad({&a_in, &b_in})) {
    bool ga = a_in.requires_grad(), gb = b_in.requires_grad();
    Tensor ad = a_in.detach(), bd = b_in.detach();
    record(out, "matmul", {a_in, b_in}, [ad, bd, ga, gb, shared_b, K, N](const Tensor& g) {
      Tensor gra, grb;
      if (ga) gra = matmul(g, transpose(bd, -1, -2));  // (..., M, N) . (N, K)
      if (gb) {
        if (shared_b) {
          Tensor a2 = reshape(ad, {-1, K});  // (B*M, K)
          Tensor g2 = reshape(g, {-1, N});   // (B*M, N)
          grb = matmul(transpose(a2, 0, 1), g2);
        } else {
          grb = matmul(transpose(ad, -1, -2), g);
        }
      }
      return std::vector<Tensor>{gra, grb};
    });
  }
  return out;
}

Tensor linear(const Tensor& x, const Tensor& w, const Tensor& bias) {
  RYNN_CHECK(w.dim() == 2 && x.size(-1) == w.size(1))
      << "linear: x " << to_string(x.shape()) << " with weight " << to_string(w.shape()) << " (out, in)";
  Tensor y = matmul(x, transpose(w, 0, 1));
  if (bias.defined()) y = add(y, bias);
  return y;
}

}  // namespace rynn
