#pragma once
// Module: a node of the parameter tree. Parameters and child modules are registered by name so that
// named_parameters() yields Hugging Face style dotted names ("model.layers.0.self_attn.q_proj.weight").
// Modules are neither copyable nor movable: children are registered by address.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/tensor.h"

namespace rynn::nn {

class Module {
 public:
  Module() = default;
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // Depth first: own parameters in registration order, then each child's with "child." prefixed.
  std::vector<std::pair<std::string, Tensor>> named_parameters() const;
  std::vector<Tensor> parameters() const;
  std::map<std::string, Tensor> state_dict() const;
  int64_t num_parameters() const;

  // Copies values into the existing parameters (handles held elsewhere stay valid).
  // strict: every parameter must be present and no unexpected name may appear. A mis-shaped tensor is
  // always an error. Errors are rynn::Error naming the tensor and both shapes; `source` names the file.
  void load_state_dict(const std::map<std::string, Tensor>& tensors, bool strict = true,
                       const std::string& source = "state dict");

  // Train/eval mode (dropout), applied to the whole subtree.
  void train(bool on = true);
  void eval() { train(false); }
  bool training() const { return training_; }

 // Registers a child (owned elsewhere, usually by the parent) under `name`.
  void register_module(const std::string& name, Module& child);

 protected:
  // Registers `t` as a trainable leaf (requires_grad) and returns it.
  Tensor register_parameter(const std::string& name, Tensor t);

 private:
  void collect(const std::string& prefix, std::vector<std::pair<std::string, Tensor>>& out) const;
  std::vector<std::pair<std::string, Tensor>> params_;
  std::vector<std::pair<std::string, Module*>> children_;
  bool training_ = true;
};

}  // namespace rynn::nn
