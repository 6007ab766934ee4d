#include "cairn/analysis/anchor_selection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/core/enum_names.h"
#include "cairn/core/information.h"
#include "cairn/solvers/block_sparse_cholesky.h"
#include "cairn/solvers/dynamic_cholesky.h"
#include "cairn/solvers/sparse_cholesky.h"

namespace cairn {
namespace {

// The built-in prior tags (factors/pose_prior.h, factors/position_prior.h; core does not
// depend on factors).
constexpr char kPosePriorSE2Tag[] = "EDGE_PRIOR_SE2";
constexpr char kPosePriorSE3Tag[] = "EDGE_SE3_PRIOR";
constexpr char kPositionPriorSE2Tag[] = "EDGE_PRIOR_SE2_XY";
constexpr char kPositionPriorSE3Tag[] = "EDGE_SE3_XYZ_PRIOR";

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One part (translation or rotation) of the objective with anchors S picked so far: M_S =
// L + a sum_S e_s e_s^T, the diagonal of M_S^-1 (every candidate's gain d log(1 + a (M_S^-1)_ii)
// at once), and M_S factorized. The diagonal starts as L^-1's from the selected inverse of L's
// factor (Takahashi); a pick s moves it by Sherman-Morrison, M_{S+s}^-1 = M_S^-1 - a c c^T /
// (1 + a c_s) with c = M_S^-1 e_s (one solve), and the factor by a rank-1 update. A pick costs
// one solve and O(n), the selection O(k (nnz(L) + n)) after two factorizations.
struct Part {
  ReducedLaplacian laplacian;
  internal::BlockSparseCholesky inverse;  // L's factor and selected inverse, for the diagonal
  internal::DynamicCholesky factor;       // M_S in `inverse`'s elimination order
  std::vector<int> position;              // row -> position in that order
  Eigen::VectorXd diagonal;               // (M_S^-1)_rr per row
  double weight = 1.0;                    // a
  int dim = 1;                            // d

  double Gain(int v) const {
    const int row = laplacian.row_of[v];
    return row < 0 ? 0.0 : dim * std::log1p(weight * std::max(diagonal(row), 0.0));
  }
  Status Pick(int v) {
    const int row = laplacian.row_of[v];
    if (row < 0) return Status::Ok();
    const int n = static_cast<int>(diagonal.size());
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(n, 1), c;
    unit(position[row], 0) = 1.0;
    CAIRN_RETURN_IF_ERROR(factor.Solve(unit, &c));
    const double scale = weight / (1.0 + weight * c(position[row], 0));
    for (int r = 0; r < n; ++r) diagonal(r) -= scale * c(position[r], 0) * c(position[r], 0);
    internal::SparseColumns column;
    column.Add(position[row], std::sqrt(weight));
    column.EndColumn();
    return factor.Modify(/*add=*/true, column);
  }
};

Status BuildPart(const GraphStructure& s, LaplacianPart which, double weight, Part* part) {
  CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(s, which, &part->laplacian));
  const Eigen::SparseMatrix<double>& l = part->laplacian.matrix;
  const int n = static_cast<int>(l.rows());
  std::vector<std::vector<int>> adjacency(n);
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it) {
      if (it.row() != j) adjacency[j].push_back(static_cast<int>(it.row()));
    }
  }
  CAIRN_RETURN_IF_ERROR(part->inverse.Analyze(std::vector<int>(n, 1), adjacency));
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it) {
      if (it.row() < j) continue;  // each pair once: AddBlock adds the transpose too
      const Eigen::Matrix<double, 1, 1> value(it.value());
      CAIRN_RETURN_IF_ERROR(part->inverse.AddBlock(static_cast<int>(it.row()), j, value));
    }
  }
  CAIRN_RETURN_IF_ERROR(part->inverse.Factorize());
  part->inverse.ComputeSelectedInverse();
  part->diagonal.resize(n);
  for (int r = 0; r < n; ++r) part->diagonal(r) = part->inverse.InverseBlock(r, r)(0, 0);
  // The same matrix in elimination order for DynamicCholesky: upper triangle, sorted columns.
  const std::vector<int>& order = part->inverse.order().order;
  part->position.assign(n, 0);
  for (int k = 0; k < n; ++k) part->position[order[k]] = k;
  internal::SparseColumns upper;
  for (int k = 0; k < n; ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, order[k]); it; ++it) {
      const int p = part->position[it.row()];
      if (p <= k) upper.Add(p, it.value());
    }
    upper.EndColumn();
  }
  upper.Finish();
  CAIRN_RETURN_IF_ERROR(part->factor.Factorize(n, upper));
  part->weight = weight;
  part->dim = which == LaplacianPart::kTranslation ? s.translation_dim : s.rotation_dim;
  return Status::Ok();
}

