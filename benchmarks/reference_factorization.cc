#include "benchmarks/reference_factorization.h"

#include <chrono>
#include <vector>

#include <ceres/crs_matrix.h>
#include <cholmod.h>
#include <Eigen/SparseCore>

#include "cairn/solvers/graph_problem.h"
#include "cholmod_view.h"  // solvers/src

namespace cairn {
namespace internal {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// J (free blocks only) as an Eigen sparse matrix.
Status FreeJacobian(GraphProblem* problem, Eigen::SparseMatrix<double>* jacobian) {
  const FreeBlockStructure structure = problem->ComputeFreeBlockStructure();
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = structure.pointers;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem->problem()->Evaluate(options, &cost, nullptr, nullptr, &crs)) {
    return Status::Internal("reference factorization: evaluating J failed");
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(crs.values.size());
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k)
      entries.emplace_back(r, crs.cols[k], crs.values[k]);
  }
  jacobian->resize(crs.num_rows, crs.num_cols);
  jacobian->setFromTriplets(entries.begin(), entries.end());
  return Status::Ok();
}

}  // namespace

Status TimeReferenceFactorization(const PoseGraph& graph, ReferenceFactorization* out) {
  GraphProblem problem(graph);
  OptimizerSummary gauge;
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/true, &gauge));
  Eigen::SparseMatrix<double> jacobian;
  CAIRN_RETURN_IF_ERROR(FreeJacobian(&problem, &jacobian));
  // The lower triangle of J^T J, column-major with sorted rows (CHOLMOD's stype -1).
  Eigen::SparseMatrix<double> normal =
      (jacobian.transpose() * jacobian).triangularView<Eigen::Lower>();
  normal.makeCompressed();

  cholmod_common common;
  cholmod_start(&common);
  common.nmethods = 1;
  common.method[0].ordering = CHOLMOD_NESDIS;
  common.supernodal = CHOLMOD_SUPERNODAL;
  cholmod_sparse matrix = LowerTriangleView(&normal);

  auto start = std::chrono::steady_clock::now();
  cholmod_factor* factor = cholmod_analyze(&matrix, &common);
  ReferenceFactorization result;
  result.analyze_seconds = SecondsSince(start);
  Status status = Status::Ok();
  if (factor == nullptr) {
    status = Status::Internal("reference factorization: cholmod_analyze failed");
  } else {
    result.flops = common.fl;
    result.factor_nonzeros = common.lnz;
    start = std::chrono::steady_clock::now();
    const int ok = cholmod_factorize(&matrix, factor, &common);
    result.seconds = SecondsSince(start);
    if (!ok || common.status != CHOLMOD_OK) {
      status = Status::Internal("reference factorization: cholmod_factorize failed (status " +
                                std::to_string(common.status) + ")");
    }
    cholmod_free_factor(&factor, &common);
  }
  cholmod_finish(&common);
  result.rows = static_cast<int>(normal.rows());
  if (status.ok()) *out = result;
  return status;
}

}  // namespace internal
}  // namespace cairn
