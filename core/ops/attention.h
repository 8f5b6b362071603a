#pragma once
// Fused scaled-dot-product attention with an arbitrary boolean mask per sample.
// q (B, H, Tq, Dh), k and v (B, H, Tk, Dh); mask u8 (B, Tq, Tk) or (Tq, Tk), 1 = may attend; scale default
// 1/sqrt(Dh). Forward and backward never hold more than one (Tq x Tk) score block per head at a time; the
// backward recomputes the probabilities from the saved log-sum-exp. A fully masked row outputs 0 (and passes no
// gradient); an undefined mask lets every query see every key. q, k, v may be strided views (e.g. a permuted
// (B, T, H, Dh) projection) as long as their last dim is contiguous: they are read in place.
#include "core/tensor.h"

namespace rynn {
Tensor attention(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask, float scale = 0.0f);
// The unfused composition (matmul, masked_fill, softmax, matmul): the oracle for the fused kernel in tests.
Tensor attention_reference(const Tensor& q, const Tensor& k, const Tensor& v, const Tensor& mask, float scale = 0.0f);
}  // namespace rynn
