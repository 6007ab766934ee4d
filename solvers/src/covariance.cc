#include "cairn/solvers/covariance.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>

#include <Eigen/Cholesky>

#include "cairn/solvers/block_sparse_cholesky.h"
#include "cairn/solvers/graph_problem.h"
#include "factor_linearization.h"

namespace cairn {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Ceres' quaternion tangent d is half a rotation vector (q (+) d = [sin|d| d/|d|, cos|d|] q,
// a rotation by 2|d|); SE2's tangent is already [dx dy dtheta].
Eigen::MatrixXd TangentToWorldPerturbation(VertexKind kind) {
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(kind == VertexKind::kSE2 ? 3 : 6);
  if (kind == VertexKind::kSE3) scale.tail<3>().setConstant(2.0);
  return scale.asDiagonal();
}

// J^T J of the whitened, robustified problem over its free parameter blocks (tangent
// coordinates), factorized: one block per free vertex.
struct FactorizedInformation {
  internal::FreeBlockStructure structure;
  internal::BlockSparseCholesky cholesky;
};

// Adds each residual block's J_a^T J_b (Ceres' tangent-space, robustified Jacobians).
Status AccumulateInformation(ceres::Problem& problem, FactorizedInformation* out) {
  const internal::FreeBlockStructure& structure = out->structure;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<RowMajor> jacobians;
  std::vector<double*> pointers;
  for (size_t r = 0; r < structure.residuals.size(); ++r) {
    const std::vector<int>& blocks = structure.residual_blocks[r];
    const int residuals =
        problem.GetCostFunctionForResidualBlock(structure.residuals[r])->num_residuals();
    jacobians.resize(blocks.size());
    pointers.assign(blocks.size(), nullptr);
    for (size_t a = 0; a < blocks.size(); ++a) {
      if (blocks[a] < 0) continue;
      jacobians[a].resize(residuals, structure.tangent_sizes[blocks[a]]);
      pointers[a] = jacobians[a].data();
    }
    double cost = 0.0;
    if (!problem.EvaluateResidualBlock(structure.residuals[r], /*apply_loss_function=*/true, &cost,
                                       nullptr, pointers.data())) {
      return Status::Internal("covariances: evaluating residual block " + std::to_string(r) +
                              " failed");
    }
    for (size_t a = 0; a < blocks.size(); ++a) {
      if (blocks[a] < 0) continue;
      for (size_t b = 0; b <= a; ++b) {
        if (blocks[b] < 0) continue;
        if (!jacobians[a].allFinite() || !jacobians[b].allFinite()) {
          return Status::Internal("covariances: residual block " + std::to_string(r) +
                                  " has a non-finite Jacobian");
        }
        Eigen::MatrixXd product = jacobians[a].transpose() * jacobians[b];
        // A block paired with itself (a vertex twice in one factor) adds both cross terms.
        if (a != b && blocks[a] == blocks[b]) product += Eigen::MatrixXd(product.transpose());
        CAIRN_RETURN_IF_ERROR(out->cholesky.AddBlock(blocks[a], blocks[b], product));
      }
    }
  }
  return Status::Ok();
}

Status FactorizeInformation(internal::GraphProblem& problem, FactorizedInformation* out) {
  out->structure = problem.ComputeFreeBlockStructure();
  CAIRN_RETURN_IF_ERROR(
      out->cholesky.Analyze(out->structure.tangent_sizes, out->structure.adjacency));
  CAIRN_RETURN_IF_ERROR(AccumulateInformation(*problem.problem(), out));
  if (!out->cholesky.Factorize().ok()) {
    return Status::FailedPrecondition(
        "covariances: the problem is rank deficient (a direction no factor or gauge constrains, "
        "e.g. a rotation about too few position priors), so (J^T J)^-1 does not exist");
  }
  return Status::Ok();
}

// The vertex indices of `ids` (empty: every pose vertex a factor uses) and their pose kinds
// (by vertex index).
Status ResolveVertices(const PoseGraph& graph, internal::GraphProblem& problem,
                       const std::vector<VertexId>& ids, std::vector<int>* indices,
                       std::vector<VertexKind>* kinds) {
  ceres::Problem& ceres_problem = *problem.problem();
  kinds->assign(graph.vertices().size(), VertexKind::kSE2);
  if (ids.empty()) {
    for (size_t i = 0; i < graph.vertices().size(); ++i) {
      if (ceres_problem.HasParameterBlock(problem.Block(static_cast<int>(i))) &&
          PoseKindOfTag(graph.vertices()[i].tag, &(*kinds)[i])) {
        indices->push_back(static_cast<int>(i));
      }
    }
    return Status::Ok();
  }
  for (VertexId id : ids) {
    const int index = graph.VertexIndex(id);
    if (index < 0) return Status::InvalidArgument("covariances: no vertex " + std::to_string(id));
    CAIRN_RETURN_IF_ERROR(PoseKindOf(graph.vertices()[index], "covariance", &(*kinds)[index]));
    if (!ceres_problem.HasParameterBlock(problem.Block(index))) {
      return Status::InvalidArgument("covariances: vertex " + std::to_string(id) +
                                     " is in no factor");
    }
    indices->push_back(index);
  }
  return Status::Ok();
}

int PerturbationSize(VertexKind kind) { return kind == VertexKind::kSE2 ? 3 : 6; }

// Maps a tangent-space block of poses of kinds a (rows) and b (columns) to world-frame
// perturbation coordinates (covariance.h). A pose whose rotation is held has only position
// tangent rows, which are the world-frame translation.
Eigen::MatrixXd ToWorldCoordinates(VertexKind a, VertexKind b, const Eigen::MatrixXd& tangent) {
  Eigen::MatrixXd world = Eigen::MatrixXd::Zero(PerturbationSize(a), PerturbationSize(b));
  const auto scale = [](VertexKind kind, Eigen::Index tangent_size) {
    return tangent_size == PerturbationSize(kind)
               ? TangentToWorldPerturbation(kind)
               : Eigen::MatrixXd(Eigen::MatrixXd::Identity(tangent_size, tangent_size));
  };
  world.topLeftCorner(tangent.rows(), tangent.cols()) =
      scale(a, tangent.rows()) * tangent * scale(b, tangent.cols());
  return world;
}

// The marginal block of pose vertex `index` (gauge: zero).
VertexCovariance MarginalOf(const PoseGraph& graph, const FactorizedInformation& information,
                            int index, VertexKind kind) {
  VertexCovariance entry;
  entry.id = graph.vertices()[index].id;
  entry.kind = kind;
  const int block = information.structure.block_of_vertex[index];
  entry.gauge = block < 0;
  const int size = PerturbationSize(kind);
  entry.covariance =
      entry.gauge ? Eigen::MatrixXd::Zero(size, size)
                  : ToWorldCoordinates(kind, kind, information.cholesky.InverseBlock(block, block));
  entry.covariance = (0.5 * (entry.covariance + entry.covariance.transpose())).eval();
  return entry;
}

// The joint block of pose vertices `first` and `second` (gauge rows and columns zero).
JointCovariance JointOf(const PoseGraph& graph, const FactorizedInformation& information,
                        const int index[2], const VertexKind kind[2]) {
  const int sizes[2] = {PerturbationSize(kind[0]), PerturbationSize(kind[1])};
  const int blocks[2] = {information.structure.block_of_vertex[index[0]],
                         information.structure.block_of_vertex[index[1]]};
  JointCovariance entry;
  entry.first = graph.vertices()[index[0]].id;
  entry.second = graph.vertices()[index[1]].id;
  entry.covariance = Eigen::MatrixXd::Zero(sizes[0] + sizes[1], sizes[0] + sizes[1]);
  for (int a = 0; a < 2; ++a) {
    if (blocks[a] < 0) continue;  // held by the gauge
    entry.covariance.block(a * sizes[0], a * sizes[0], sizes[a], sizes[a]) = ToWorldCoordinates(
        kind[a], kind[a], information.cholesky.InverseBlock(blocks[a], blocks[a]));
  }
  if (blocks[0] >= 0 && blocks[1] >= 0) {
    const Eigen::MatrixXd cross = ToWorldCoordinates(
        kind[0], kind[1], information.cholesky.InverseBlock(blocks[0], blocks[1]));
    entry.covariance.block(0, sizes[0], sizes[0], sizes[1]) = cross;
    entry.covariance.block(sizes[0], 0, sizes[1], sizes[0]) = cross.transpose();
  }
  entry.covariance = (0.5 * (entry.covariance + entry.covariance.transpose())).eval();
  return entry;
}

}  // namespace

