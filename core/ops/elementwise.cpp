#include "core/ops/elementwise.h"

#include <cmath>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {

constexpr int64_t kParallelMin = 1 << 15;

// Strides of `t` seen through an output of shape `out` (0 on broadcast dims).
Shape broadcast_strides(const Tensor& t, const Shape& out) {
  size_t r = out.size(), k = t.dim();
  Shape st(r, 0);
  for (size_t i = 0; i < k; ++i) {
    size_t o = r - k + i;
    st[o] = t.shape()[i] == 1 ? 0 : t.strides()[i];
  }
  return st;
}

// out[i] = f(a[i], b[i]) over the broadcast shape; a, b f32 (any strides).
template <class F>
Tensor binary_kernel(const Tensor& a, const Tensor& b, const char* op, F f) {
  RYNN_CHECK(a.dtype() == DType::F32 && b.dtype() == DType::F32) << op << ": f32 tensors expected";
  Shape shape = broadcast_shapes(a.shape(), b.shape(), op);
  Tensor out = Tensor::empty(shape);
  float* o = out.data();
  const float* pa = a.data();
  const float* pb = b.data();
  int64_t n = out.numel();
  if (a.shape() == b.shape() && a.is_contiguous() && b.is_contiguous()) {
#pragma omp parallel for simd if (n > kParallelMin)
    for (int64_t i = 0; i < n; ++i) o[i] = f(pa[i], pb[i]);
    return out;
  }
  if (b.numel() == 1 && a.is_contiguous() && a.shape() == shape) {
    float s = pb[0];
#pragma omp parallel for simd if (n > kParallelMin)
    for (int64_t i = 0; i < n; ++i) o[i] = f(pa[i], s);
    return out;
  }
  if (n == 0) return out;
  int64_t r = shape.size();
  if (r == 0) {
    o[0] = f(pa[0], pb[0]);
    return out;
  }
  Shape sa = broadcast_strides(a, shape), sb = broadcast_strides(b, shape);
  int64_t inner = shape[r - 1], ia = sa[r - 1], ib = sb[r - 1];
  int64_t rows = n / inner;
#pragma omp parallel for if (n > kParallelMin)
  for (int64_t row = 0; row < rows; ++row) {
    // Offsets of this row: decompose `row` over dims [0, r-1).
    int64_t rem = row, oa = 0, ob = 0;
    for (int64_t d = r - 2; d >= 0; --d) {
      int64_t i = rem % shape[d];
      rem /= shape[d];
      oa += i * sa[d];
      ob += i * sb[d];
    }
    float* orow = o + row * inner;
    for (int64_t j = 0; j < inner; ++j) orow[j] = f(pa[oa + j * ia], pb[ob + j * ib]);
  }
  return out;
}

}  // namespace

Tensor expand(const Tensor& x, const Shape& shape) {
  Shape st = broadcast_strides(x, shape);
  RYNN_CHECK(broadcast_shapes(x.shape(), shape, "expand") == shape)
      << "expand: " << to_string(x.shape()) << " -> " << to_string(shape);
  return make_view(x, shape, st, x.offset());
}

Tensor add(const Tensor& a, const Tensor& b) {
  Tensor out = binary_kernel(a, b, "add", [](float x, float y) { return x + y; });
  if (needs_grad({&a, &b})) {
    Shape sa = a.shape(), sb = b.shape();
    record(out, "add", {a, b}, [sa, sb](const Tensor& g) { return std::vector<Tensor>{sum_to(g, sa), sum_to(g, sb)}; });
  }
  return out;
}

Tensor sub(const Tensor& a, const Tensor& b) {
  Tensor out = binary_kernel(a, b, "sub", [](float x, float y) { return x - y; });
  if (needs_grad({&a, &b})) {
    Shape sa = a.shape(), sb = b.shape();
    record(out, "sub", {a, b},
           [sa, sb](const Tensor& g) { return std::vector<Tensor>{sum_to(g, sa), neg(sum_to(g, sb))}; });
  }
  return out;
}

Tensor mul(const Tensor& a, const Tensor& b) {
  Tensor out = binary_kernel(a, b, "mul", [](float x, float y) { return x * y; });
  if (needs_grad({&a, &b})) {
    Tensor ad = a.detach(), bd = b.detach();
    bool ga = a.requires_grad(), gb = b.requires_grad();
    record(out, "mul", {a, b}, [ad, bd, ga, gb](const Tensor& g) {
      return std::vector<Tensor>{ga ? sum_to(mul(g, bd), ad.shape()) : Tensor(),
                                 gb ? sum_to(mul(g, ad), bd.shape()) : Tensor()};
    });
  }
  return out;
}

