#pragma once
// Anything that maps observations to actions in an Env: the scripted experts here, learned policies in eval/.
#include <vector>

#include "sim/observation.h"

namespace rynn::sim {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual void reset() {}
  // Panda: 7-D in [-1,1]; SO100: 6 absolute joint targets.
  virtual std::vector<float> act(const Observation& obs) = 0;
};

}  // namespace rynn::sim
