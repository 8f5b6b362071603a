#include "nn/module.h"

#include <cstring>
#include <set>

#include "core/check.h"
#include "core/ops/shape_ops.h"

namespace rynn::nn {

Tensor Module::register_parameter(const std::string& name, Tensor t) {
  RYNN_CHECK(t.defined() && t.dtype() == DType::F32 && t.is_contiguous()) << "parameter " << name;
  for (auto& p : params_) RYNN_CHECK(p.first != name) << "parameter registered twice: " << name;
  t.requires_grad_(true);
  params_.emplace_back(name, t);
  return t;
}

void Module::register_module(const std::string& name, Module& child) {
  for (auto& c : children_) RYNN_CHECK(c.first != name) << "module registered twice: " << name;
  children_.emplace_back(name, &child);
}

void Module::collect(const std::string& prefix, std::vector<std::pair<std::string, Tensor>>& out) const {
  for (auto& [n, t] : params_) out.emplace_back(prefix + n, t);
  for (auto& [n, c] : children_) c->collect(prefix + n + ".", out);
}

std::vector<std::pair<std::string, Tensor>> Module::named_parameters() const {
  std::vector<std::pair<std::string, Tensor>> out;
  collect("", out);
  return out;
}

std::vector<Tensor> Module::parameters() const {
  std::vector<Tensor> out;
  for (auto& p : named_parameters()) out.push_back(p.second);
  return out;
}

std::map<std::string, Tensor> Module::state_dict() const {
  std::map<std::string, Tensor> out;
  for (auto& [n, t] : named_parameters()) out[n] = t.detach();
  return out;
}

int64_t Module::num_parameters() const {
  int64_t n = 0;
  for (auto& p : named_parameters()) n += p.second.numel();
  return n;
}

void Module::load_state_dict(const std::map<std::string, Tensor>& tensors, bool strict, const std::string& source) {
  auto params = named_parameters();
  std::set<std::string> known;
  for (auto& [name, p] : params) {
    known.insert(name);
    auto it = tensors.find(name);
    if (it == tensors.end()) {
      if (strict) throw_error(source, ": missing tensor '", name, "' of shape ", to_string(p.shape()));
      continue;
    }
    const Tensor& src = it->second;
    if (src.shape() != p.shape())
      throw_error(source, ": tensor '", name, "' has shape ", to_string(src.shape()), ", the model expects ",
                  to_string(p.shape()));
    if (src.dtype() != DType::F32) throw_error(source, ": tensor '", name, "' is ", dtype_name(src.dtype()), ", not f32");
    copy_to_contiguous(src, p.data());
  }
  if (strict)
    for (auto& [name, t] : tensors)
      if (!known.count(name))
        throw_error(source, ": unexpected tensor '", name, "' of shape ", to_string(t.shape()),
                    " (the model has no such parameter)");
}

void Module::train(bool on) {
  training_ = on;
  for (auto& c : children_) c.second->train(on);
}

}  // namespace rynn::nn
