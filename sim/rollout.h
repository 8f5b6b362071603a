#pragma once
// Runs one episode of a policy in an Env and optionally records it (what demo writers need).
#include <cstdint>
#include <vector>

#include "sim/env.h"

namespace rynn::sim {

struct EpisodeRecord {
  int init_index = 0;
  bool success = false, diverged = false;
  int length = 0;                              // recorded steps T
  int driven_steps = 0;                        // of those, steps that ran RolloutOptions::driver's action
  std::vector<Observation> obs;                // T observations, obs[t] is seen before actions[t]
  std::vector<std::vector<float>> actions;     // T actions
  std::vector<std::vector<double>> sim_states; // T flattened sim states (Env::sim_state) before actions[t]
  std::vector<double> init_state;              // the initial state (= sim_states[0])
};

// DART (Laskey et al. 2017): Gaussian noise added to the 3 position dims of the action the Panda executes, while
// the policy's own action is recorded. A closed-loop expert then shows how it corrects from states its clean demos
// never visit. SO100 (joint targets): not applied. One struct, copied whole from a run's data config to the demo
// generator to each episode, so an option added here travels without a copy per field.
struct ExecNoise {
  double std = 0.0;  // 0: none
  // false (as before 2026-12-24): executed = clamp(a + noise, -1, 1). The clamp biases every large command toward
  // 0 (a saturated one moves 0.8 of itself on average at std 0.5), so the demos' recorded commands overstate the
  // motion they made: the Object DART demos move 0.90 cm per recorded x unit, clean ones 1.23 (docs/RESULTS.md).
  // true: executed = a + clamp(noise, -(1 - |a|), 1 - |a|): the noise truncated symmetrically about a, so the
  // executed command is a on average and in [-1, 1] (a saturated command runs clean).
  bool symmetric = false;
  // > 0: no noise on a step whose largest position command |a_k| (k < 3) is below this. rynn's expert commands
  // (target - pos) / 5 cm, so the noise stops within off_below x 5 cm of each waypoint (along every axis): the
  // demos still show the expert correcting from where the noise pushed it, but it arrives at the grasp point,
  // and closes the gripper there, as in clean demos (with full noise its ee moves 3.1 mm a step in the 3 steps
  // before the close, clean 1.3). Measured at 0.3 on Spatial task 0: 4 / 20 against 10 / 20 with noise on every
  // step, the grasps further off (docs/RESULTS.md): the corrections near the grasp matter more. 0: every step.
  double off_below = 0.0;
};

struct RolloutOptions {
  bool record = true;
  int wait_steps = 0;        // LIBERO evaluation: first steps send [0,0,0,0,0,0,-1] (not recorded)
  bool stop_on_success = true;
  bool demo_init = false;    // start from Env::reset_demo(init_index) instead of evaluation state init_index
  ExecNoise exec_noise;      // DART noise on the executed actions (none by default)
  uint64_t exec_noise_seed = 0;  // this episode's noise stream (demo_noise_seed)
  // DAgger (Ross et al. 2011): when set, `driver` (a learned policy) chooses what is executed while `policy`
  // (the expert) still labels every step: the recorded action is the expert's for the observation the driver
  // brought about. Both act() at every step, so each keeps its own state (the expert's waypoints, the driver's
  // chunk queue). A step executes the expert's action instead with probability expert_share (the mixing of
  // DAgger's first iterations; 1: the expert's own episode, 0: the driver alone), drawn from driver_seed.
  Policy* driver = nullptr;
  double expert_share = 0.0;
  uint64_t driver_seed = 0;
};
// One executed position command: a plus the noise sample n, as ExecNoise::symmetric says.
float noisy_command(float a, float n, bool symmetric);
// Whether the noise applies to the action a (its first 3 dims the position command): off_below <= 0, or
// max_k<3 |a_k| >= off_below.
bool exec_noise_applies(const std::vector<float>& a, double off_below);

// The k-th demonstration start for a seed: an index for Env::reset_demo (fresh layouts, never one of the 50
// evaluation states). The same seed gives the same starts; seeds below 1000 give disjoint ones. Shared by
// `rynn sim gen` and the demos `rynn train` makes on first use, so both write the same episodes.
inline int demo_init_index(uint64_t seed, int k) { return static_cast<int>(seed % 1000) * 1000 + k; }
// How many demo starts to try for `demos` successful episodes before giving up on a task.
inline int demo_attempt_budget(int64_t demos) { return static_cast<int>(2 * demos + 10); }
// The expert's seed for attempt k of task id.
inline uint64_t demo_expert_seed(uint64_t seed, int64_t id, int k) {
  return seed * 1000003ULL + static_cast<uint64_t>(id) * 1009ULL + static_cast<uint64_t>(k);
}
// The seed of the executed-action noise (RolloutOptions::exec_noise_seed) for attempt k of task id: the expert's,
// scrambled, so the two streams differ.
inline uint64_t demo_noise_seed(uint64_t seed, int64_t id, int k) {
  return demo_expert_seed(seed, id, k) ^ 0x9E3779B97F4A7C15ULL;
}

// Resets env to init_index and runs policy until success, divergence or max_steps (+ wait_steps). With
// opt.driver, the driver's actions (mixed with the policy's) run and the policy's are recorded (DAgger).
EpisodeRecord run_episode(Env& env, Policy& policy, int init_index, const RolloutOptions& opt = {});

}  // namespace rynn::sim
