#pragma once
// Elementwise arithmetic with numpy broadcasting, and selection by a u8 mask.
#include "core/tensor.h"

namespace rynn {

Tensor add(const Tensor& a, const Tensor& b);
Tensor sub(const Tensor& a, const Tensor& b);
Tensor mul(const Tensor& a, const Tensor& b);
Tensor div(const Tensor& a, const Tensor& b);
Tensor neg(const Tensor& a);
Tensor scale(const Tensor& a, float s);       // a * s
Tensor add_scalar(const Tensor& a, float s);  // a + s
Tensor pow(const Tensor& a, float p);         // a^p, elementwise (p fixed)
// out = cond ? a : b; cond is u8 and broadcasts against a and b (a and b share a shape).
Tensor where(const Tensor& cond, const Tensor& a, const Tensor& b);
// out = mask ? value : x; mask u8 broadcasting to x.
Tensor masked_fill(const Tensor& x, const Tensor& mask, float value);
// Broadcast view of x to `shape` (stride 0 on broadcast dims; no copy, no history). Used by backward passes.
Tensor expand(const Tensor& x, const Shape& shape);

inline Tensor operator+(const Tensor& a, const Tensor& b) { return add(a, b); }
inline Tensor operator-(const Tensor& a, const Tensor& b) { return sub(a, b); }
inline Tensor operator*(const Tensor& a, const Tensor& b) { return mul(a, b); }
inline Tensor operator/(const Tensor& a, const Tensor& b) { return div(a, b); }
inline Tensor operator-(const Tensor& a) { return neg(a); }
inline Tensor operator*(const Tensor& a, float s) { return scale(a, s); }
inline Tensor operator*(float s, const Tensor& a) { return scale(a, s); }
inline Tensor operator+(const Tensor& a, float s) { return add_scalar(a, s); }

}  // namespace rynn
