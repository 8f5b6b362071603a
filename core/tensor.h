#pragma once
// Tensor: a shared handle to (storage, offset, shape, strides, dtype) plus autograd metadata.
// Views (reshape of contiguous data, permute, transpose, slice) share storage; `contiguous()` copies when needed.
// Ops live in core/ops/*.h; every op with a gradient records a Node on the tape (core/autograd.h).
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "core/shape.h"
#include "core/storage.h"

namespace rynn {

enum class DType : uint8_t { F32, I64, U8 };
size_t dtype_size(DType d);
const char* dtype_name(DType d);

class Rng;
struct Node;
struct TensorImpl;

class Tensor {
 public:
  Tensor() = default;
  explicit Tensor(std::shared_ptr<TensorImpl> impl) : impl_(std::move(impl)) {}

  // Factories. Contents of empty() are undefined.
  static Tensor empty(const Shape& shape, DType dtype = DType::F32);
  static Tensor zeros(const Shape& shape, DType dtype = DType::F32);
  static Tensor ones(const Shape& shape);
  static Tensor full(const Shape& shape, float value);
  static Tensor scalar(float value);
  static Tensor from(const std::vector<float>& values, const Shape& shape);
  static Tensor from_i64(const std::vector<int64_t>& values, const Shape& shape);
  static Tensor from_u8(const std::vector<uint8_t>& values, const Shape& shape);
  static Tensor arange(int64_t n);  // I64 0..n-1
  static Tensor randn(const Shape& shape, Rng& rng, float std = 1.0f);
  static Tensor uniform(const Shape& shape, Rng& rng, float lo, float hi);

  bool defined() const { return impl_ != nullptr; }
  const Shape& shape() const;
  const Shape& strides() const;
  int64_t dim() const { return (int64_t)shape().size(); }
  int64_t size(int64_t d) const;
  int64_t numel() const;
  DType dtype() const;
  int64_t offset() const;
  bool is_contiguous() const;

  // Pointer to element 0 (storage + offset). Index with strides() unless is_contiguous().
  float* data();
  const float* data() const;
  int64_t* data_i64();
  const int64_t* data_i64() const;
  uint8_t* data_u8();
  const uint8_t* data_u8() const;
  std::vector<float> to_vector() const;  // row-major copy
  std::vector<int64_t> to_vector_i64() const;
  float item() const;  // numel() == 1

  // Autograd.
  bool requires_grad() const;
  Tensor& requires_grad_(bool on = true);  // leaves only
  Tensor grad() const;                     // undefined until a backward reaches this leaf
  void set_grad(const Tensor& g);
  void zero_grad();
  void backward() const;                   // from a scalar: seed 1
  void backward(const Tensor& grad) const;
  Tensor detach() const;                   // same storage, no history
  std::shared_ptr<Node> grad_fn() const;

  // Views and copies (also available as free functions in core/ops/shape_ops.h).
  Tensor contiguous() const;
  Tensor clone() const;
  Tensor reshape(const Shape& shape) const;
  Tensor transpose(int64_t a, int64_t b) const;
  Tensor permute(const std::vector<int64_t>& order) const;
  Tensor slice(int64_t dim, int64_t start, int64_t end) const;

  TensorImpl* impl() const { return impl_.get(); }
  const std::shared_ptr<TensorImpl>& impl_ptr() const { return impl_; }

 private:
  std::shared_ptr<TensorImpl> impl_;
};

struct TensorImpl {
  std::shared_ptr<Storage> storage;
  int64_t offset = 0;  // in elements
  Shape shape, strides;
  DType dtype = DType::F32;
  bool requires_grad = false;
  Tensor grad;                    // leaves: accumulated gradient
  std::shared_ptr<Node> grad_fn;  // non-leaves: how to backpropagate
};

// A tensor sharing `base`'s storage with a new geometry (no autograd history).
Tensor make_view(const Tensor& base, const Shape& shape, const Shape& strides, int64_t offset);

}  // namespace rynn
