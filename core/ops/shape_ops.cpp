#include "core/ops/shape_ops.h"

#include <cstring>
#include <numeric>

#include "core/autograd.h"
#include "core/check.h"

namespace rynn {

namespace {

// Calls f(src_offset, dst_index) for every element of a strided geometry, in row-major order.
template <class F>
void for_each_strided(const Shape& shape, const Shape& strides, int64_t offset, F&& f) {
  int64_t r = (int64_t)shape.size();
  int64_t n = numel(shape);
  if (n == 0) return;
  if (r == 0) {
    f(offset, 0);
    return;
  }
  std::vector<int64_t> idx(r, 0);
  int64_t inner = shape[r - 1], is = strides[r - 1];
  int64_t pos = offset, out = 0;
  while (true) {
    for (int64_t i = 0; i < inner; ++i) f(pos + i * is, out++);
    int64_t d = r - 2;
    for (; d >= 0; --d) {
      pos += strides[d];
      if (++idx[d] < shape[d]) break;
      pos -= strides[d] * shape[d];
      idx[d] = 0;
    }
    if (d < 0) break;
  }
}

template <class T>
void copy_typed(const Tensor& x, T* dst) {
  const T* base = static_cast<const T*>(x.impl()->storage->data());
  if (x.is_contiguous()) {
    std::memcpy(dst, base + x.offset(), x.numel() * sizeof(T));
    return;
  }
  for_each_strided(x.shape(), x.strides(), x.offset(), [&](int64_t s, int64_t d) { dst[d] = base[s]; });
}

// dst (a possibly strided view) = src (same shape), f32.
void assign_strided(Tensor& dst, const Tensor& src) {
  Tensor s = contiguous(src.detach());
  const float* p = s.data();
  float* base = static_cast<float*>(dst.impl()->storage->data());
  for_each_strided(dst.shape(), dst.strides(), dst.offset(), [&](int64_t o, int64_t i) { base[o] = p[i]; });
}

}  // namespace

void copy_to_contiguous(const Tensor& x, void* dst) {
  switch (x.dtype()) {
    case DType::F32: copy_typed(x, static_cast<float*>(dst)); break;
    case DType::I64: copy_typed(x, static_cast<int64_t*>(dst)); break;
    case DType::U8: copy_typed(x, static_cast<uint8_t*>(dst)); break;
  }
}

Tensor contiguous(const Tensor& x) {
  if (x.is_contiguous()) return x;
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  copy_to_contiguous(x, out.impl()->storage->data());
  if (needs_grad({&x})) record(out, "contiguous", {x}, [](const Tensor& g) { return std::vector<Tensor>{g}; });
  return out;
}

Tensor clone(const Tensor& x) {
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  copy_to_contiguous(x, out.impl()->storage->data());
  if (needs_grad({&x})) record(out, "contiguous", {x}, [](const Tensor& g) { return std::vector<Tensor>{g}; });
  return out;
}

Tensor reshape(const Tensor& x, Shape shape) {
  int64_t known = 1, infer = -1;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] == -1) {
      RYNN_CHECK(infer < 0) << "reshape: more than one -1 in " << to_string(shape);
      infer = (int64_t)i;
    } else {
      known *= shape[i];
    }
  }
  if (infer >= 0) {
    RYNN_CHECK(known > 0 && x.numel() % known == 0) << "reshape: cannot infer -1 for " << to_string(x.shape())
                                                    << " -> " << to_string(shape);
    shape[infer] = x.numel() / known;
  }
  RYNN_CHECK(numel(shape) == x.numel()) << "reshape: " << to_string(x.shape()) << " -> " << to_string(shape);
  Tensor c = contiguous(x);
  Tensor out = make_view(c, shape, contiguous_strides(shape), c.offset());
  if (needs_grad({&c})) {
    Shape in_shape = c.shape();
    record(out, "reshape", {c}, [in_shape](const Tensor& g) { return std::vector<Tensor>{reshape(g, in_shape)}; });
  }
  return out;
}

Tensor permute(const Tensor& x, const std::vector<int64_t>& order) {
  int64_t r = x.dim();
  RYNN_CHECK((int64_t)order.size() == r) << "permute: order of size " << order.size() << " for rank " << r;
  Shape shape(r), strides(r);
  std::vector<int64_t> inverse(r, -1);
  for (int64_t i = 0; i < r; ++i) {
    int64_t d = wrap_dim(order[i], r, "permute");
    RYNN_CHECK(inverse[d] < 0) << "permute: dim " << d << " repeated";
    inverse[d] = i;
    shape[i] = x.shape()[d];
    strides[i] = x.strides()[d];
  }
  Tensor out = make_view(x, shape, strides, x.offset());
  if (needs_grad({&x}))
    record(out, "permute", {x}, [inverse](const Tensor& g) { return std::vector<Tensor>{permute(g, inverse)}; });
  return out;
}

