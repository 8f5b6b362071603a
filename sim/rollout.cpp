#include "sim/rollout.h"

#include <algorithm>

#include "core/rng.h"

namespace rynn::sim {

EpisodeRecord run_episode(Env& env, Policy& policy, int init_index, const RolloutOptions& opt) {
  EpisodeRecord r;
  r.init_index = init_index;
  policy.reset();
  Observation obs = opt.demo_init ? env.reset_demo(init_index) : env.reset(init_index);
  r.init_state = env.sim_state();
  const bool panda = env.info().action_dim == 7;
  for (int k = 0; k < opt.wait_steps && !env.diverged(); ++k) {
    std::vector<float> wait = panda ? std::vector<float>{0, 0, 0, 0, 0, 0, -1} : obs.state;
    obs = env.step(wait);
  }
  const int limit = env.info().max_steps;
  Rng noise(opt.exec_noise_seed);
  for (int t = 0; t < limit; ++t) {
    std::vector<float> a = policy.act(obs);
    if (opt.record) {
      r.obs.push_back(obs);
      r.actions.push_back(a);
      r.sim_states.push_back(env.sim_state());
    }
    ++r.length;
    std::vector<float> executed = a;
    if (opt.exec_noise > 0 && panda)
      for (int k = 0; k < 3; ++k)
        executed[k] = std::clamp(executed[k] + static_cast<float>(opt.exec_noise * noise.normal()), -1.0f, 1.0f);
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
