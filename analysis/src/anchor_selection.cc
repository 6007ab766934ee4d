#include "cairn/analysis/anchor_selection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include <Eigen/Cholesky>

#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/solvers/sparse_cholesky.h"

namespace cairn {
namespace {

using internal::SparseCholesky;

// The built-in prior tags (factors/pose_prior.h, factors/position_prior.h; core does not
// depend on factors).
constexpr char kPosePriorSE2Tag[] = "EDGE_PRIOR_SE2";
constexpr char kPosePriorSE3Tag[] = "EDGE_SE3_PRIOR";
constexpr char kPositionPriorSE2Tag[] = "EDGE_PRIOR_SE2_XY";
constexpr char kPositionPriorSE3Tag[] = "EDGE_SE3_XYZ_PRIOR";

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One part (translation or rotation) of the objective: reduced Laplacian, its factor, the
// half-solved anchor columns Y and the Woodbury core K = I + a Y^T Y.
struct Part {
  ReducedLaplacian laplacian;
  SparseCholesky cholesky;
  double weight = 1.0;  // a
  int dim = 1;          // d
  Eigen::MatrixXd y;    // size() x picks
  Eigen::MatrixXd k;    // picks x picks
  Eigen::LLT<Eigen::MatrixXd> k_llt;
  Eigen::VectorXd buffer;  // zero outside HalfSolve
  std::vector<int> pattern;

  // d log(1 + a e_i^T M_S^-1 e_i) for analysis vertex v; leaves x = L_c^-1 P e_row in `buffer`
  // (on `pattern`) for the caller to keep or clear.
  double Gain(int v, int picks) {
    const int row = laplacian.row_of[v];
    if (row < 0) return 0.0;
    cholesky.HalfSolve({{row, 1.0}}, &buffer, &pattern);
    double quadratic = 0.0;
    for (int j : pattern) quadratic += buffer(j) * buffer(j);
    if (picks > 0) {
      Eigen::VectorXd yx = Eigen::VectorXd::Zero(picks);
      for (int j : pattern) yx += buffer(j) * y.row(j).head(picks).transpose();
      quadratic -= weight * yx.dot(k_llt.solve(yx));
    }
    return dim * std::log1p(weight * std::max(quadratic, 0.0));
  }
  void Clear() {
    for (int j : pattern) buffer(j) = 0.0;
  }
  // Appends the last Gain's x as a new anchor column and updates K.
  void Append(int picks) {
    const int n = cholesky.size();
    if (y.cols() <= picks) y.conservativeResize(n, std::max(4, 2 * picks + 1));
    y.col(picks).setZero();
    for (int j : pattern) y(j, picks) = buffer(j);
    Clear();
    Eigen::MatrixXd grown = Eigen::MatrixXd::Identity(picks + 1, picks + 1);
    if (picks > 0) grown.topLeftCorner(picks, picks) = k;
    const Eigen::VectorXd cross = weight * y.leftCols(picks).transpose() * y.col(picks);
    grown.block(0, picks, picks, 1) = cross;
    grown.block(picks, 0, 1, picks) = cross.transpose();
    grown(picks, picks) = 1.0 + weight * y.col(picks).squaredNorm();
    k = grown;
    k_llt.compute(k);
  }
};

Status BuildPart(const GraphStructure& s, LaplacianPart which, double weight, Part* part) {
  CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(s, which, &part->laplacian));
  CAIRN_RETURN_IF_ERROR(part->cholesky.Factorize(part->laplacian.matrix));
  part->weight = weight;
  part->dim = which == LaplacianPart::kTranslation ? s.translation_dim : s.rotation_dim;
  part->buffer = Eigen::VectorXd::Zero(part->cholesky.size());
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

Status LazyGreedy(const GraphStructure& s, const AnchorOptions& options,
                  const std::vector<int>& candidates, std::chrono::steady_clock::time_point start,
                  AnchorSelection* out) {
  Part parts[2];
  CAIRN_RETURN_IF_ERROR(
      BuildPart(s, LaplacianPart::kTranslation, options.translation_weight, &parts[0]));
  CAIRN_RETURN_IF_ERROR(BuildPart(s, LaplacianPart::kRotation, options.rotation_weight, &parts[1]));
  out->factorizations = 2;
  out->initial_objective = parts[0].dim * parts[0].cholesky.LogDeterminant() +
                           parts[1].dim * parts[1].cholesky.LogDeterminant();
  // Max-heap of (stale gain, candidate, round it was computed in).
  struct Entry {
    double gain;
    int vertex;
    int round;
    bool operator<(const Entry& other) const {
      return gain < other.gain || (gain == other.gain && vertex > other.vertex);
    }
  };
  std::priority_queue<Entry> queue;
  for (int v : candidates) {
    double gain = 0.0;
    for (Part& part : parts) {
      gain += part.Gain(v, 0);
      part.Clear();
    }
    ++out->gain_evaluations;
    queue.push({gain, v, 0});
  }
  double objective = out->initial_objective;
  for (int picks = 0; picks < options.count; ++picks) {
    while (true) {
      Entry top = queue.top();
      queue.pop();
      if (top.round == picks) {
        // Fresh: by submodularity no stale bound below it can beat it. Recompute to keep its x.
        double gain = 0.0;
        for (Part& part : parts) {
          gain += part.Gain(top.vertex, picks);
          part.Append(picks);
        }
        ++out->gain_evaluations;
        objective += gain;
        out->picks.push_back({s.ids[top.vertex], top.vertex, objective, Seconds(start)});
        break;
      }
      double gain = 0.0;
      for (Part& part : parts) {
        gain += part.Gain(top.vertex, picks);
        part.Clear();
      }
      ++out->gain_evaluations;
      queue.push({gain, top.vertex, picks});
    }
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
  if (!(std::isfinite(translation_weight) && translation_weight > 0.0 &&
        std::isfinite(rotation_weight) && rotation_weight > 0.0)) {
    return Status::InvalidArgument("anchor weights must be finite and positive");
  }
  return Status::Ok();
}

const char* AnchorMethodName(AnchorMethod method) {
  switch (method) {
    case AnchorMethod::kLazyGreedy:
      return "lazy_greedy";
    case AnchorMethod::kGreedyRefactorize:
      return "greedy_refactorize";
    case AnchorMethod::kExhaustive:
      return "exhaustive";
  }
  return "unknown";
}

Status SelectAnchors(const GraphStructure& structure, const AnchorOptions& options,
                     AnchorMethod method, AnchorSelection* selection) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> candidates;
  CAIRN_RETURN_IF_ERROR(CheckRequest(structure, options, &candidates));
  AnchorSelection out;
  switch (method) {
    case AnchorMethod::kLazyGreedy:
      CAIRN_RETURN_IF_ERROR(LazyGreedy(structure, options, candidates, start, &out));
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
