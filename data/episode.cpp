#include "data/episode.h"

#include <cmath>

#include "core/check.h"

namespace rynn::data {

void validate_episode(const Episode& e, const std::string& where) {
  const size_t T = size_t(e.length);
  auto size_is = [&](const char* field, size_t got, size_t want) {
    if (got != want) throw_error(where, ": ", field, ": ", got, " values, expected ", want);
  };
  if (e.length <= 0) throw_error(where, ": length: episode has no frames");
  size_is("actions", e.actions.size(), T * e.action_dim);
  size_is("state", e.state.size(), T * e.state_dim);
  const size_t img = size_t(e.height) * e.width * 3;
  if (!e.front.empty() || !e.wrist.empty()) {
    size_is("front", e.front.size(), T * img);
    size_is("wrist", e.wrist.size(), T * img);
  }
  if (!e.joint_states.empty()) size_is("joint_states", e.joint_states.size(), T * e.joint_dim);
  if (!e.sim_states.empty()) size_is("sim_states", e.sim_states.size(), T * e.sim_state_dim);
  for (size_t i = 0; i < e.actions.size(); ++i)
    if (!std::isfinite(e.actions[i]))
      throw_error(where, ": actions: non-finite value at frame ", i / e.action_dim, ", dim ", i % e.action_dim);
  for (size_t i = 0; i < e.state.size(); ++i)
    if (!std::isfinite(e.state[i]))
      throw_error(where, ": state: non-finite value at frame ", i / e.state_dim, ", dim ", i % e.state_dim);
}

}  // namespace rynn::data
