#include "cairn/analysis/fisher_information.h"

#include <vector>

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include "cairn/analysis/tree_connectivity.h"
#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/solvers/graph_problem.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/solvers/sparse_cholesky.h"

namespace cairn {
namespace {

// log det(L_r (x) I_dr + D) for the structure's rotation part (see the header).
Status CoupledRotationLogDet(const GraphStructure& s, double* log_det) {
  ReducedLaplacian rotation;
  CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(s, LaplacianPart::kRotation, &rotation));
  const int d = s.rotation_dim;
  const int m = static_cast<int>(rotation.matrix.rows());
  std::vector<Eigen::Triplet<double>> triplets;
  for (int k = 0; k < rotation.matrix.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(rotation.matrix, k); it; ++it) {
      for (int a = 0; a < d; ++a)
        triplets.emplace_back(d * it.row() + a, d * it.col() + a, it.value());
    }
  }
  for (const WeightedEdge& e : s.edges) {
    const int row = rotation.row_of[e.from];
    if (row < 0) continue;
    const Eigen::Vector3d delta = s.positions[e.to] - s.positions[e.from];
    if (d == 1) {
      triplets.emplace_back(row, row, e.translation * delta.head<2>().squaredNorm());
    } else {
      const Eigen::Matrix3d block =
          4.0 * e.translation *
          (delta.squaredNorm() * Eigen::Matrix3d::Identity() - delta * delta.transpose());
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) triplets.emplace_back(3 * row + a, 3 * row + b, block(a, b));
      }
    }
  }
  Eigen::SparseMatrix<double> matrix(d * m, d * m);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  return SparseLogDeterminant(matrix, log_det);
}

// tau of one part: log det of its reduced Laplacian.
Status PartTau(const GraphStructure& s, LaplacianPart part, double* tau) {
  ReducedLaplacian reduced;
  CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(s, part, &reduced));
  return SparseLogDeterminant(reduced.matrix, tau);
}

}  // namespace

Status ComputeDOptimality(const PoseGraph& graph, WeightRule rule, DOptimality* d_optimality) {
  GraphStructure approx, lower, upper;
  CAIRN_RETURN_IF_ERROR(BuildGraphStructure(graph, rule, &approx));
  CAIRN_RETURN_IF_ERROR(BuildGraphStructure(graph, WeightRule::kLowerBound, &lower));
  CAIRN_RETURN_IF_ERROR(BuildGraphStructure(graph, WeightRule::kUpperBound, &upper));
  // Five factorizations: tau_t, tau_r of the approximation and of the lower bound, tau_t of the
  // upper bound; its rotation part is the coupled log det.
  DOptimality out;
  double lower_t = 0.0, lower_r = 0.0, upper_t = 0.0, coupled = 0.0;
  CAIRN_RETURN_IF_ERROR(PartTau(approx, LaplacianPart::kTranslation, &out.translation_tau));
  CAIRN_RETURN_IF_ERROR(PartTau(approx, LaplacianPart::kRotation, &out.rotation_tau));
  CAIRN_RETURN_IF_ERROR(PartTau(lower, LaplacianPart::kTranslation, &lower_t));
  CAIRN_RETURN_IF_ERROR(PartTau(lower, LaplacianPart::kRotation, &lower_r));
  CAIRN_RETURN_IF_ERROR(PartTau(upper, LaplacianPart::kTranslation, &upper_t));
  CAIRN_RETURN_IF_ERROR(CoupledRotationLogDet(upper, &coupled));
  const int dt = approx.translation_dim, dr = approx.rotation_dim;
  out.approximation = dt * out.translation_tau + dr * out.rotation_tau;
  out.lower = dt * lower_t + dr * lower_r;
  out.upper = dt * upper_t + coupled;
  int free_t = 0, free_r = 0;
  for (int i = 0; i < approx.vertex_count(); ++i) {
    free_t += !approx.translation_removed[i];
    free_r += !approx.rotation_removed[i];
  }
  out.dimension = dt * free_t + dr * free_r;
  *d_optimality = out;
  return Status::Ok();
}

Status ComputeExactFisherLogDeterminant(const PoseGraph& graph, double* log_det, int* dimension) {
  if (graph.factors().empty()) return Status::InvalidArgument("graph has no factors");
  internal::GraphProblem problem(graph);
  OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/false, &summary));
  ceres::Problem* p = problem.problem();
  ceres::Problem::EvaluateOptions options;
  std::vector<double*> blocks;
  p->GetParameterBlocks(&blocks);
  // Only the free blocks: Evaluate treats the others as constant and gives them no columns.
  for (double* block : blocks) {
    if (!p->IsParameterBlockConstant(block)) options.parameter_blocks.push_back(block);
  }
  if (options.parameter_blocks.empty())
    return Status::FailedPrecondition("every vertex is held constant");
  options.apply_loss_function = false;
  options.num_threads = 1;
  ceres::CRSMatrix jacobian;
  double cost = 0.0;
  if (!p->Evaluate(options, &cost, nullptr, nullptr, &jacobian)) {
    return Status::Internal("ceres::Problem::Evaluate failed");
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> j(jacobian.num_rows, jacobian.num_cols);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(jacobian.values.size());
  for (int r = 0; r < jacobian.num_rows; ++r) {
    for (int k = jacobian.rows[r]; k < jacobian.rows[r + 1]; ++k) {
      triplets.emplace_back(r, jacobian.cols[k], jacobian.values[k]);
    }
  }
  j.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SparseMatrix<double> jt = j.transpose();
  const Eigen::SparseMatrix<double> fim = (jt * j).pruned();
  Status status = SparseLogDeterminant(fim, log_det);
  if (!status.ok()) {
    return Status::FailedPrecondition(
        "the FIM J^T J at the current estimate is singular (unobservable "
        "directions): " +
        status.message());
  }
  if (dimension != nullptr) *dimension = static_cast<int>(fim.rows());
  return Status::Ok();
}

}  // namespace cairn
