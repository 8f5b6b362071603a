#include "sim/osc.h"

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "sim/mujoco_util.h"

namespace rynn::sim {

OscController::OscController(const mjModel* m, OscConfig cfg) : cfg_(cfg) {
  site_ = site_id(m, "grip");
  for (int i = 0; i < panda::kArmJoints; ++i) {
    int j = joint_id(m, "panda_j" + std::to_string(i + 1));
    qadr_[i] = m->jnt_qposadr[j];
    dadr_[i] = m->jnt_dofadr[j];
  }
}

void OscController::set_goal(const mjData* d, const double delta[6]) {
  for (int k = 0; k < 3; ++k) goal_pos_[k] = d->site_xpos[3 * site_ + k] + delta[k] * cfg_.pos_scale;
  double cur[4], rot[4], axis[3] = {delta[3], delta[4], delta[5]};
  mju_mat2Quat(cur, d->site_xmat + 9 * site_);
  double angle = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (angle < 1e-9) {
    for (int k = 0; k < 4; ++k) goal_quat_[k] = cur[k];
    return;
  }
  for (double& a : axis) a /= angle;
  mju_axisAngle2Quat(rot, axis, angle * cfg_.rot_scale);
  mju_mulQuat(goal_quat_, rot, cur);  // world-frame rotation: applied on the left
}

void OscController::apply(const mjModel* m, mjData* d) const {
  constexpr int n = panda::kArmJoints;
  const int nv = m->nv;
  std::vector<double> jacp(3 * nv), jacr(3 * nv), fullm(nv * nv);
  mj_jacSite(m, d, jacp.data(), jacr.data(), site_);
  mj_fullM(m, fullm.data(), d->qM);
  Eigen::Matrix<double, 6, n> J;
  Eigen::Matrix<double, n, n> M;
  Eigen::Matrix<double, n, 1> qd, q, bias;
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < 3; ++r) {
      J(r, i) = jacp[r * nv + dadr_[i]];
      J(r + 3, i) = jacr[r * nv + dadr_[i]];
    }
    for (int j = 0; j < n; ++j) M(i, j) = fullm[dadr_[i] * nv + dadr_[j]];
    qd(i) = d->qvel[dadr_[i]];
    q(i) = d->qpos[qadr_[i]];
    bias(i) = d->qfrc_bias[dadr_[i]];
  }
  // Pose error (world frame): position, and axis-angle of goal * current^-1.
  Eigen::Matrix<double, 6, 1> err;
  for (int k = 0; k < 3; ++k) err(k) = goal_pos_[k] - d->site_xpos[3 * site_ + k];
  double cur[4], res[3];
  mju_mat2Quat(cur, d->site_xmat + 9 * site_);
  mju_subQuat(res, goal_quat_, cur);  // rotation taking cur to goal, in cur's frame
  // Express in world frame: rotate by cur.
  double world[3];
  mju_rotVecQuat(world, res, cur);
  for (int k = 0; k < 3; ++k) err(3 + k) = world[k];
  const double kd = 2.0 * std::sqrt(cfg_.kp);
  Eigen::Matrix<double, 6, 1> vel = J * qd;
  Eigen::Matrix<double, 6, 1> acc = cfg_.kp * err - kd * vel;
  Eigen::Matrix<double, n, n> Minv = M.inverse();
  Eigen::Matrix<double, 6, 6> lambda_inv = J * Minv * J.transpose();
  Eigen::Matrix<double, 6, 6> lambda = lambda_inv.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::Matrix<double, n, 1> tau = J.transpose() * (lambda * acc);
  // Null-space posture task, projected so that it does not disturb the end effector.
  Eigen::Matrix<double, n, 6> Jbar = Minv * J.transpose() * lambda;
  Eigen::Matrix<double, n, n> N = Eigen::Matrix<double, n, n>::Identity() - Jbar * J;
  Eigen::Matrix<double, n, 1> q0;
  for (int i = 0; i < n; ++i) q0(i) = q_null_[i];
  const double kd_null = 2.0 * std::sqrt(cfg_.kp_null);
  Eigen::Matrix<double, n, 1> tau_null = M * (cfg_.kp_null * (q0 - q) - kd_null * qd);
  tau += N.transpose() * tau_null + bias;
  for (int i = 0; i < n; ++i) d->ctrl[i] = tau(i);
}

}  // namespace rynn::sim
