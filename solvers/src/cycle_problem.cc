#include "cycle_problem.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "cairn/core/pose.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {
namespace internal {

Ambient Between(VertexKind kind, const double* x, const double* y) {
  Ambient out{};
  if (kind == VertexKind::kSE2) {
    SE2::FromArray(x).Between(SE2::FromArray(y)).ToArray(out.data());
  } else {
    SE3::FromArray(x).Between(SE3::FromArray(y)).ToArray(out.data());
  }
  return out;
}
Ambient Compose(VertexKind kind, const double* x, const double* y, bool invert_y) {
  Ambient out{};
  if (kind == VertexKind::kSE2) {
    const SE2 b = SE2::FromArray(y);
    (SE2::FromArray(x) * (invert_y ? b.Inverse() : b)).ToArray(out.data());
  } else {
    const SE3 b = SE3::FromArray(y);
    (SE3::FromArray(x) * (invert_y ? b.Inverse() : b)).ToArray(out.data());
  }
  return out;
}

Status CheckCycleGraph(const PoseGraph& graph, VertexKind* kind) {
  if (graph.vertices().empty())
    return Status::InvalidArgument("cycle-space solver: the graph is empty");
  CAIRN_RETURN_IF_ERROR(CheckPoseVertices(graph, "the cycle-space solver"));
  bool have_kind = false;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    const std::string where =
        "cycle-space solver: factor " + std::to_string(f) + " (" + factor.tag + ")";
    if (factor.tag != kRelativePoseSE2Tag && factor.tag != kRelativePoseSE3Tag) {
      return Status::FailedPrecondition(where +
                                        ": only the relative-pose factors EDGE_SE2 / EDGE_SE3:QUAT "
                                        "have a relative-pose variable and "
                                        "a loop equation; absolute priors and custom factors need "
                                        "the vertex-space solver (lm|gn|dogleg)");
    }
    if (factor.robust.type != RobustKernel::Type::kNone) {
      return Status::FailedPrecondition(
          where + " has a robust kernel; the cycle-space solver minimizes plain chi2");
    }
    const VertexKind this_kind =
        factor.tag == kRelativePoseSE2Tag ? VertexKind::kSE2 : VertexKind::kSE3;
    if (have_kind && this_kind != *kind) {
      return Status::FailedPrecondition("cycle-space solver: the graph mixes SE2 and SE3 factors");
    }
    *kind = this_kind;
    have_kind = true;
  }
  if (!have_kind) (void)PoseKindOfTag(graph.vertices().front().tag, kind);
  return Status::Ok();
}

namespace {

// Path equations: the given ones, then FIX'd vertices that are not their component's root.
std::vector<PathEquation> WithFixedVertexPaths(const PoseGraph& graph, const CycleBasis& basis,
                                               VertexKind kind,
                                               const std::vector<PathEquation>& given) {
  const std::vector<Vertex>& vertices = graph.vertices();
  std::vector<PathEquation> paths = given;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const int c = basis.component[i];
    if (!vertices[i].fixed || c < 0 || basis.roots[c] == static_cast<int>(i)) continue;
    PathEquation fixed;
    fixed.from = vertices[basis.roots[c]].id;
    fixed.to = vertices[i].id;
    fixed.reference =
        Between(kind, vertices[basis.roots[c]].estimate.data(), vertices[i].estimate.data());
    paths.push_back(fixed);
  }
  return paths;
}

// The constraint of `path` between vertex indices `from` and `to` (`where` names it in errors):
// the tree path joining them and its reference, the quaternion normalized.
Status PathConstraint(const PoseGraph& graph, const CycleBasis& basis, VertexKind kind,
                      const PathEquation& path, int from, int to, const std::string& where,
                      CycleConstraint* constraint) {
  const std::vector<Vertex>& vertices = graph.vertices();
  if (!IsPoseOfKind(vertices[from], kind) || !IsPoseOfKind(vertices[to], kind)) {
    return Status::InvalidArgument(where + ": vertex kind is not the graph's");
  }
  if (!basis.TreePath(from, to, &constraint->steps)) {
    return Status::InvalidArgument(where +
                                   ": the vertices are not connected by relative-pose factors");
  }
  constraint->reference = path.reference;
  for (int i = 0; i < AmbientSize(kind); ++i) {
    if (!std::isfinite(path.reference[i]))
      return Status::InvalidArgument(where + ": reference is not finite");
  }
  if (kind == VertexKind::kSE3) {
    Eigen::Map<Eigen::Vector4d> q(constraint->reference.data() + 3);
    const double norm = q.norm();
    if (!(norm > 1e-12)) return Status::InvalidArgument(where + ": reference quaternion is zero");
    q /= norm;
  }
  return Status::Ok();
}

}  // namespace

