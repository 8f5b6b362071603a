#include "core/optim.h"

#include <cmath>
#include <map>

#include "core/autograd.h"
#include "core/check.h"

namespace rynn {

void Optimizer::zero_grad() {
  for (auto& g : groups_)
    for (auto& p : g.params) p.zero_grad();
}

static std::string slot_name(size_t g, size_t i, const char* slot) {
  return "group" + std::to_string(g) + ".param" + std::to_string(i) + "." + slot;
}

AdamW::AdamW(std::vector<ParamGroup> groups, AdamWConfig cfg) : cfg_(cfg) {
  groups_ = std::move(groups);
  for (auto& g : groups_) {
    std::vector<Tensor> m, v;
    for (auto& p : g.params) {
      RYNN_CHECK(p.is_contiguous() && p.dtype() == DType::F32) << "AdamW: parameters must be contiguous f32";
      m.push_back(Tensor::zeros(p.shape()));
      v.push_back(Tensor::zeros(p.shape()));
    }
    m_.push_back(std::move(m));
    v_.push_back(std::move(v));
  }
}

void AdamW::step(float lr) {
  NoGradGuard ng;
  ++t_;
  const double bc1 = 1.0 - std::pow((double)cfg_.beta1, (double)t_);
  const double bc2 = 1.0 - std::pow((double)cfg_.beta2, (double)t_);
  const float b1 = cfg_.beta1, b2 = cfg_.beta2, eps = cfg_.eps;
  for (size_t gi = 0; gi < groups_.size(); ++gi) {
    auto& g = groups_[gi];
    const float glr = lr * g.lr_scale;
    const float decay = 1.0f - glr * g.weight_decay;
    const float step_size = (float)(glr / bc1);
    const float inv_sqrt_bc2 = (float)(1.0 / std::sqrt(bc2));
    for (size_t i = 0; i < g.params.size(); ++i) {
      Tensor& p = g.params[i];
      Tensor grad = p.grad();
      if (!grad.defined()) continue;
      Tensor gc = grad.contiguous();
      float* pp = p.data();
      const float* gp = gc.data();
      float* mp = m_[gi][i].data();
      float* vp = v_[gi][i].data();
      int64_t n = p.numel();
#pragma omp parallel for simd if (n > (1 << 15))
      for (int64_t j = 0; j < n; ++j) {
        float gj = gp[j];
        mp[j] = b1 * mp[j] + (1.0f - b1) * gj;
        vp[j] = b2 * vp[j] + (1.0f - b2) * gj * gj;
        pp[j] = pp[j] * decay - step_size * mp[j] / (std::sqrt(vp[j]) * inv_sqrt_bc2 + eps);
      }
    }
  }
}

std::vector<std::pair<std::string, Tensor>> AdamW::state() const {
  std::vector<std::pair<std::string, Tensor>> s;
  s.push_back({"step", Tensor::from({(float)t_}, {1})});
  for (size_t g = 0; g < m_.size(); ++g)
    for (size_t i = 0; i < m_[g].size(); ++i) {
      s.push_back({slot_name(g, i, "exp_avg"), m_[g][i]});
      s.push_back({slot_name(g, i, "exp_avg_sq"), v_[g][i]});
    }
  return s;
}

void AdamW::load_state(const std::vector<std::pair<std::string, Tensor>>& s) {
  std::map<std::string, Tensor> by_name(s.begin(), s.end());
  auto get = [&](const std::string& n, const Shape& shape) {
    auto it = by_name.find(n);
    if (it == by_name.end()) throw_error("optimizer state: missing ", n);
    if (it->second.shape() != shape)
      throw_error("optimizer state: ", n, " has shape ", to_string(it->second.shape()), ", expected ", to_string(shape));
    return it->second.contiguous().clone();
  };
  t_ = (int64_t)get("step", {1}).item();
  for (size_t g = 0; g < m_.size(); ++g)
    for (size_t i = 0; i < m_[g].size(); ++i) {
      m_[g][i] = get(slot_name(g, i, "exp_avg"), m_[g][i].shape());
      v_[g][i] = get(slot_name(g, i, "exp_avg_sq"), v_[g][i].shape());
    }
}

SGD::SGD(std::vector<ParamGroup> groups, float momentum) : momentum_(momentum) {
  groups_ = std::move(groups);
  for (auto& g : groups_) {
    std::vector<Tensor> b;
    for (auto& p : g.params) b.push_back(Tensor::zeros(p.shape()));
    buf_.push_back(std::move(b));
  }
}

void SGD::step(float lr) {
  NoGradGuard ng;
  for (size_t gi = 0; gi < groups_.size(); ++gi) {
    auto& g = groups_[gi];
    float glr = lr * g.lr_scale;
    for (size_t i = 0; i < g.params.size(); ++i) {
      Tensor& p = g.params[i];
      if (!p.grad().defined()) continue;
      Tensor gc = p.grad().contiguous();
      float* pp = p.data();
      const float* gp = gc.data();
      float* bp = buf_[gi][i].data();
      for (int64_t j = 0, n = p.numel(); j < n; ++j) {
        float d = gp[j] + g.weight_decay * pp[j];
        if (momentum_ != 0.0f) {
          bp[j] = momentum_ * bp[j] + d;
          d = bp[j];
        }
        pp[j] -= glr * d;
      }
    }
  }
}

std::vector<std::pair<std::string, Tensor>> SGD::state() const {
  std::vector<std::pair<std::string, Tensor>> s;
  for (size_t g = 0; g < buf_.size(); ++g)
    for (size_t i = 0; i < buf_[g].size(); ++i) s.push_back({slot_name(g, i, "momentum"), buf_[g][i]});
  return s;
}

void SGD::load_state(const std::vector<std::pair<std::string, Tensor>>& s) {
  std::map<std::string, Tensor> by_name(s.begin(), s.end());
  for (size_t g = 0; g < buf_.size(); ++g)
    for (size_t i = 0; i < buf_[g].size(); ++i) {
      auto it = by_name.find(slot_name(g, i, "momentum"));
      if (it == by_name.end()) throw_error("optimizer state: missing ", slot_name(g, i, "momentum"));
      if (it->second.shape() != buf_[g][i].shape()) throw_error("optimizer state: ", it->first, " has the wrong shape");
      buf_[g][i] = it->second.contiguous().clone();
    }
}

float clip_grad_norm(const std::vector<Tensor>& params, float max_norm) {
  double sq = 0;
  for (auto& p : params) {
    if (!p.grad().defined()) continue;
    Tensor g = p.grad().contiguous();
    const float* gp = g.data();
    double s = 0;
    int64_t n = g.numel();
    for (int64_t j = 0; j < n; ++j) s += (double)gp[j] * gp[j];  // serial: the same bits on every run
    sq += s;
  }
  float norm = (float)std::sqrt(sq);
  if (max_norm > 0 && std::isfinite(norm) && norm > max_norm) {
    float c = max_norm / (norm + 1e-6f);
    for (auto& p : params) {
      if (!p.grad().defined()) continue;
      Tensor g = p.grad();
      if (!g.is_contiguous()) {
        g = g.contiguous().clone();
        const_cast<Tensor&>(p).set_grad(g);
      }
      float* gp = g.data();
      for (int64_t j = 0, n = g.numel(); j < n; ++j) gp[j] *= c;
    }
  }
  return norm;
}

float LrSchedule::at(int64_t step) const {
  if (warmup_steps > 0 && step < warmup_steps) return base_lr * (float)(step + 1) / (float)warmup_steps;
  if (kind == Kind::Constant) return base_lr;
  int64_t span = std::max<int64_t>(1, total_steps - warmup_steps);
  double prog = std::min(1.0, (double)(step - warmup_steps) / (double)span);
  return (float)(min_lr + 0.5 * (base_lr - min_lr) * (1.0 + std::cos(3.141592653589793 * prog)));
}

}  // namespace rynn
