#pragma once
// Optimisers over parameter groups, LR schedules and global-norm gradient clipping.
#include <string>
#include <vector>

#include "core/tensor.h"

namespace rynn {

struct ParamGroup {
  std::vector<Tensor> params;
  float weight_decay = 0.0f;  // per group: norms, biases and embeddings usually get 0
  float lr_scale = 1.0f;
};

struct AdamWConfig {
  float lr = 1e-3f;
  float beta1 = 0.9f, beta2 = 0.999f;
  float eps = 1e-8f;
  float weight_decay = 0.01f;  // default for groups built by the caller without a value
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual void step(float lr) = 0;  // uses each param's grad(); params without a grad are skipped
  void zero_grad();
  std::vector<ParamGroup>& groups() { return groups_; }
  // Optimizer state as named tensors (for checkpoints): "<group>.<param>.<slot>", plus "step".
  virtual std::vector<std::pair<std::string, Tensor>> state() const = 0;
  virtual void load_state(const std::vector<std::pair<std::string, Tensor>>& s) = 0;

 protected:
  std::vector<ParamGroup> groups_;
};

// Decoupled weight decay (Loshchilov & Hutter), as torch.optim.AdamW:
// p -= lr*wd*p; m = b1 m + (1-b1) g; v = b2 v + (1-b2) g^2; p -= lr * mhat / (sqrt(vhat) + eps).
class AdamW : public Optimizer {
 public:
  AdamW(std::vector<ParamGroup> groups, AdamWConfig cfg);
  void step(float lr) override;
  std::vector<std::pair<std::string, Tensor>> state() const override;
  void load_state(const std::vector<std::pair<std::string, Tensor>>& s) override;
  int64_t steps() const { return t_; }

 private:
  AdamWConfig cfg_;
  int64_t t_ = 0;
  std::vector<std::vector<Tensor>> m_, v_;
};

// SGD with optional momentum (torch convention: buf = mu*buf + g; p -= lr*buf) and L2 weight decay.
class SGD : public Optimizer {
 public:
  SGD(std::vector<ParamGroup> groups, float momentum = 0.0f);
  void step(float lr) override;
  std::vector<std::pair<std::string, Tensor>> state() const override;
  void load_state(const std::vector<std::pair<std::string, Tensor>>& s) override;

 private:
  float momentum_;
  std::vector<std::vector<Tensor>> buf_;
};

// Scales all gradients so that their global L2 norm is at most max_norm; returns the norm before clipping.
// max_norm <= 0 only measures.
float clip_grad_norm(const std::vector<Tensor>& params, float max_norm);

struct LrSchedule {
  enum class Kind { Constant, Cosine } kind = Kind::Constant;
  float base_lr = 1e-3f;
  int64_t warmup_steps = 0;  // linear from 0 to base_lr over warmup_steps
  int64_t total_steps = 0;   // cosine: decays to min_lr at total_steps
  float min_lr = 0.0f;
  float at(int64_t step) const;  // step counted from 0
};

}  // namespace rynn
