#ifndef CAIRN_CORE_INFORMATION_H_
#define CAIRN_CORE_INFORMATION_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "cairn/core/status.h"

namespace cairn {

// Information matrices (inverse covariances) of factors.

// n x n symmetric matrix from its upper triangle given row by row (g2o's file order).
Eigen::MatrixXd UpperTriangleToSymmetric(const double* upper, int n);
// The upper triangle of `m`, row by row.
void SymmetricToUpperTriangle(const Eigen::MatrixXd& m, double* upper);

// The largest information entry accepted: beyond it chi2 overflows for errors of ordinary size
// (entries of 1e100 mean standard deviations of 1e-50; no sensor is that precise).
constexpr double kMaxInformationEntry = 1e100;

// OK when `information` is size x size, finite, no entry above kMaxInformationEntry in
// magnitude, symmetric and positive definite; otherwise a
// message saying which (e.g. "information matrix is not positive definite (smallest eigenvalue
// -3; ...)").
Status ValidateInformation(const Eigen::MatrixXd& information, int size);

// Projects a symmetric matrix to the nearest positive-definite one with eigenvalues no smaller
// than kInformationEigenvalueFloor * max(|largest eigenvalue|, 1). Returns true when it changed.
constexpr double kInformationEigenvalueFloor = 1e-9;
bool RepairInformation(Eigen::MatrixXd* information);

// Upper Cholesky factor U of a positive-definite matrix (information = U^T U), the square-root
// information every factor's residual is weighted by: residual = U e, so |U e|^2 = e^T *
// information
// * e (chi2). The one place cairn takes it; the fixed-size form is for costs of a known size.
//   `information` must be positive definite and (fixed form) kSize x kSize: validated factors'
//   information is (ValidateInformation).
Eigen::MatrixXd UpperCholeskyFactor(const Eigen::MatrixXd& information);
template <int kSize, typename Derived>
Eigen::Matrix<double, kSize, kSize> SquareRootInformation(
    const Eigen::MatrixBase<Derived>& information) {
  return Eigen::Matrix<double, kSize, kSize>(information).llt().matrixU();
}

}  // namespace cairn

#endif  // CAIRN_CORE_INFORMATION_H_
