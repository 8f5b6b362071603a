#include "core/ops/reduce.h"

#include <algorithm>
#include <limits>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {

std::vector<bool> reduced_mask(const Tensor& x, const std::vector<int64_t>& dims, const char* op) {
  std::vector<bool> red(x.dim(), dims.empty());
  for (auto d : dims) red[wrap_dim(d, x.dim(), op)] = true;
  return red;
}

// Sum of contiguous x over the dims marked in `red`, with kept (size 1) dims.
Tensor sum_keep(const Tensor& xin, const std::vector<bool>& red) {
  Tensor x = contiguous(xin.detach());
  int64_t r = x.dim();
  Shape keep = x.shape();
  for (int64_t i = 0; i < r; ++i)
    if (red[i]) keep[i] = 1;
  Tensor out = Tensor::zeros(keep);
  const float* p = x.data();
  float* o = out.data();
  int64_t n = x.numel();
  if (n == 0) return out;
  // Split into prefix/suffix patterns when possible.
  int64_t last_red = -1, last_keep = -1;
  for (int64_t i = 0; i < r; ++i)
    if (red[i] && x.shape()[i] != 1) last_red = i;
  for (int64_t i = 0; i < r; ++i)
    if (!red[i] && x.shape()[i] != 1) last_keep = i;
  bool suffix = true, prefix = true;  // reduced dims all after kept ones / all before
  for (int64_t i = 0; i < r; ++i) {
    if (x.shape()[i] == 1) continue;
    if (red[i] && i < last_keep) suffix = false;
    if (!red[i] && i < last_red) prefix = false;
  }
  int64_t rows = out.numel(), cols = n / std::max<int64_t>(rows, 1);
  if (suffix) {  // (rows, cols) -> (rows)
#pragma omp parallel for if (n > (1 << 16))
    for (int64_t i = 0; i < rows; ++i) {
      double acc = 0;
      const float* row = p + i * cols;
      for (int64_t j = 0; j < cols; ++j) acc += row[j];
      o[i] = (float)acc;
    }
    return out;
  }
  if (prefix) {  // (R, C) -> (C) with C = out.numel()
    int64_t C = rows, R = n / C;
#pragma omp parallel for if (n > (1 << 16))
    for (int64_t c0 = 0; c0 < C; c0 += 256) {
      int64_t c1 = std::min(C, c0 + 256);
      std::vector<double> acc(c1 - c0, 0.0);
      for (int64_t i = 0; i < R; ++i) {
        const float* row = p + i * C;
        for (int64_t c = c0; c < c1; ++c) acc[c - c0] += row[c];
      }
      for (int64_t c = c0; c < c1; ++c) o[c] = (float)acc[c - c0];
    }
    return out;
  }
  // Generic: walk x in order, accumulate into out through strides with 0 on reduced dims.
  Shape ost = contiguous_strides(keep);
  for (int64_t i = 0; i < r; ++i)
    if (red[i]) ost[i] = 0;
  std::vector<int64_t> idx(r, 0);
  int64_t off = 0;
  for (int64_t e = 0; e < n; ++e) {
    o[off] += p[e];
    for (int64_t d = r - 1; d >= 0; --d) {
      off += ost[d];
      if (++idx[d] < x.shape()[d]) break;
      off -= ost[d] * x.shape()[d];
      idx[d] = 0;
    }
  }
  return out;
}

Shape squeeze_reduced(const Shape& keep, const std::vector<bool>& red) {
  Shape s;
  for (size_t i = 0; i < keep.size(); ++i)
    if (!red[i]) s.push_back(keep[i]);
  return s;
}

}  // namespace

Tensor sum(const Tensor& x, std::vector<int64_t> dims, bool keepdim) {
  auto red = reduced_mask(x, dims, "sum");
  Tensor k = sum_keep(x, red);
  Shape keep = k.shape();
  Tensor out = keepdim ? k : make_view(k, squeeze_reduced(keep, red), contiguous_strides(squeeze_reduced(keep, red)), 0);
  if (needs_grad({&x})) {
    Shape in_shape = x.shape();
    record(out, "sum", {x}, [in_shape, keep](const Tensor& g) {
      return std::vector<Tensor>{contiguous(expand(reshape(g, keep), in_shape))};
    });
  }
  return out;
}