Status ComputeMarginalCovariances(const PoseGraph& graph, const std::vector<VertexId>& ids,
                                  std::vector<VertexCovariance>* out) {
  return ComputeMarginalCovariances(graph, ids, CovarianceOptions(), out, nullptr);
}

Status ComputeMarginalCovariances(const PoseGraph& graph, const std::vector<VertexId>& ids,
                                  const CovarianceOptions& options,
                                  std::vector<VertexCovariance>* out, CovarianceReport* report) {
  std::vector<JointCovariance> none;
  return ComputeCovariances(graph, ids, {}, options, out, &none, report);
}

Status ComputeJointCovariances(const PoseGraph& graph,
                               const std::vector<std::pair<VertexId, VertexId>>& pairs,
                               std::vector<JointCovariance>* out) {
  if (pairs.empty()) {
    out->clear();
    return Status::Ok();
  }
  // Marginals of the pairs' own vertices only (an empty id list would mean every vertex).
  std::vector<VertexId> ids = {pairs.front().first};
  std::vector<VertexCovariance> marginals;
  return ComputeCovariances(graph, ids, pairs, CovarianceOptions(), &marginals, out, nullptr);
}

Status ComputeCovariances(const PoseGraph& graph, const std::vector<VertexId>& ids,
                          const std::vector<std::pair<VertexId, VertexId>>& pairs,
                          const CovarianceOptions& options,
                          std::vector<VertexCovariance>* marginals,
                          std::vector<JointCovariance>* joint, CovarianceReport* report) {
  const auto start = std::chrono::steady_clock::now();
  if (graph.factors().empty())
    return Status::FailedPrecondition("covariances: the graph has no factors");
  internal::GraphProblem problem(graph);
  OptimizerSummary gauge;
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/true, &gauge));
  std::vector<int> indices;
  std::vector<VertexKind> kinds;
  CAIRN_RETURN_IF_ERROR(ResolveVertices(graph, problem, ids, &indices, &kinds));
  std::vector<VertexId> pair_ids;
  for (const auto& pair : pairs) {
    pair_ids.push_back(pair.first);
    pair_ids.push_back(pair.second);
  }
  std::vector<int> pair_indices;
  std::vector<VertexKind> pair_kinds;
  if (!pair_ids.empty())
    CAIRN_RETURN_IF_ERROR(ResolveVertices(graph, problem, pair_ids, &pair_indices, &pair_kinds));

  FactorizedInformation information;
  if (options.progress) options.progress("factorizing J^T J", 0.0);
  CAIRN_RETURN_IF_ERROR(FactorizeInformation(problem, &information));
  const double factorization_seconds = SecondsSince(start);
  if (options.progress) options.progress("selected inverse", 0.5);
  information.cholesky.ComputeSelectedInverse();

  std::vector<VertexCovariance> marginal_result;
  for (int index : indices)
    marginal_result.push_back(MarginalOf(graph, information, index, kinds[index]));
  std::vector<JointCovariance> joint_result;
  for (size_t p = 0; p < pairs.size(); ++p) {
    const int index[2] = {pair_indices[2 * p], pair_indices[2 * p + 1]};
    const VertexKind kind[2] = {pair_kinds[index[0]], pair_kinds[index[1]]};
    joint_result.push_back(JointOf(graph, information, index, kind));
  }
  if (options.progress) options.progress("done", 1.0);
  if (report != nullptr) {
    report->seconds = SecondsSince(start);
    report->factorization_seconds = factorization_seconds;
    report->ordering = information.cholesky.order().method;
    report->factor_entries = information.cholesky.FactorEntries();
  }
  *marginals = std::move(marginal_result);
  *joint = std::move(joint_result);
  return Status::Ok();
}