Tensor transpose(const Tensor& x, int64_t a, int64_t b) {
  std::vector<int64_t> order(x.dim());
  std::iota(order.begin(), order.end(), 0);
  std::swap(order[wrap_dim(a, x.dim(), "transpose")], order[wrap_dim(b, x.dim(), "transpose")]);
  return permute(x, order);
}

Tensor slice(const Tensor& x, int64_t dim, int64_t start, int64_t end) {
  int64_t d = wrap_dim(dim, x.dim(), "slice");
  int64_t n = x.shape()[d];
  if (start < 0) start += n;
  if (end < 0) end += n;
  RYNN_CHECK(0 <= start && start <= end && end <= n)
      << "slice: [" << start << "," << end << ") out of range for dim " << d << " of " << to_string(x.shape());
  Shape shape = x.shape();
  shape[d] = end - start;
  Tensor out = make_view(x, shape, x.strides(), x.offset() + start * x.strides()[d]);
  if (needs_grad({&x})) {
    Shape in_shape = x.shape();
    record(out, "slice", {x}, [in_shape, d, start, end](const Tensor& g) {
      Tensor gi = Tensor::zeros(in_shape);
      Tensor view = slice(gi, d, start, end);
      assign_strided(view, g);
      return std::vector<Tensor>{gi};
    });
  }
  return out;
}

Tensor concat(const std::vector<Tensor>& xs, int64_t dim) {
  RYNN_CHECK(!xs.empty()) << "concat of no tensors";
  int64_t d = wrap_dim(dim, xs[0].dim(), "concat");
  Shape shape = xs[0].shape();
  int64_t total = 0;
  for (auto& x : xs) {
    RYNN_CHECK(x.dim() == (int64_t)shape.size() && x.dtype() == xs[0].dtype())
        << "concat: " << to_string(x.shape()) << " vs " << to_string(shape);
    for (int64_t i = 0; i < x.dim(); ++i)
      RYNN_CHECK(i == d || x.shape()[i] == shape[i])
          << "concat along " << d << ": " << to_string(x.shape()) << " vs " << to_string(shape);
    total += x.shape()[d];
  }
  shape[d] = total;
  Tensor out = Tensor::empty(shape, xs[0].dtype());
  // Copy block by block: (outer, n_i * inner) chunks.
  int64_t outer = 1, inner = 1;
  for (int64_t i = 0; i < d; ++i) outer *= shape[i];
  for (int64_t i = d + 1; i < (int64_t)shape.size(); ++i) inner *= shape[i];
  size_t es = dtype_size(out.dtype());
  char* dst = static_cast<char*>(out.impl()->storage->data());
  int64_t col = 0;
  std::vector<int64_t> sizes;
  for (auto& x : xs) {
    Tensor c = x.is_contiguous() ? x : contiguous(x.detach());
    const char* src = static_cast<const char*>(c.impl()->storage->data()) + c.offset() * es;
    int64_t w = x.shape()[d] * inner;
    for (int64_t o = 0; o < outer; ++o)
      std::memcpy(dst + (o * total * inner + col) * es, src + o * w * es, w * es);
    col += w;
    sizes.push_back(x.shape()[d]);
  }
  if (needs_grad(xs)) {
    record(out, "concat", xs, [sizes, d](const Tensor& g) {
      std::vector<Tensor> gs;
      int64_t s = 0;
      for (auto n : sizes) {
        gs.push_back(slice(g, d, s, s + n));
        s += n;
      }
      return gs;
    });
  }
  return out;
}

Tensor stack(const std::vector<Tensor>& xs, int64_t dim) {
  RYNN_CHECK(!xs.empty()) << "stack of no tensors";
  int64_t d = wrap_dim(dim, xs[0].dim() + 1, "stack");
  std::vector<Tensor> ys;
  for (auto& x : xs) {
    RYNN_CHECK(x.shape() == xs[0].shape()) << "stack: " << to_string(x.shape()) << " vs " << to_string(xs[0].shape());
    Shape s = x.shape();
    s.insert(s.begin() + d, 1);
    ys.push_back(reshape(x, s));
  }
  return concat(ys, d);
}