Tensor mean(const Tensor& x, std::vector<int64_t> dims, bool keepdim) {
  auto red = reduced_mask(x, dims, "mean");
  int64_t count = 1;
  for (int64_t i = 0; i < x.dim(); ++i)
    if (red[i]) count *= x.shape()[i];
  RYNN_CHECK(count > 0) << "mean over an empty dimension of " << to_string(x.shape());
  return scale(sum(x, dims, keepdim), 1.0f / (float)count);
}

Tensor sum_to(const Tensor& x, const Shape& shape) {
  if (x.shape() == shape) return x;
  int64_t r = x.dim(), k = shape.size();
  RYNN_CHECK(k <= r) << "sum_to: " << to_string(x.shape()) << " -> " << to_string(shape);
  std::vector<bool> red(r, false);
  for (int64_t i = 0; i < r; ++i) {
    int64_t j = i - (r - k);
    if (j < 0)
      red[i] = true;
    else if (shape[j] == 1 && x.shape()[i] != 1)
      red[i] = true;
    else
      RYNN_CHECK(shape[j] == x.shape()[i]) << "sum_to: " << to_string(x.shape()) << " -> " << to_string(shape);
  }
  Tensor kt = sum_keep(x, red);
  Tensor out = make_view(kt, shape, contiguous_strides(shape), 0);
  if (needs_grad({&x})) {
    Shape in_shape = x.shape();
    record(out, "sum_to", {x}, [in_shape](const Tensor& g) {
      return std::vector<Tensor>{contiguous(expand(g, in_shape))};
    });
  }
  return out;
}

namespace {
// (outer, n, inner) views of dim d.
void split_dims(const Shape& s, int64_t d, int64_t* outer, int64_t* n, int64_t* inner) {
  *outer = 1;
  *inner = 1;
  for (int64_t i = 0; i < d; ++i) *outer *= s[i];
  for (int64_t i = d + 1; i < (int64_t)s.size(); ++i) *inner *= s[i];
  *n = s[d];
}
Shape reduced_shape(const Shape& s, int64_t d, bool keepdim) {
  Shape o = s;
  if (keepdim)
    o[d] = 1;
  else
    o.erase(o.begin() + d);
  return o;
}
}  // namespace

Tensor argmax(const Tensor& x, int64_t dim, bool keepdim) {
  int64_t d = wrap_dim(dim, x.dim(), "argmax");
  Tensor c = contiguous(x.detach());
  int64_t outer, n, inner;
  split_dims(x.shape(), d, &outer, &n, &inner);
  RYNN_CHECK(n > 0) << "argmax over an empty dimension";
  Tensor out = Tensor::empty(reduced_shape(x.shape(), d, keepdim), DType::I64);
  const float* p = c.data();
  int64_t* o = out.data_i64();
  for (int64_t a = 0; a < outer; ++a)
    for (int64_t b = 0; b < inner; ++b) {
      int64_t best = 0;
      float bv = p[a * n * inner + b];
      for (int64_t j = 1; j < n; ++j) {
        float v = p[(a * n + j) * inner + b];
        if (v > bv) {
          bv = v;
          best = j;
        }
      }
      o[a * inner + b] = best;
    }
  return out;
}

Tensor max(const Tensor& x, int64_t dim, bool keepdim) {
  int64_t d = wrap_dim(dim, x.dim(), "max");
  Tensor idx = argmax(x, d, true);
  Tensor c = contiguous(x.detach());
  int64_t outer, n, inner;
  split_dims(x.shape(), d, &outer, &n, &inner);
  Tensor out = Tensor::empty(reduced_shape(x.shape(), d, keepdim));
  const float* p = c.data();
  const int64_t* ip = idx.data_i64();
  for (int64_t a = 0; a < outer; ++a)
    for (int64_t b = 0; b < inner; ++b) out.data()[a * inner + b] = p[(a * n + ip[a * inner + b]) * inner + b];
  if (needs_grad({&x})) {
    Shape in_shape = x.shape();
    record(out, "max", {x}, [in_shape, idx, outer, n, inner](const Tensor& g) {
      Tensor gc = contiguous(g);
      Tensor gi = Tensor::zeros(in_shape);
      const int64_t* ip = idx.data_i64();
      for (int64_t a = 0; a < outer; ++a)
        for (int64_t b = 0; b < inner; ++b) gi.data()[(a * n + ip[a * inner + b]) * inner + b] = gc.data()[a * inner + b];
      return std::vector<Tensor>{gi};
    });
  }
  return out;
}

}  // namespace rynn
