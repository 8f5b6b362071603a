#include "core/autograd.h"

#include <unordered_map>
#include <unordered_set>

#include "core/check.h"

namespace rynn {

namespace {
thread_local bool g_grad_enabled = true;

// dst += src, both contiguous f32 of equal numel.
void accumulate_into(Tensor& dst, const Tensor& src) {
  Tensor s = src.contiguous();
  float* d = dst.data();
  const float* p = s.data();
  for (int64_t i = 0, n = dst.numel(); i < n; ++i) d[i] += p[i];
}
}  // namespace

bool grad_enabled() { return g_grad_enabled; }
NoGradGuard::NoGradGuard() : prev_(g_grad_enabled) { g_grad_enabled = false; }
NoGradGuard::~NoGradGuard() { g_grad_enabled = prev_; }

bool needs_grad(std::initializer_list<const Tensor*> inputs) {
  if (!g_grad_enabled) return false;
  for (auto* t : inputs)
    if (t && t->defined() && t->requires_grad()) return true;
  return false;
}

bool needs_grad(const std::vector<Tensor>& inputs) {
  if (!g_grad_enabled) return false;
  for (auto& t : inputs)
    if (t.defined() && t.requires_grad()) return true;
  return false;
}

void record(Tensor& out, const char* op, std::vector<Tensor> inputs,
            std::function<std::vector<Tensor>(const Tensor&)> backward) {
  auto node = std::make_shared<Node>();
  node->op = op;
  node->inputs = std::move(inputs);
  node->backward = std::move(backward);
  out.impl()->grad_fn = std::move(node);
}

void run_backward(const Tensor& root, const Tensor& seed) {
  RYNN_CHECK(root.requires_grad()) << "backward() on a tensor that does not require a gradient";
  RYNN_CHECK(seed.shape() == root.shape())
      << "backward(): gradient shape " << to_string(seed.shape()) << " != tensor shape " << to_string(root.shape());
  NoGradGuard no_grad;

  // Reverse topological order of the impls that have a grad_fn (iterative DFS).
  std::vector<TensorImpl*> order;
  std::unordered_set<TensorImpl*> seen;
  std::vector<std::pair<TensorImpl*, size_t>> stack;
  if (root.impl()->grad_fn) {
    stack.push_back({root.impl(), 0});
    seen.insert(root.impl());
  }
  while (!stack.empty()) {
    auto& [impl, i] = stack.back();
    auto& ins = impl->grad_fn->inputs;
    if (i < ins.size()) {
      TensorImpl* in = ins[i++].impl();
      if (in && in->grad_fn && !seen.count(in)) {
        seen.insert(in);
        stack.push_back({in, 0});
      }
    } else {
      order.push_back(impl);
      stack.pop_back();
    }
  }

  std::unordered_map<TensorImpl*, Tensor> grads;
  auto add_grad = [&](const Tensor& target, const Tensor& g) {
    TensorImpl* impl = target.impl();
    RYNN_CHECK(g.shape() == target.shape())
        << "gradient of shape " << to_string(g.shape()) << " for a tensor of shape " << to_string(target.shape());
    if (impl->grad_fn) {
      auto it = grads.find(impl);
      if (it == grads.end())
        grads.emplace(impl, g.contiguous().clone());
      else
        accumulate_into(it->second, g);
    } else if (impl->requires_grad) {
      if (!impl->grad.defined())
        impl->grad = g.contiguous().clone();
      else
        accumulate_into(impl->grad, g);
    }
  };

  if (!root.impl()->grad_fn) {  // a leaf
    add_grad(root, seed);
    return;
  }
  grads.emplace(root.impl(), seed.contiguous().clone());
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    TensorImpl* impl = *it;
    auto g = grads.find(impl);
    if (g == grads.end()) continue;  // no path from root
    Tensor gout = g->second;
    grads.erase(g);
    Node& node = *impl->grad_fn;
    std::vector<Tensor> gins = node.backward(gout);
    RYNN_CHECK(gins.size() == node.inputs.size())
        << node.op << ": backward returned " << gins.size() << " gradients for " << node.inputs.size() << " inputs";
    for (size_t i = 0; i < gins.size(); ++i) {
      const Tensor& in = node.inputs[i];
      if (!in.defined() || !gins[i].defined() || !in.requires_grad()) continue;
      add_grad(in, gins[i]);
    }
  }
}

}  // namespace rynn
