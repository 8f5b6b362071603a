#include "sim/rollout.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/rng.h"

namespace rynn::sim {

float noisy_command(float a, float n, bool symmetric) {
  if (!symmetric) return std::clamp(a + n, -1.0f, 1.0f);
  const float room = std::max(0.0f, 1.0f - std::abs(a));
  return std::clamp(a + std::clamp(n, -room, room), -1.0f, 1.0f);
}

bool exec_noise_applies(const std::vector<float>& a, double off_below) {
  if (off_below <= 0) return true;
  float m = 0;
  for (size_t k = 0; k < 3 && k < a.size(); ++k) m = std::max(m, std::abs(a[k]));
  return m >= off_below;
}

EpisodeRecord run_episode(Env& env, Policy& policy, int init_index, const RolloutOptions& opt) {
  EpisodeRecord r;
  r.init_index = init_index;
  policy.reset();
  if (opt.driver) opt.driver->reset();
  Observation obs = opt.demo_init ? env.reset_demo(init_index) : env.reset(init_index);
  r.init_state = env.sim_state();
  const bool panda = env.info().action_dim == 7;
  for (int k = 0; k < opt.wait_steps && !env.diverged(); ++k) {
    std::vector<float> wait = panda ? std::vector<float>{0, 0, 0, 0, 0, 0, -1} : obs.state;
    obs = env.step(wait);
  }
  const int limit = env.info().max_steps;
  Rng noise(opt.exec_noise_seed), mix(opt.driver_seed);
  for (int t = 0; t < limit; ++t) {
    std::vector<float> a = policy.act(obs);
    std::vector<float> executed = a;
    if (opt.driver) {
      std::vector<float> d = opt.driver->act(obs);
      if (d.size() != a.size())
        throw_error("run_episode: the driver's action has ", d.size(), " dims, the expert's ", a.size());
      const bool expert_step = mix.uniform(0, 1) < opt.expert_share;  // drawn every step: one stream per seed
      if (!expert_step) {
        executed = std::move(d);
        ++r.driven_steps;
      }
    }
    if (opt.record) {
      r.obs.push_back(obs);
      r.actions.push_back(a);
      r.sim_states.push_back(env.sim_state());
    }
    ++r.length;
    const ExecNoise& en = opt.exec_noise;
    if (en.std > 0 && panda) {
      const bool on = exec_noise_applies(executed, en.off_below);  // the stream advances either way
      for (int k = 0; k < 3; ++k) {
        const float n = static_cast<float>(en.std * noise.normal());
        if (on) executed[k] = noisy_command(executed[k], n, en.symmetric);
      }
    }
    obs = env.step(executed);
    if (env.diverged()) break;
    if (env.success()) {
      r.success = true;
      if (opt.stop_on_success) break;
    }
  }
  r.success = r.success && !env.diverged();
  r.diverged = env.diverged();
  return r;
}

}  // namespace rynn::sim
