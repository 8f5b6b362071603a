#pragma once
#include <cstdint>
#include <vector>

namespace rynn::sim {

// One observation. Images are (H,W,3) RGB, top row first (upright); empty when rendering is off.
struct Observation {
  int height = 0, width = 0;
  std::vector<uint8_t> front, wrist;  // agentview, eye_in_hand
  // Panda: 8 = eef pos (3), eef axis-angle (3, world frame), gripper finger qpos (2, +left, -right);
  // SO100: the 6 joint positions (5 arm joints + gripper opening).
  std::vector<float> state;
  std::vector<float> joint_states;  // arm joint positions (Panda 7, SO100 5)
};

}  // namespace rynn::sim
