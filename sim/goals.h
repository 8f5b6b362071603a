#pragma once
// Success predicates: whether one Goal of a task holds in an Env's current state.
#include <string>

#include "sim/task.h"

namespace rynn::sim {

class Env;

bool goal_met(const Env& env, const Goal& g);
std::string describe(const Goal& g);  // "on(bowl_a, plate)"

}  // namespace rynn::sim
