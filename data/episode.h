#pragma once
// One demonstration as rynn uses it, whatever file it came from.
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::data {

struct Episode {
  std::string instruction;
  int64_t length = 0;  // T frames
  int height = 0, width = 0;
  std::vector<uint8_t> front, wrist;  // (T,H,W,3) RGB, top row first (upright, as the policy sees them)
  int state_dim = 8, action_dim = 7;
  std::vector<float> state;    // (T,state_dim)  LIBERO: ee_pos(3) + ee_ori axis-angle(3) + gripper_states(2)
  std::vector<float> actions;  // (T,action_dim)
  std::vector<float> joint_states;  // optional (T,joint_dim)
  int joint_dim = 7;
  std::vector<double> sim_states;  // optional (T,sim_state_dim)
  int sim_state_dim = 0;
};

// Checks sizes against length/dims and that actions and state are finite; throws rynn::Error
// "<where>: <field>: ..." otherwise.
void validate_episode(const Episode& e, const std::string& where);

}  // namespace rynn::data
