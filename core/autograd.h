#pragma once
// The tape: every differentiable op output carries a Node holding its inputs and a backward function
// (written next to the forward in core/ops/*.cpp). backward() walks the graph in reverse topological order.
#include <functional>
#include <memory>
#include <vector>

#include "core/tensor.h"

namespace rynn {

struct Node {
  const char* op = "";
  std::vector<Tensor> inputs;  // the op's differentiable inputs (may be undefined for non-differentiable ones)
  // Given d(loss)/d(output), returns d(loss)/d(input_i) for each input (undefined = no gradient).
  std::function<std::vector<Tensor>(const Tensor& grad_out)> backward;
};

// Gradient recording on/off for this thread (inference, optimizer updates, backward itself).
bool grad_enabled();
class NoGradGuard {
 public:
  NoGradGuard();
  ~NoGradGuard();
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  bool prev_;
};

// True when recording is on and some input requires a gradient.
bool needs_grad(std::initializer_list<const Tensor*> inputs);
bool needs_grad(const std::vector<Tensor>& inputs);

// Attach a node to `out` (call only when needs_grad(...)). Saved tensors must be captured as detach()ed
// aliases, never as `out` itself, or the graph would own itself.
void record(Tensor& out, const char* op, std::vector<Tensor> inputs,
            std::function<std::vector<Tensor>(const Tensor&)> backward);

// Run backpropagation from `root` seeded with `grad`; leaf gradients accumulate into Tensor::grad().
void run_backward(const Tensor& root, const Tensor& grad);

}  // namespace rynn
