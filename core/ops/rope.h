#pragma once
// Rotary position embedding, "rotate half" convention (HF Llama/Chameleon): the first and second halves of
// head_dim form the pairs. x (B, H, T, Dh); positions I64 (T) or (B, T).
#include "core/tensor.h"

namespace rynn {
Tensor rope(const Tensor& x, const Tensor& positions, float theta = 10000.0f);
}  // namespace rynn
