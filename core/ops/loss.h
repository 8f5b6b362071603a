#pragma once
// Losses. cross_entropy is fused with log-softmax (no (N,C) probability tensor kept beyond one row block).
#include "core/tensor.h"

namespace rynn {

struct CrossEntropyOptions {
  int64_t ignore_index = -100;  // targets equal to this contribute nothing
  Tensor class_weights;         // optional (C): weighted mean sum(w[t_i] nll_i) / sum(w[t_i]), as torch
  float z_loss = 0.0f;          // adds z_loss * mean over counted rows of logsumexp(logits)^2
};
// logits (N, C), targets I64 (N) -> scalar. No counted row -> 0.
Tensor cross_entropy(const Tensor& logits, const Tensor& targets, const CrossEntropyOptions& opt = {});
// Mean absolute / squared error over all elements (pred and target of one shape).
Tensor l1_loss(const Tensor& pred, const Tensor& target);
Tensor mse_loss(const Tensor& pred, const Tensor& target);

}  // namespace rynn