Status BuildCycleConstraints(const PoseGraph& graph, const CycleBasis& basis, VertexKind kind,
                             const std::vector<PathEquation>& given,
                             std::vector<CycleConstraint>* constraints, int* path_equations) {
  for (const std::vector<CycleStep>& loop : basis.loops) {
    CycleConstraint constraint;
    constraint.steps = loop;
    if (kind == VertexKind::kSE3) constraint.reference[6] = 1.0;  // identity (SE2: all zero)
    constraints->push_back(std::move(constraint));
  }
  const std::vector<PathEquation> paths = WithFixedVertexPaths(graph, basis, kind, given);
  // Path equations joining vertices already joined by other path equations (a cycle of them,
  // e.g. a duplicate, or one between two FIX'd vertices) are implied or contradictory, and make
  // C H^-1 C^T singular: refused. Union-find over their end vertices.
  std::vector<int> joined(graph.vertices().size());
  for (size_t i = 0; i < joined.size(); ++i) joined[i] = static_cast<int>(i);
  auto find = [&joined](int i) {
    while (joined[i] != i) i = joined[i] = joined[joined[i]];
    return i;
  };
  for (size_t p = 0; p < paths.size(); ++p) {
    const PathEquation& path = paths[p];
    const std::string where = "path equation " + std::to_string(p) + " (" +
                              std::to_string(path.from) + " -> " + std::to_string(path.to) + ")";
    const int from = graph.VertexIndex(path.from), to = graph.VertexIndex(path.to);
    if (from < 0 || to < 0) return Status::InvalidArgument(where + ": no such vertex");
    if (from == to) return Status::InvalidArgument(where + ": joins a vertex to itself");
    if (find(from) == find(to)) {
      return Status::InvalidArgument(
          where +
          ": its vertices are already joined by other path equations (given "
          "ones or FIX'd vertices): implied or contradictory");
    }
    joined[find(from)] = find(to);
    CycleConstraint constraint;
    CAIRN_RETURN_IF_ERROR(PathConstraint(graph, basis, kind, path, from, to, where, &constraint));
    constraints->push_back(std::move(constraint));
  }
  *path_equations = static_cast<int>(paths.size());
  return Status::Ok();
}

Status CycleProblem::Build(const std::vector<CycleConstraint>& constraints,
                           CycleSolverOptions::Start start) {
  const std::vector<Factor>& factors = graph_.factors();
  const int e = static_cast<int>(factors.size());
  values_.assign(static_cast<size_t>(e) * ambient_, 0.0);
  priors_.resize(e);
  for (int k = 0; k < e; ++k) {
    const Factor& factor = factors[k];
    if (start == CycleSolverOptions::Start::kMeasurements) {
      std::copy(factor.measurement.begin(), factor.measurement.end(), Y(k));
    } else {
      const Ambient y = Between(kind_, graph_.FindVertex(factor.vertices[0])->estimate.data(),
                                graph_.FindVertex(factor.vertices[1])->estimate.data());
      std::copy(y.begin(), y.begin() + ambient_, Y(k));
    }
    priors_[k] = graph_.registry().Find(factor.tag)->make_cost(factor);
  }
  identity_.assign(ambient_, 0.0);
  if (kind_ == VertexKind::kSE3) identity_[6] = 1.0;
  const FactorType* loop_type =
      graph_.registry().Find(kind_ == VertexKind::kSE2 ? kLoopCycleSE2Tag : kLoopCycleSE3Tag);
  if (loop_type == nullptr) {
    return Status::FailedPrecondition(
        "the graph's registry has no loop-cycle factor (RegisterBuiltinFactors)");
  }
  for (const CycleConstraint& constraint : constraints) {
    Factor loop;
    loop.tag = loop_type->tag;
    for (const CycleStep& step : constraint.steps)
      loop.vertices.push_back(step.forward ? step.factor : -(step.factor + 1));
    loop.measurement.assign(constraint.reference.begin(), constraint.reference.begin() + ambient_);
    std::unique_ptr<ceres::CostFunction> cost = loop_type->make_cost(loop);
    auto* cycle = dynamic_cast<LoopCycleCost*>(cost.get());
    if (cycle == nullptr)
      return Status::Internal(std::string(loop_type->tag) + " did not make a LoopCycleCost");
    cost.release();
    cycles_.emplace_back(cycle);
    steps_.push_back(constraint.steps);
  }
  return Status::Ok();
}

