#pragma once
// Scripted experts. The Panda expert turns each goal of the task into a skill (pick-and-place, open drawer,
// press button, push), each a list of Cartesian waypoints for the grip site computed from the privileged
// sim state when the skill starts, and tracks them with proportional delta-EEF actions plus Gaussian noise.
// Grasps follow how the object lies now (a tipped-over carton is taken across its narrow side at its lying
// height), move off the plain grasp only when a finger pad would come down on a neighbour, and turn the object
// during the carry when it would not fit the target as grasped. A failed grasp or an unmet goal at the end is
// retried while steps remain.
#include <cstdint>
#include <memory>

#include "sim/policy.h"

namespace rynn::sim {

class Env;

struct ExpertConfig {
  double action_noise = 0.03;  // std of Gaussian noise on the 6 arm action dims
  double point_noise = 0.004;  // +- m uniform jitter of grasp / place points
  int max_retries = 3;
};

std::unique_ptr<Policy> make_panda_expert(const Env& env, uint64_t seed, ExpertConfig cfg = {});
std::unique_ptr<Policy> make_so100_expert(const Env& env, uint64_t seed);

}  // namespace rynn::sim
