#pragma once
// Operational-space control of the Panda-like arm's "grip" site (robosuite's OSC_POSE convention):
// a 7-D action in [-1,1] sets a goal pose once per control step (position + action[0:3] * 0.05 m,
// orientation rotated by action[3:6] * 0.5 rad about world axes), and every physics step the torques
//   tau = J^T Lambda (kp e - kd v) + N^T M (kp_null (q0 - q) - kd_null qdot) + bias
// drive the site to it (kp 150, critical damping kd = 2 sqrt(kp)); Lambda = (J M^-1 J^T)^-1 over the arm's dofs.
#include <mujoco/mujoco.h>

#include <array>

#include "sim/panda.h"

namespace rynn::sim {

struct OscConfig {
  double kp = 150.0;
  double pos_scale = 0.05;  // m per unit action
  double rot_scale = 0.5;   // rad per unit action
  double kp_null = 10.0;
};

class OscController {
 public:
  OscController(const mjModel* m, OscConfig cfg = {});
  // Sets the goal from the current site pose and a 6-D delta (already clipped to [-1,1]).
  void set_goal(const mjData* d, const double delta[6]);
  // Writes the arm motor controls (d->ctrl[0..6]) for the current state.
  void apply(const mjModel* m, mjData* d) const;
  void set_null_posture(const std::array<double, panda::kArmJoints>& q) { q_null_ = q; }

 private:
  OscConfig cfg_;
  int site_ = -1;
  int qadr_[panda::kArmJoints], dadr_[panda::kArmJoints];
  double goal_pos_[3] = {0, 0, 0};
  double goal_quat_[4] = {1, 0, 0, 0};
  std::array<double, panda::kArmJoints> q_null_ = panda::kHomeQpos;
};

}  // namespace rynn::sim
