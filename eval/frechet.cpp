#include "eval/frechet.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace rynn::eval {

GaussianStats fit_gaussian(const Eigen::MatrixXd& x, const std::string& what) {
  if (x.rows() < 2)
    throw_error(what, ": ", x.rows(), " sample(s); a Frechet distance needs at least 2 (rows = samples)");
  if (x.cols() < 1) throw_error(what, ": 0 features per sample");
  if (!x.allFinite()) throw_error(what, ": features contain NaN or Inf");
  GaussianStats g;
  g.n = x.rows();
  g.mean = x.colwise().mean().transpose();
  Eigen::MatrixXd c = x.rowwise() - g.mean.transpose();
  g.cov = (c.transpose() * c) / double(x.rows() - 1);
  return g;
}

Eigen::MatrixXd sqrt_psd(const Eigen::MatrixXd& s) {
  RYNN_CHECK(s.rows() == s.cols()) << "sqrt_psd: matrix is " << s.rows() << "x" << s.cols();
  Eigen::MatrixXd sym = 0.5 * (s + s.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sym);
  RYNN_CHECK(es.info() == Eigen::Success) << "sqrt_psd: eigendecomposition failed";
  Eigen::VectorXd r = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * r.asDiagonal() * es.eigenvectors().transpose();
}

double frechet_distance(const GaussianStats& a, const GaussianStats& b) {
  RYNN_CHECK(a.mean.size() == b.mean.size()) << "frechet_distance: dims " << a.mean.size() << " vs " << b.mean.size();
  const Eigen::MatrixXd A = sqrt_psd(a.cov);
  Eigen::MatrixXd m = A * b.cov * A;
  m = 0.5 * (m + m.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m, Eigen::EigenvaluesOnly);
  RYNN_CHECK(es.info() == Eigen::Success) << "frechet_distance: eigendecomposition failed";
  const double tr_sqrt = es.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  const double fd = (a.mean - b.mean).squaredNorm() + a.cov.trace() + b.cov.trace() - 2.0 * tr_sqrt;
  return std::max(fd, 0.0);
}

double frechet_distance(const Eigen::MatrixXd& a, const std::string& what_a, const Eigen::MatrixXd& b,
                        const std::string& what_b) {
  if (a.cols() != b.cols())
    throw_error(what_b, ": ", b.cols(), " features per sample but ", what_a, " has ", a.cols());
  return frechet_distance(fit_gaussian(a, what_a), fit_gaussian(b, what_b));
}

}  // namespace rynn::eval