// d log det(L + a sum_S e e^T) by factorizing.
Status PartObjective(const ReducedLaplacian& laplacian, double weight, int dim,
                     const std::vector<int>& anchors, double* value) {
  Eigen::SparseMatrix<double> m = laplacian.matrix;
  for (int v : anchors) {
    const int row = laplacian.row_of[v];
    if (row >= 0) m.coeffRef(row, row) += weight;
  }
  internal::SparseCholesky cholesky;
  CAIRN_RETURN_IF_ERROR(cholesky.Factorize(m));
  *value = dim * cholesky.LogDeterminant();
  return Status::Ok();
}

std::vector<int> Candidates(const GraphStructure& s) {
  std::vector<int> out;
  for (int i = 0; i < s.vertex_count(); ++i) {
    if (!s.translation_removed[i]) out.push_back(i);
  }
  return out;
}

Status CheckRequest(const GraphStructure& s, const AnchorOptions& options,
                    std::vector<int>* candidates) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  CAIRN_RETURN_IF_ERROR(ValidateGraphStructure(s));
  *candidates = Candidates(s);
  if (options.count > static_cast<int>(candidates->size())) {
    return Status::InvalidArgument("cannot choose " + std::to_string(options.count) +
                                   " anchors: the graph has " + std::to_string(s.vertex_count()) +
                                   " vertices, " + std::to_string(candidates->size()) +
                                   " of them can be anchored (FIX'd and gauge vertices cannot)");
  }
  return Status::Ok();
}

struct Objective {
  const GraphStructure& s;
  const AnchorOptions& options;
  ReducedLaplacian translation, rotation;
  long long factorizations = 0;
  Status Init() {
    CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(s, LaplacianPart::kTranslation, &translation));
    return BuildReducedLaplacian(s, LaplacianPart::kRotation, &rotation);
  }
  Status Value(const std::vector<int>& anchors, double* value) {
    double t = 0.0, r = 0.0;
    CAIRN_RETURN_IF_ERROR(
        PartObjective(translation, options.translation_weight, s.translation_dim, anchors, &t));
    CAIRN_RETURN_IF_ERROR(
        PartObjective(rotation, options.rotation_weight, s.rotation_dim, anchors, &r));
    factorizations += 2;
    *value = t + r;
    return Status::Ok();
  }
};

Status Greedy(const GraphStructure& s, const AnchorOptions& options,
              const std::vector<int>& candidates, std::chrono::steady_clock::time_point start,
              AnchorSelection* out) {
  Part parts[2];
  CAIRN_RETURN_IF_ERROR(
      BuildPart(s, LaplacianPart::kTranslation, options.translation_weight, &parts[0]));
  CAIRN_RETURN_IF_ERROR(BuildPart(s, LaplacianPart::kRotation, options.rotation_weight, &parts[1]));
  out->factorizations = 4;  // per part: the selected inverse's and the updated one
  out->initial_objective = parts[0].dim * parts[0].inverse.LogDeterminant() +
                           parts[1].dim * parts[1].inverse.LogDeterminant();
  std::vector<bool> taken(s.vertex_count(), false);
  double objective = out->initial_objective;
  for (int picks = 0; picks < options.count; ++picks) {
    // The largest gain, the lowest index among equal ones.
    double best = -1.0;
    int best_vertex = -1;
    for (int v : candidates) {
      if (taken[v]) continue;
      const double gain = parts[0].Gain(v) + parts[1].Gain(v);
      ++out->gain_evaluations;
      if (gain > best) {
        best = gain;
        best_vertex = v;
      }
    }
    for (Part& part : parts) CAIRN_RETURN_IF_ERROR(part.Pick(best_vertex));
    taken[best_vertex] = true;
    objective += best;
    out->picks.push_back({s.ids[best_vertex], best_vertex, objective, Seconds(start)});
  }
  return Status::Ok();
}