bool CycleProblem::EvaluatePrior(int k, double* residual, double* tangent_jacobian) {
  double ambient_jacobian[6 * 7];
  const double* parameters[2] = {identity_.data(), Y(k)};
  double* jacobians[2] = {nullptr, ambient_jacobian};
  if (!priors_[k]->Evaluate(parameters, residual,
                            tangent_jacobian != nullptr ? jacobians : nullptr))
    return false;
  if (tangent_jacobian == nullptr) return true;
  const ConstRowBlock a(ambient_jacobian, d_, ambient_);
  Eigen::Map<Eigen::MatrixXd> out(tangent_jacobian, d_, d_);
  if (kind_ == VertexKind::kSE2) {
    out = a;
  } else {
    Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
    se3_.PlusJacobian(Y(k), plus.data());
    out = a * plus;
  }
  return true;
}

void CycleProblem::EvaluateConstraint(int l, double* error, double* jacobians) {
  std::vector<const double*> blocks;
  blocks.reserve(steps_[l].size());
  for (const CycleStep& step : steps_[l]) blocks.push_back(Y(step.factor));
  cycles_[l]->EvaluateTangent(blocks.data(), error, jacobians);
}

bool CycleProblem::ConstraintErrors(Eigen::VectorXd* errors) {
  errors->resize(static_cast<Eigen::Index>(constraints()) * d_);
  for (int l = 0; l < constraints(); ++l)
    EvaluateConstraint(l, errors->data() + static_cast<Eigen::Index>(l) * d_, nullptr);
  return std::isfinite(errors->sum());
}

double CycleProblem::MaxConstraintError() {
  double worst = 0.0;
  Eigen::VectorXd error(d_);
  for (int l = 0; l < constraints(); ++l) {
    EvaluateConstraint(l, error.data(), nullptr);
    worst = std::max(worst, error.cwiseAbs().maxCoeff());
    if (!std::isfinite(error.sum())) return INFINITY;
  }
  return worst;
}

double CycleProblem::EdgeChi2() {
  double chi2 = 0.0;
  SmallVector r(d_);
  for (int k = 0; k < edges(); ++k) {
    if (!EvaluatePrior(k, r.data(), nullptr)) return INFINITY;
    chi2 += r.squaredNorm();
  }
  return chi2;
}

void CycleProblem::Plus(int k, const double* delta) {
  double out[kMaxVertexAmbientSize];
  if (kind_ == VertexKind::kSE2) {
    se2_.Plus(Y(k), delta, out);
  } else {
    se3_.Plus(Y(k), delta, out);
  }
  std::copy(out, out + ambient_, Y(k));
}

Status WriteRecoveredPoses(const CycleBasis& basis, VertexKind kind, const std::string& termination,
                           CycleProblem* problem, PoseGraph* graph) {
  const std::vector<Vertex>& vertices = graph->vertices();
  // Absolute poses along the forest: X_child = X_parent * Y (tree factor parent -> child) or
  // X_parent * Y^-1 (child -> parent). Roots keep theirs; FIX'd vertices are not written.
  std::vector<Ambient> pose(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) pose[i] = vertices[i].estimate;
  for (int index : basis.bfs_order) {
    const int parent = basis.parent_vertex[index];
    if (parent < 0) continue;
    pose[index] = Compose(kind, pose[parent].data(), problem->Y(basis.parent_factor[index]),
                          basis.up_is_forward[index]);
  }
  // Nothing is written unless every pose is finite (a failed solve can leave NaN edges).
  for (int index : basis.bfs_order) {
    for (int k = 0; k < AmbientSize(kind); ++k) {
      if (!std::isfinite(pose[index][k])) {
        return Status::Internal("cycle-space solver (" + termination + "): vertex " +
                                std::to_string(vertices[index].id) +
                                " recovered a non-finite pose; graph unchanged");
      }
    }
  }
  for (int index : basis.bfs_order) {
    if (vertices[index].fixed || basis.parent_vertex[index] < 0) continue;
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertices[index].id, pose[index].data()));
  }
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
