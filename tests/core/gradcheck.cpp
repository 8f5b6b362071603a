#include "tests/core/gradcheck.h"

#include <cmath>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"

namespace rynn::test {

std::set<std::string>& checked_ops() {
  static std::set<std::string> s;
  return s;
}

Tensor non_contiguous(const Tensor& t) {
  RYNN_CHECK(t.dim() >= 2) << "non_contiguous needs rank >= 2";
  Tensor tt = contiguous(transpose(t.detach(), -1, -2));  // stored transposed
  Tensor v = transpose(tt, -1, -2).detach();              // same values, strided view
  v.requires_grad_(t.requires_grad());
  return v;
}

Tensor rand_leaf(const Shape& s, Rng& rng, float lo, float hi) {
  Tensor t = Tensor::uniform(s, rng, lo, hi);
  t.requires_grad_();
  return t;
}

namespace {
// Pointer to the i-th element (row-major logical order) of a strided f32 tensor.
float* element(Tensor& t, int64_t i) {
  int64_t off = t.offset();
  for (int64_t d = t.dim() - 1; d >= 0; --d) {
    off += (i % t.shape()[d]) * t.strides()[d];
    i /= t.shape()[d];
  }
  return static_cast<float*>(t.impl()->storage->data()) + off;
}

double weighted_sum(const Tensor& out, const std::vector<float>& r) {
  auto v = out.to_vector();
  double s = 0;
  for (size_t i = 0; i < v.size(); ++i) s += (double)v[i] * r[i];
  return s;
}
}  // namespace

bool gradcheck(const std::string& name, const std::function<Tensor(const std::vector<Tensor>&)>& f,
               std::vector<Tensor> inputs, GradcheckOptions opt) {
  Rng rng(1234);
  Tensor out = f(inputs);
  std::vector<float> r(out.numel());
  for (auto& v : r) v = (float)rng.uniform(-1, 1);
  for (auto& in : inputs)
    if (in.defined() && in.requires_grad()) in.zero_grad();
  Tensor R = Tensor::from(r, out.shape());
  sum(mul(out, R)).backward();

  bool ok = true;
  for (size_t k = 0; k < inputs.size(); ++k) {
    Tensor& in = inputs[k];
    if (!in.defined() || !in.requires_grad() || in.dtype() != DType::F32) continue;
    Tensor g = in.grad();
    if (!g.defined()) {
      ADD_FAILURE() << name << ": input " << k << " got no gradient";
      ok = false;
      continue;
    }
    auto ga = g.to_vector();
    NoGradGuard ng;
    for (int64_t i = 0; i < in.numel(); ++i) {
      float* p = element(in, i);
      float x0 = *p;
      *p = (float)(x0 + opt.eps);
      double lp = weighted_sum(f(inputs), r);
      *p = (float)(x0 - opt.eps);
      double lm = weighted_sum(f(inputs), r);
      *p = x0;
      double num = (lp - lm) / (2 * opt.eps);
      if (std::fabs(num - ga[i]) > opt.atol + opt.rtol * std::fabs(num)) {
        ADD_FAILURE() << name << ": input " << k << " element " << i << " analytic " << ga[i] << " numeric " << num;
        ok = false;
        break;
      }
    }
  }
  return ok;
}

}  // namespace rynn::test
