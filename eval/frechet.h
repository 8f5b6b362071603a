#pragma once
// Frechet distance between two Gaussians fitted to feature sets (the FID/FVD distance), REFERENCE.md 5:
//   FD = |mu1 - mu2|^2 + Tr(S1) + Tr(S2) - 2 Tr sqrt(S1^(1/2) S2 S1^(1/2))
// which equals Tr(S1 + S2 - 2 sqrtm(S1 S2)) (S1 S2 is similar to A S2 A with A = S1^(1/2)), but only needs
// symmetric eigendecompositions: A from the eigenvalues of S1 clamped at 0, then the eigenvalues of the
// symmetric PSD matrix A S2 A, clamped at 0. All in double. S is the sample covariance (N-1), as
// numpy.cov(X, rowvar=False).
#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace rynn::eval {

struct GaussianStats {
  Eigen::VectorXd mean;  // (D)
  Eigen::MatrixXd cov;   // (D, D), sample covariance
  int64_t n = 0;         // samples it was fitted to
};

// x: (N, D), one sample per row. Fewer than 2 rows is a rynn::Error naming `what` (a file or a set).
GaussianStats fit_gaussian(const Eigen::MatrixXd& x, const std::string& what);

// Symmetric PSD square root: V diag(sqrt(max(l, 0))) V^T of the symmetrised input.
Eigen::MatrixXd sqrt_psd(const Eigen::MatrixXd& s);

// Dimensions must agree (RYNN_CHECK). Tiny negative round-off results are returned as 0.
double frechet_distance(const GaussianStats& a, const GaussianStats& b);

// Convenience: fit both sets and compare. Feature dimensions that differ are a rynn::Error naming both.
double frechet_distance(const Eigen::MatrixXd& a, const std::string& what_a, const Eigen::MatrixXd& b,
                        const std::string& what_b);

}  // namespace rynn::eval
