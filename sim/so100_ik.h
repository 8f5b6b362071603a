#pragma once
// Kinematics of the SO100-style arm for its expert: analytic forward kinematics (templated, so Ceres can
// differentiate it), and trajectory optimisation: given Cartesian targets for every control step, find the
// joint trajectory q_1..q_T (5 joints each) minimising
//   sum_t w_pos |FK(q_t) - p_t|^2 + w_down (q1+q2+q3)_t^2 + w_yaw (q0+q4 - yaw_t)^2 + w_acc |q_{t+1} - 2 q_t + q_{t-1}|^2
// as ONE sparse nonlinear least-squares problem (Ceres, sparse normal Cholesky on SuiteSparse), within joint
// limits, with q_0 fixed to the current joints. Solving per-step IK is the special case w_acc = 0.
#include <array>
#include <cmath>
#include <vector>

#include "sim/so100.h"

namespace rynn::sim::so100 {

using Joints = std::array<double, 5>;

// Grip-site position relative to the arm's base (m). Tool points down when q1 + q2 + q3 = 0; the jaws then
// open along yaw q0 + q4.
template <class T>
void forward_kinematics(const T* q, T* p) {
  using std::cos;
  using std::sin;
  // Inner to outer: tool drop, wrist drop (rotated by flex q3), forearm (elbow q2), upper arm (lift q1), pan q0.
  const T s123 = q[1] + q[2] + q[3], s12 = q[1] + q[2];
  // In the pan frame (x forward, z up); Ry(a) maps (x, z) -> (x cos a + z sin a, -x sin a + z cos a).
  const T drop = T(kWristDrop + kToolDrop);
  T x = T(kForearm) * cos(s12) + (-drop) * sin(s123) + T(kUpper) * sin(q[1]);
  T z = T(kShoulderZ + kLiftZ) - T(kForearm) * sin(s12) + (-drop) * cos(s123) + T(kUpper) * cos(q[1]);
  p[0] = x * cos(q[0]);
  p[1] = x * sin(q[0]);
  p[2] = z;
}

struct TrajectoryWeights {
  double pos = 1000.0, down = 30.0, yaw = 3.0, acc = 20.0;
};

struct TrajectoryResult {
  std::vector<Joints> q;  // T solutions (targets for steps 1..T)
  double max_pos_error = 0;  // m, over all steps
  int iterations = 0;
  bool converged = false;
};

// targets: T positions relative to the base; yaws: T jaw yaws; q0: current joints.
TrajectoryResult optimise_trajectory(const std::vector<std::array<double, 3>>& targets, const std::vector<double>& yaws,
                                     const Joints& q0, const TrajectoryWeights& w = {});

}  // namespace rynn::sim::so100
