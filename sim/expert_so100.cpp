#include "core/check.h"
#include "sim/env.h"
#include "sim/expert.h"

namespace rynn::sim {

std::unique_ptr<Policy> make_so100_expert(const Env& env, uint64_t seed) {
  throw_error("sim: the SO100 expert is not available yet (", env.def().suite, ")");
}

}  // namespace rynn::sim