Tensor div(const Tensor& a, const Tensor& b) {
  Tensor out = binary_kernel(a, b, "div", [](float x, float y) { return x / y; });
  if (needs_grad({&a, &b})) {
    Tensor ad = a.detach(), bd = b.detach();
    bool ga = a.requires_grad(), gb = b.requires_grad();
    record(out, "div", {a, b}, [ad, bd, ga, gb](const Tensor& g) {
      Tensor gra, grb;
      if (ga) gra = sum_to(div(g, bd), ad.shape());
      if (gb) grb = sum_to(neg(div(mul(g, ad), mul(bd, bd))), bd.shape());
      return std::vector<Tensor>{gra, grb};
    });
  }
  return out;
}

namespace {
template <class F>
Tensor unary_map(const Tensor& x, F f) {
  Tensor c = contiguous(x.detach());
  Tensor out = Tensor::empty(x.shape());
  const float* p = c.data();
  float* o = out.data();
  int64_t n = out.numel();
#pragma omp parallel for simd if (n > kParallelMin)
  for (int64_t i = 0; i < n; ++i) o[i] = f(p[i]);
  return out;
}
}  // namespace

Tensor neg(const Tensor& a) {
  Tensor out = unary_map(a, [](float x) { return -x; });
  if (needs_grad({&a})) record(out, "neg", {a}, [](const Tensor& g) { return std::vector<Tensor>{neg(g)}; });
  return out;
}

Tensor scale(const Tensor& a, float s) {
  Tensor out = unary_map(a, [s](float x) { return x * s; });
  if (needs_grad({&a})) record(out, "scale", {a}, [s](const Tensor& g) { return std::vector<Tensor>{scale(g, s)}; });
  return out;
}

Tensor add_scalar(const Tensor& a, float s) {
  Tensor out = unary_map(a, [s](float x) { return x + s; });
  if (needs_grad({&a})) record(out, "add_scalar", {a}, [](const Tensor& g) { return std::vector<Tensor>{g}; });
  return out;
}

Tensor pow(const Tensor& a, float p) {
  Tensor out = unary_map(a, [p](float x) { return std::pow(x, p); });
  if (needs_grad({&a})) {
    Tensor ad = a.detach();
    record(out, "pow", {a}, [ad, p](const Tensor& g) {
      return std::vector<Tensor>{mul(g, scale(pow(ad, p - 1.0f), p))};
    });
  }
  return out;
}

Tensor where(const Tensor& cond, const Tensor& a, const Tensor& b) {
  RYNN_CHECK(cond.dtype() == DType::U8) << "where: cond must be u8, got " << dtype_name(cond.dtype());
  RYNN_CHECK(a.shape() == b.shape()) << "where: a " << to_string(a.shape()) << " vs b " << to_string(b.shape());
  Shape shape = broadcast_shapes(cond.shape(), a.shape(), "where");
  RYNN_CHECK(shape == a.shape()) << "where: cond " << to_string(cond.shape()) << " must broadcast to "
                                 << to_string(a.shape());
  Tensor m = contiguous(expand(cond, shape));
  Tensor ac = contiguous(a.detach()), bc = contiguous(b.detach());
  Tensor out = Tensor::empty(shape);
  const uint8_t* mp = m.data_u8();
  const float *pa = ac.data(), *pb = bc.data();
  float* o = out.data();
  for (int64_t i = 0, n = out.numel(); i < n; ++i) o[i] = mp[i] ? pa[i] : pb[i];
  if (needs_grad({&a, &b})) {
    record(out, "where", {a, b}, [m](const Tensor& g) {
      Tensor gc = contiguous(g);
      Tensor ga = Tensor::empty(g.shape()), gb = Tensor::empty(g.shape());
      const uint8_t* mp = m.data_u8();
      const float* gp = gc.data();
      for (int64_t i = 0, n = g.numel(); i < n; ++i) {
        ga.data()[i] = mp[i] ? gp[i] : 0.0f;
        gb.data()[i] = mp[i] ? 0.0f : gp[i];
      }
      return std::vector<Tensor>{ga, gb};
    });
  }
  return out;
}

Tensor masked_fill(const Tensor& x, const Tensor& mask, float value) {
  RYNN_CHECK(mask.dtype() == DType::U8) << "masked_fill: mask must be u8";
  Tensor m = contiguous(expand(mask, x.shape()));
  Tensor xc = contiguous(x.detach());
  Tensor out = Tensor::empty(x.shape());
  const uint8_t* mp = m.data_u8();
  for (int64_t i = 0, n = out.numel(); i < n; ++i) out.data()[i] = mp[i] ? value : xc.data()[i];
  if (needs_grad({&x})) {
    record(out, "masked_fill", {x}, [m](const Tensor& g) {
      Tensor gc = contiguous(g);
      Tensor gi = Tensor::empty(g.shape());
      const uint8_t* mp = m.data_u8();
      for (int64_t i = 0, n = g.numel(); i < n; ++i) gi.data()[i] = mp[i] ? 0.0f : gc.data()[i];
      return std::vector<Tensor>{gi};
    });
  }
  return out;
}

}  // namespace rynn