Tensor index_select(const Tensor& x, int64_t dim, const Tensor& index) {
  RYNN_CHECK(index.dtype() == DType::I64 && index.dim() == 1) << "index_select: index must be a rank-1 i64 tensor";
  int64_t d = wrap_dim(dim, x.dim(), "index_select");
  Tensor c = contiguous(x.detach());
  Tensor idx = contiguous(index);
  int64_t outer = 1, inner = 1, n = x.shape()[d], m = idx.numel();
  for (int64_t i = 0; i < d; ++i) outer *= x.shape()[i];
  for (int64_t i = d + 1; i < x.dim(); ++i) inner *= x.shape()[i];
  const int64_t* ip = idx.data_i64();
  for (int64_t j = 0; j < m; ++j)
    RYNN_CHECK(ip[j] >= 0 && ip[j] < n) << "index_select: index " << ip[j] << " out of range [0," << n << ")";
  Shape shape = x.shape();
  shape[d] = m;
  Tensor out = Tensor::empty(shape, x.dtype());
  size_t es = dtype_size(x.dtype());
  const char* src = static_cast<const char*>(c.impl()->storage->data()) + c.offset() * es;
  char* dst = static_cast<char*>(out.impl()->storage->data());
#pragma omp parallel for if (outer * m * inner > (1 << 16))
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t j = 0; j < m; ++j)
      std::memcpy(dst + ((o * m + j) * inner) * es, src + ((o * n + ip[j]) * inner) * es, inner * es);
  if (needs_grad({&x})) {
    Shape in_shape = x.shape();
    record(out, "index_select", {x}, [in_shape, idx, outer, inner, n, m](const Tensor& g) {
      Tensor gc = contiguous(g);
      Tensor gi = Tensor::zeros(in_shape);
      const int64_t* ip = idx.data_i64();
      const float* gp = gc.data();
      float* op = gi.data();
      for (int64_t o = 0; o < outer; ++o)
        for (int64_t j = 0; j < m; ++j) {
          float* row = op + (o * n + ip[j]) * inner;
          const float* gr = gp + (o * m + j) * inner;
          for (int64_t k = 0; k < inner; ++k) row[k] += gr[k];
        }
      return std::vector<Tensor>{gi};
    });
  }
  return out;
}

Tensor embedding(const Tensor& weight, const Tensor& ids) {
  RYNN_CHECK(weight.dim() == 2) << "embedding: weight must be (V, D), got " << to_string(weight.shape());
  Shape s = ids.shape();
  s.push_back(weight.shape()[1]);
  return reshape(index_select(weight, 0, reshape(ids, {-1})), s);
}

Tensor gather(const Tensor& x, int64_t dim, const Tensor& index) {
  RYNN_CHECK(index.dtype() == DType::I64 && index.dim() == x.dim())
      << "gather: index must be i64 with the rank of x " << to_string(x.shape());
  int64_t d = wrap_dim(dim, x.dim(), "gather");
  for (int64_t i = 0; i < x.dim(); ++i)
    RYNN_CHECK(i == d || index.shape()[i] == x.shape()[i])
        << "gather: index " << to_string(index.shape()) << " vs x " << to_string(x.shape()) << " off dim " << d;
  Tensor c = contiguous(x.detach());
  Tensor idx = contiguous(index);
  int64_t outer = 1, inner = 1, n = x.shape()[d], m = index.shape()[d];
  for (int64_t i = 0; i < d; ++i) outer *= x.shape()[i];
  for (int64_t i = d + 1; i < x.dim(); ++i) inner *= x.shape()[i];
  const int64_t* ip = idx.data_i64();
  for (int64_t j = 0, e = idx.numel(); j < e; ++j)
    RYNN_CHECK(ip[j] >= 0 && ip[j] < n) << "gather: index " << ip[j] << " out of range [0," << n << ")";
  Tensor out = Tensor::empty(index.shape());
  const float* xp = c.data();
  float* op = out.data();
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t j = 0; j < m; ++j)
      for (int64_t k = 0; k < inner; ++k) {
        int64_t at = (o * m + j) * inner + k;
        op[at] = xp[(o * n + ip[at]) * inner + k];
      }
  if (needs_grad({&x})) {
    Shape in_shape = x.shape();
    record(out, "gather", {x}, [in_shape, idx, outer, inner, n, m](const Tensor& g) {
      Tensor gc = contiguous(g);
      Tensor gi = Tensor::zeros(in_shape);
      const int64_t* ip = idx.data_i64();
      const float* gp = gc.data();
      float* op = gi.data();
      for (int64_t o = 0; o < outer; ++o)
        for (int64_t j = 0; j < m; ++j)
          for (int64_t k = 0; k < inner; ++k) {
            int64_t at = (o * m + j) * inner + k;
            op[(o * n + ip[at]) * inner + k] += gp[at];
          }
      return std::vector<Tensor>{gi};
    });
  }
  return out;
}

}  // namespace rynn