Status MahalanobisSquared(const VertexCovariance& covariance, const Eigen::VectorXd& error,
                          double* distance) {
  const Eigen::Index size = covariance.covariance.rows();
  if (error.size() != size) {
    return Status::InvalidArgument("Mahalanobis distance: error of size " +
                                   std::to_string(error.size()) + " for a " + std::to_string(size) +
                                   " x " + std::to_string(size) + " covariance");
  }
  if (!error.allFinite() || !covariance.covariance.allFinite()) {
    return Status::InvalidArgument("Mahalanobis distance: non-finite value");
  }
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < size; ++i) {
    if (covariance.covariance(i, i) > 0.0) free.push_back(i);
  }
  Eigen::MatrixXd sub(free.size(), free.size());
  Eigen::VectorXd sub_error(free.size());
  for (size_t i = 0; i < free.size(); ++i) {
    sub_error[i] = error[free[i]];
    for (size_t j = 0; j < free.size(); ++j) sub(i, j) = covariance.covariance(free[i], free[j]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(sub);
  if (llt.info() != Eigen::Success)
    return Status::InvalidArgument("Mahalanobis distance: covariance not positive definite");
  *distance = free.empty() ? 0.0 : sub_error.dot(llt.solve(sub_error));
  return Status::Ok();
}

namespace {

// r^T (I + sign J C J^T)^-1 r over each group's stacked whitened residuals r and Jacobians J,
// C = (J^T J)^-1 of `graph`: sign +1 for factors not in it (ComputeFactorGateDistances), -1
// for its own (ComputeLeaveOutDistances). Infinite where the matrix is not positive definite.
Status GroupDistances(const PoseGraph& graph, const std::vector<std::vector<Factor>>& groups,
                      double sign, const char* who, std::vector<double>* distances) {
  if (graph.factors().empty())
    return Status::FailedPrecondition("covariances: the graph has no factors");
  // Without robust kernels: chi2 statistics, and the groups' own rows are unweighted too.
  internal::GraphProblem problem(graph);
  OptimizerSummary gauge;
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/false, &gauge));
  ceres::Problem& ceres_problem = *problem.problem();
  std::vector<std::vector<std::unique_ptr<ceres::CostFunction>>> costs(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    for (const Factor& factor : groups[g]) {
      const FactorType* type = graph.registry().Find(factor.tag);
      if (type == nullptr)
        return Status::InvalidArgument(std::string(who) + ": unknown factor tag " + factor.tag);
      for (VertexId id : factor.vertices) {
        const int index = graph.VertexIndex(id);
        if (index < 0 || !ceres_problem.HasParameterBlock(problem.Block(index))) {
          return Status::InvalidArgument(std::string(who) + ": vertex " + std::to_string(id) +
                                         (index < 0 ? " does not exist" : " is in no factor"));
        }
      }
      costs[g].push_back(type->make_cost(factor));
      if (costs[g].back() == nullptr)
        return Status::Internal(factor.tag + ": make_cost returned no cost function");
    }
  }
  FactorizedInformation information;
  CAIRN_RETURN_IF_ERROR(FactorizeInformation(problem, &information));
  std::vector<double> result;
  for (size_t g = 0; g < groups.size(); ++g) {
    std::vector<internal::FactorLinearization> linearizations(groups[g].size());
    std::vector<std::vector<int>> blocks(groups[g].size());
    std::vector<std::vector<int>> sizes(groups[g].size());
    Eigen::Index rows = 0;
    for (size_t f = 0; f < groups[g].size(); ++f) {
      internal::FactorVertices vertices;
      for (VertexId id : groups[g][f].vertices) {
        const int index = graph.VertexIndex(id);
        double* values = problem.Block(index);
        const int block = information.structure.block_of_vertex[index];
        vertices.values.push_back(values);
        vertices.manifolds.push_back(ceres_problem.GetManifold(values));
        vertices.tangent_sizes.push_back(block < 0 ? 0
                                                   : information.structure.tangent_sizes[block]);
        blocks[f].push_back(block);
      }
      sizes[f] = vertices.tangent_sizes;
      CAIRN_RETURN_IF_ERROR(
          internal::LinearizeFactor(*costs[g][f], nullptr, vertices, &linearizations[f]));
      rows += linearizations[f].residual.size();
    }
    // J C J^T = (L^-1 P J^T)^T (L^-1 P J^T): J^T's blocks are the free vertices' columns, each
    // factor's in its own rows of the stack.
    std::vector<std::pair<int, Eigen::MatrixXd>> rhs;
    Eigen::VectorXd r(rows);
    for (size_t f = 0, row = 0; f < groups[g].size();
         row += linearizations[f].residual.size(), ++f) {
      const internal::FactorLinearization& linearization = linearizations[f];
      r.segment(row, linearization.residual.size()) = linearization.residual;
      for (size_t v = 0, column = 0; v < blocks[f].size(); column += sizes[f][v], ++v) {
        if (blocks[f][v] < 0) continue;
        Eigen::MatrixXd block = Eigen::MatrixXd::Zero(sizes[f][v], rows);
        block.middleCols(row, linearization.residual.size()) =
            linearization.jacobian.middleCols(column, sizes[f][v]).transpose();
        rhs.emplace_back(blocks[f][v], std::move(block));
      }
    }
    Eigen::MatrixXd covariance = Eigen::MatrixXd::Identity(rows, rows);
    if (!rhs.empty()) covariance += sign * information.cholesky.ForwardSolveGram(rhs);
    const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
    const double distance = llt.info() == Eigen::Success ? r.dot(llt.solve(r)) : INFINITY;
    result.push_back(std::isfinite(distance) && distance >= 0.0 ? distance : INFINITY);
  }
  *distances = std::move(result);
  return Status::Ok();
}

}  // namespace

Status ComputeFactorGateDistances(const PoseGraph& graph, const std::vector<Factor>& candidates,
                                  std::vector<double>* distances) {
  std::vector<std::vector<Factor>> groups;
  for (const Factor& candidate : candidates) groups.push_back({candidate});
  return GroupDistances(graph, groups, 1.0, "factor gate", distances);
}

Status ComputeLeaveOutDistances(const PoseGraph& graph,
                                const std::vector<std::vector<size_t>>& groups,
                                std::vector<double>* distances) {
  std::vector<std::vector<Factor>> factors(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    for (size_t f : groups[g]) {
      if (f >= graph.factors().size()) {
        return Status::InvalidArgument("leave-out distance: no factor " + std::to_string(f));
      }
      factors[g].push_back(graph.factors()[f]);
    }
  }
  return GroupDistances(graph, factors, -1.0, "leave-out distance", distances);
}

}  // namespace cairn
