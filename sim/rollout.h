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
  std::vector<Observation> obs;                // T observations, obs[t] is seen before actions[t]
  std::vector<std::vector<float>> actions;     // T actions
  std::vector<std::vector<double>> sim_states; // T flattened sim states (Env::sim_state) before actions[t]
  std::vector<double> init_state;              // the initial state (= sim_states[0])
};

struct RolloutOptions {
  bool record = true;
  int wait_steps = 0;        // LIBERO evaluation: first steps send [0,0,0,0,0,0,-1] (not recorded)
  bool stop_on_success = true;
  bool demo_init = false;    // start from Env::reset_demo(init_index) instead of evaluation state init_index
};

// Resets env to init_index and runs policy until success, divergence or max_steps (+ wait_steps).
EpisodeRecord run_episode(Env& env, Policy& policy, int init_index, const RolloutOptions& opt = {});

}  // namespace rynn::sim