Status GreedyRefactorize(const GraphStructure& s, const AnchorOptions& options,
                         const std::vector<int>& candidates,
                         std::chrono::steady_clock::time_point start, AnchorSelection* out) {
  Objective objective{s, options, {}, {}, 0};
  CAIRN_RETURN_IF_ERROR(objective.Init());
  std::vector<int> chosen;
  CAIRN_RETURN_IF_ERROR(objective.Value(chosen, &out->initial_objective));
  std::vector<bool> taken(s.vertex_count(), false);
  for (int picks = 0; picks < options.count; ++picks) {
    double best = -std::numeric_limits<double>::infinity();
    int best_vertex = -1;
    for (int v : candidates) {
      if (taken[v]) continue;
      chosen.push_back(v);
      double value = 0.0;
      CAIRN_RETURN_IF_ERROR(objective.Value(chosen, &value));
      chosen.pop_back();
      ++out->gain_evaluations;
      if (value > best) {
        best = value;
        best_vertex = v;
      }
    }
    chosen.push_back(best_vertex);
    taken[best_vertex] = true;
    out->picks.push_back({s.ids[best_vertex], best_vertex, best, Seconds(start)});
    if (options.max_seconds > 0.0 && Seconds(start) > options.max_seconds) break;
  }
  out->factorizations = objective.factorizations;
  return Status::Ok();
}

Status Exhaustive(const GraphStructure& s, const AnchorOptions& options,
                  const std::vector<int>& candidates, AnchorSelection* out) {
  const int n = static_cast<int>(candidates.size());
  const int k = options.count;
  double subsets = 1.0;
  for (int i = 0; i < k; ++i) subsets = subsets * (n - i) / (i + 1);
  if (subsets > 2e5) {
    return Status::InvalidArgument("exhaustive anchor search over C(" + std::to_string(n) + ", " +
                                   std::to_string(k) +
                                   ") = " + std::to_string(static_cast<long long>(subsets)) +
                                   " subsets is too large (at most 200000)");
  }
  Objective objective{s, options, {}, {}, 0};
  CAIRN_RETURN_IF_ERROR(objective.Init());
  CAIRN_RETURN_IF_ERROR(objective.Value({}, &out->initial_objective));
  std::vector<int> pick(k);
  for (int i = 0; i < k; ++i) pick[i] = i;
  double best = -std::numeric_limits<double>::infinity();
  std::vector<int> best_set;
  std::vector<int> set(k);
  while (true) {
    for (int i = 0; i < k; ++i) set[i] = candidates[pick[i]];
    double value = 0.0;
    CAIRN_RETURN_IF_ERROR(objective.Value(set, &value));
    ++out->gain_evaluations;
    if (value > best) {
      best = value;
      best_set = set;
    }
    int i = k - 1;
    while (i >= 0 && pick[i] == n - k + i) --i;
    if (i < 0) break;
    ++pick[i];
    for (int j = i + 1; j < k; ++j) pick[j] = pick[j - 1] + 1;
  }
  for (int v : best_set) out->picks.push_back({s.ids[v], v, best, 0.0});
  out->factorizations = objective.factorizations;
  return Status::Ok();
}

}  // namespace

Status AnchorOptions::Validate() const {
  if (!(max_seconds >= 0.0)) return Status::InvalidArgument("max_seconds must be >= 0");
  if (count < 1)
    return Status::InvalidArgument("anchor count must be >= 1, got " + std::to_string(count));
  // Bounded like information entries (kMaxInformationEntry): the objective's log1p of weight
  // times a variance then stays finite.
  if (!(translation_weight > 0.0 && translation_weight <= kMaxInformationEntry &&
        rotation_weight > 0.0 && rotation_weight <= kMaxInformationEntry)) {
    return Status::InvalidArgument("anchor weights must be positive and at most 1e100");
  }
  return Status::Ok();
}

