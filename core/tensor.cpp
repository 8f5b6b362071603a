#include "core/tensor.h"

#include <cstring>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/shape_ops.h"
#include "core/rng.h"

namespace rynn {

size_t dtype_size(DType d) {
  switch (d) {
    case DType::F32: return 4;
    case DType::I64: return 8;
    case DType::U8: return 1;
  }
  return 0;
}

const char* dtype_name(DType d) {
  switch (d) {
    case DType::F32: return "f32";
    case DType::I64: return "i64";
    case DType::U8: return "u8";
  }
  return "?";
}

Tensor Tensor::empty(const Shape& shape, DType dtype) {
  for (auto d : shape) RYNN_CHECK(d >= 0) << "negative dimension in shape " << to_string(shape);
  auto impl = std::make_shared<TensorImpl>();
  impl->storage = std::make_shared<Storage>(rynn::numel(shape) * dtype_size(dtype));
  impl->shape = shape;
  impl->strides = contiguous_strides(shape);
  impl->dtype = dtype;
  return Tensor(impl);
}

Tensor Tensor::zeros(const Shape& shape, DType dtype) {
  Tensor t = empty(shape, dtype);
  std::memset(t.impl_->storage->data(), 0, t.numel() * dtype_size(dtype));
  return t;
}

Tensor Tensor::full(const Shape& shape, float value) {
  Tensor t = empty(shape);
  float* p = t.data();
  for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = value;
  return t;
}

Tensor Tensor::ones(const Shape& shape) { return full(shape, 1.0f); }
Tensor Tensor::scalar(float value) { return full({}, value); }

Tensor Tensor::from(const std::vector<float>& v, const Shape& shape) {
  RYNN_CHECK((int64_t)v.size() == rynn::numel(shape)) << v.size() << " values for shape " << to_string(shape);
  Tensor t = empty(shape);
  std::memcpy(t.data(), v.data(), v.size() * 4);
  return t;
}

Tensor Tensor::from_i64(const std::vector<int64_t>& v, const Shape& shape) {
  RYNN_CHECK((int64_t)v.size() == rynn::numel(shape)) << v.size() << " values for shape " << to_string(shape);
  Tensor t = empty(shape, DType::I64);
  std::memcpy(t.data_i64(), v.data(), v.size() * 8);
  return t;
}

Tensor Tensor::from_u8(const std::vector<uint8_t>& v, const Shape& shape) {
  RYNN_CHECK((int64_t)v.size() == rynn::numel(shape)) << v.size() << " values for shape " << to_string(shape);
  Tensor t = empty(shape, DType::U8);
  std::memcpy(t.data_u8(), v.data(), v.size());
  return t;
}

Tensor Tensor::arange(int64_t n) {
  Tensor t = empty({n}, DType::I64);
  for (int64_t i = 0; i < n; ++i) t.data_i64()[i] = i;
  return t;
}

Tensor Tensor::randn(const Shape& shape, Rng& rng, float std) {
  Tensor t = empty(shape);
  float* p = t.data();
  for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = (float)(rng.normal() * std);
  return t;
}

Tensor Tensor::uniform(const Shape& shape, Rng& rng, float lo, float hi) {
  Tensor t = empty(shape);
  float* p = t.data();
  for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = (float)rng.uniform(lo, hi);
  return t;
}

const Shape& Tensor::shape() const {
  RYNN_CHECK(impl_) << "use of an undefined tensor";
  return impl_->shape;
}
const Shape& Tensor::strides() const { return impl_->strides; }
int64_t Tensor::size(int64_t d) const { return shape()[wrap_dim(d, dim(), "size")]; }
int64_t Tensor::numel() const { return rynn::numel(shape()); }
DType Tensor::dtype() const { return impl_->dtype; }
int64_t Tensor::offset() const { return impl_->offset; }

bool Tensor::is_contiguous() const {
  int64_t acc = 1;
  for (int64_t i = dim() - 1; i >= 0; --i) {
    if (impl_->shape[i] != 1 && impl_->strides[i] != acc) return false;
    acc *= impl_->shape[i];
  }
  return true;
}

#define RYNN_DATA_ACCESSOR(NAME, T, DT)                                                              \
  T* Tensor::NAME() {                                                                                \
    RYNN_CHECK(impl_ && impl_->dtype == DT) << #NAME "() on a " << (impl_ ? dtype_name(impl_->dtype) : "undefined") \
                                            << " tensor";                                           \
    return static_cast<T*>(impl_->storage->data()) + impl_->offset;                                  \
  }                                                                                                  \
  const T* Tensor::NAME() const { return const_cast<Tensor*>(this)->NAME(); }
RYNN_DATA_ACCESSOR(data, float, DType::F32)
RYNN_DATA_ACCESSOR(data_i64, int64_t, DType::I64)
RYNN_DATA_ACCESSOR(data_u8, uint8_t, DType::U8)
#undef RYNN_DATA_ACCESSOR

std::vector<float> Tensor::to_vector() const {
  Tensor c = contiguous();
  return std::vector<float>(c.data(), c.data() + c.numel());
}

std::vector<int64_t> Tensor::to_vector_i64() const {
  Tensor c = contiguous();
  return std::vector<int64_t>(c.data_i64(), c.data_i64() + c.numel());
}

float Tensor::item() const {
  RYNN_CHECK(numel() == 1) << "item() on a tensor of shape " << to_string(shape());
  return contiguous().data()[0];
}

bool Tensor::requires_grad() const { return impl_ && (impl_->requires_grad || impl_->grad_fn); }

Tensor& Tensor::requires_grad_(bool on) {
  RYNN_CHECK(!impl_->grad_fn) << "requires_grad_() is for leaves; this tensor was produced by " << impl_->grad_fn->op;
  RYNN_CHECK(!on || impl_->dtype == DType::F32) << "only f32 tensors can require gradients";
  impl_->requires_grad = on;
  return *this;
}

Tensor Tensor::grad() const { return impl_->grad; }
void Tensor::set_grad(const Tensor& g) { impl_->grad = g; }
void Tensor::zero_grad() { impl_->grad = Tensor(); }
std::shared_ptr<Node> Tensor::grad_fn() const { return impl_->grad_fn; }

void Tensor::backward() const {
  RYNN_CHECK(numel() == 1) << "backward() without a gradient needs a scalar, got shape " << to_string(shape());
  run_backward(*this, Tensor::full(shape(), 1.0f));
}

void Tensor::backward(const Tensor& grad) const { run_backward(*this, grad); }

Tensor Tensor::detach() const {
  auto impl = std::make_shared<TensorImpl>();
  impl->storage = impl_->storage;
  impl->offset = impl_->offset;
  impl->shape = impl_->shape;
  impl->strides = impl_->strides;
  impl->dtype = impl_->dtype;
  return Tensor(impl);
}

Tensor make_view(const Tensor& base, const Shape& shape, const Shape& strides, int64_t offset) {
  auto impl = std::make_shared<TensorImpl>();
  impl->storage = base.impl()->storage;
  impl->offset = offset;
  impl->shape = shape;
  impl->strides = strides;
  impl->dtype = base.dtype();
  return Tensor(impl);
}

Tensor Tensor::contiguous() const { return rynn::contiguous(*this); }
Tensor Tensor::clone() const { return rynn::clone(*this); }
Tensor Tensor::reshape(const Shape& s) const { return rynn::reshape(*this, s); }
Tensor Tensor::transpose(int64_t a, int64_t b) const { return rynn::transpose(*this, a, b); }
Tensor Tensor::permute(const std::vector<int64_t>& o) const { return rynn::permute(*this, o); }
Tensor Tensor::slice(int64_t d, int64_t s, int64_t e) const { return rynn::slice(*this, d, s, e); }

}  // namespace rynn
