#include "sim/so100_ik.h"

#include <ceres/ceres.h>

#include <cmath>

#include "core/check.h"

namespace rynn::sim::so100 {

namespace {

struct PositionCost {
  std::array<double, 3> target;
  double w;
  template <class T>
  bool operator()(const T* q, T* r) const {
    T p[3];
    forward_kinematics(q, p);
    for (int k = 0; k < 3; ++k) r[k] = T(w) * (p[k] - T(target[k]));
    return true;
  }
};

struct PoseCost {  // tool pointing down, jaws at the wanted yaw
  double yaw, w_down, w_yaw;
  template <class T>
  bool operator()(const T* q, T* r) const {
    r[0] = T(w_down) * (q[1] + q[2] + q[3]);
    r[1] = T(w_yaw) * (q[0] + q[4] - T(yaw));
    return true;
  }
};

struct AccelCost {  // second difference of three consecutive joint vectors
  double w;
  template <class T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    for (int k = 0; k < 5; ++k) r[k] = T(w) * (a[k] - T(2) * b[k] + c[k]);
    return true;
  }
};

}  // namespace

TrajectoryResult optimise_trajectory(const std::vector<std::array<double, 3>>& targets, const std::vector<double>& yaws,
                                     const Joints& q0, const TrajectoryWeights& w) {
  const int T = static_cast<int>(targets.size());
  RYNN_CHECK(T >= 1 && yaws.size() == targets.size()) << "targets " << T << ", yaws " << yaws.size();
  // Parameter blocks: q[0] is the fixed start, q[1..T] the unknowns (initialised at the start pose).
  std::vector<Joints> q(T + 2, q0);
  ceres::Problem problem;
  for (int t = 0; t <= T + 1; ++t) problem.AddParameterBlock(q[t].data(), 5);
  problem.SetParameterBlockConstant(q[0].data());
  for (int t = 1; t <= T; ++t) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PositionCost, 3, 5>(
                                 new PositionCost{targets[t - 1], std::sqrt(w.pos)}),
                             nullptr, q[t].data());
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PoseCost, 2, 5>(
                                 new PoseCost{yaws[t - 1], std::sqrt(w.down), std::sqrt(w.yaw)}),
                             nullptr, q[t].data());
    for (int k = 0; k < 5; ++k) {
      problem.SetParameterLowerBound(q[t].data(), k, kLo[k]);
      problem.SetParameterUpperBound(q[t].data(), k, kHi[k]);
    }
  }
  // q[T+1] mirrors q[T] (zero final acceleration): tie it with the acceleration terms only.
  for (int k = 0; k < 5; ++k) {
    problem.SetParameterLowerBound(q[T + 1].data(), k, kLo[k]);
    problem.SetParameterUpperBound(q[T + 1].data(), k, kHi[k]);
  }
  if (w.acc > 0)
    for (int t = 1; t <= T; ++t)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AccelCost, 5, 5, 5, 5>(new AccelCost{std::sqrt(w.acc)}),
                               nullptr, q[t - 1].data(), q[t].data(), q[t + 1].data());
  else
    problem.SetParameterBlockConstant(q[T + 1].data());
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  opt.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  opt.max_num_iterations = 100;
  opt.num_threads = 1;
  opt.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  TrajectoryResult r;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  for (int t = 1; t <= T; ++t) {
    r.q.push_back(q[t]);
    double p[3];
    forward_kinematics(q[t].data(), p);
    r.max_pos_error = std::max(r.max_pos_error, std::hypot(p[0] - targets[t - 1][0], p[1] - targets[t - 1][1],
                                                           p[2] - targets[t - 1][2]));
  }
  return r;
}

}  // namespace rynn::sim::so100