constexpr internal::EnumName<AnchorMethod> kAnchorMethodNames[] = {
    {AnchorMethod::kGreedy, "greedy"},
    {AnchorMethod::kGreedyRefactorize, "greedy_refactorize"},
    {AnchorMethod::kExhaustive, "exhaustive"}};

const char* AnchorMethodName(AnchorMethod method) {
  return internal::EnumNameOf(method, kAnchorMethodNames);
}

Status SelectAnchors(const GraphStructure& structure, const AnchorOptions& options,
                     AnchorMethod method, AnchorSelection* selection) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> candidates;
  CAIRN_RETURN_IF_ERROR(CheckRequest(structure, options, &candidates));
  AnchorSelection out;
  switch (method) {
    case AnchorMethod::kGreedy:
      CAIRN_RETURN_IF_ERROR(Greedy(structure, options, candidates, start, &out));
      break;
    case AnchorMethod::kGreedyRefactorize:
      CAIRN_RETURN_IF_ERROR(GreedyRefactorize(structure, options, candidates, start, &out));
      break;
    case AnchorMethod::kExhaustive:
      CAIRN_RETURN_IF_ERROR(Exhaustive(structure, options, candidates, &out));
      break;
  }
  out.seconds = Seconds(start);
  *selection = std::move(out);
  return Status::Ok();
}

Status AnchorObjective(const GraphStructure& structure, const AnchorOptions& options,
                       const std::vector<int>& anchors, double* objective) {
  CAIRN_RETURN_IF_ERROR(ValidateGraphStructure(structure));
  CAIRN_RETURN_IF_ERROR(options.Validate());
  for (int v : anchors) {
    if (v < 0 || v >= structure.vertex_count())
      return Status::InvalidArgument("anchor index out of range");
  }
  Objective value{structure, options, {}, {}, 0};
  CAIRN_RETURN_IF_ERROR(value.Init());
  return value.Value(anchors, objective);
}

Status MakeAnchorPrior(const PoseGraph& graph, VertexId id, AnchorPriorKind kind,
                       const double* measurement, double translation_weight, double rotation_weight,
                       Factor* factor) {
  const Vertex* vertex = graph.FindVertex(id);
  if (vertex == nullptr)
    return Status::NotFound("anchor vertex " + std::to_string(id) + " is not in the graph");
  if (!(std::isfinite(translation_weight) && translation_weight > 0.0 &&
        std::isfinite(rotation_weight) && rotation_weight > 0.0)) {
    return Status::InvalidArgument("anchor prior weights must be finite and positive");
  }
  VertexKind vertex_kind;
  CAIRN_RETURN_IF_ERROR(PoseKindOf(*vertex, "an anchor prior", &vertex_kind));
  const bool se2 = vertex_kind == VertexKind::kSE2;
  Factor f;
  f.vertices = {id};
  if (kind == AnchorPriorKind::kPosition) {
    f.tag = se2 ? kPositionPriorSE2Tag : kPositionPriorSE3Tag;
    const int d = se2 ? 2 : 3;
    f.measurement.assign(measurement, measurement + d);
    f.information = Eigen::MatrixXd::Identity(d, d) * translation_weight;
  } else {
    f.tag = se2 ? kPosePriorSE2Tag : kPosePriorSE3Tag;
    const int dt = se2 ? 2 : 3, dr = se2 ? 1 : 3;
    f.measurement.assign(measurement, measurement + AmbientSize(vertex_kind));
    f.information = Eigen::MatrixXd::Identity(dt + dr, dt + dr);
    f.information.topLeftCorner(dt, dt) *= translation_weight;
    f.information.bottomRightCorner(dr, dr) *= rotation_weight;
  }
  if (graph.registry().Find(f.tag) == nullptr) {
    return Status::NotFound(f.tag + std::string(" is not registered (RegisterBuiltinFactors)"));
  }
  *factor = std::move(f);
  return Status::Ok();
}

}  // namespace cairn
