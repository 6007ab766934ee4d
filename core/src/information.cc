#include "cairn/core/information.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace cairn {

Eigen::MatrixXd UpperTriangleToSymmetric(const double* upper, int n) {
  Eigen::MatrixXd m(n, n);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      m(i, j) = m(j, i) = upper[k++];
    }
  }
  return m;
}

void SymmetricToUpperTriangle(const Eigen::MatrixXd& m, double* upper) {
  int k = 0;
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = i; j < m.cols(); ++j) upper[k++] = m(i, j);
  }
}

Status ValidateInformation(const Eigen::MatrixXd& information, int size) {
  if (information.rows() != size || information.cols() != size) {
    std::ostringstream message;
    message << "information matrix is " << information.rows() << "x" << information.cols()
            << ", expected " << size << "x" << size;
    return Status::InvalidArgument(message.str());
  }
  if (!information.allFinite()) return Status::InvalidArgument("information matrix is not finite");
  if (information.cwiseAbs().maxCoeff() > kMaxInformationEntry) {
    std::ostringstream message;
    message << "information matrix has an entry of magnitude " << information.cwiseAbs().maxCoeff()
            << ", above " << kMaxInformationEntry << " (chi2 would overflow)";
    return Status::InvalidArgument(message.str());
  }
  const double scale = std::max(information.cwiseAbs().maxCoeff(), 1e-300);
  if ((information - information.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return Status::InvalidArgument("information matrix is not symmetric");
  }
  // Gershgorin: every eigenvalue lies in a disc a_ii +- sum_j!=i |a_ij|; when every disc lies
  // right of 0 the matrix is positive definite without an eigen-decomposition (the usual
  // diagonal or diagonally dominant information).
  const Eigen::VectorXd disc_left_ends =
      2.0 * information.diagonal() - information.cwiseAbs().rowwise().sum();
  const double min_eigenvalue =
      disc_left_ends.minCoeff() > 0.0
          ? disc_left_ends.minCoeff()  // a lower bound; only its sign is used
          : Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(information, Eigen::EigenvaluesOnly)
                .eigenvalues()
                .minCoeff();
  if (!(min_eigenvalue > 0.0)) {
    std::ostringstream message;
    message << "information matrix is not positive definite (smallest eigenvalue " << min_eigenvalue
            << "; reading with ReadOptions::repair_information, --repair_information in the "
               "tools, projects it to the nearest positive-definite matrix)";
    return Status::InvalidArgument(message.str());
  }
  if (information.llt().info() != Eigen::Success) {
    return Status::InvalidArgument(
        "information matrix is numerically not positive definite "
        "(Cholesky factorization failed)");
  }
  return Status::Ok();
}

bool RepairInformation(Eigen::MatrixXd* information) {
  const Eigen::MatrixXd symmetric = 0.5 * *information + 0.5 * information->transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(symmetric);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double floor = kInformationEigenvalueFloor * std::max(values.cwiseAbs().maxCoeff(), 1.0);
  if (values.minCoeff() >= floor && symmetric == *information) return false;
  const Eigen::VectorXd clamped = values.cwiseMax(floor);
  const Eigen::MatrixXd projected =
      eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
  *information = 0.5 * (projected + projected.transpose());  // exactly symmetric
  return true;
}

Eigen::MatrixXd UpperCholeskyFactor(const Eigen::MatrixXd& information) {
  return information.llt().matrixU();
}

}  // namespace cairn
