#include "cairn/solvers/prior_alignment.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "cairn/core/pose.h"
#include "cairn/factors/point_variables.h"

namespace cairn {
namespace {

using Ambient = std::array<double, kMaxVertexAmbientSize>;

// One prior of the component: its vertex and the pose it asks for (rotation entries meaningful
// only when `full`).
struct PriorTarget {
  int vertex = -1;
  bool full = false;
  Ambient target{};
};

// The rigid transform as a pose, applied on the left: X <- T * X.
struct Move {
  SE2 planar;
  SE3 spatial;
};

// Rank test of the centred estimated positions: SE2 needs them not all equal (rank >= 1), SE3
// not on one line (rank >= 2); relative to their spread.
bool SpanEnough(const Eigen::MatrixXd& centred, int dimension) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd& values = svd.singularValues();
  if (values.size() == 0 || !(values[0] > 1e-9)) return false;
  return dimension == 2 || (values.size() > 1 && values[1] > 1e-6 * values[0]);
}

// The component's move, from its priors (see the header); false when nothing moves it.
bool FitMove(const PoseGraph& graph, VertexKind kind, const std::vector<PriorTarget>& priors,
             Move* move, PriorAlignmentReport* report) {
  const int dimension = kind == VertexKind::kSE2 ? 2 : 3;
  const int n = static_cast<int>(priors.size());
  if (n == 0) return false;
  Eigen::MatrixXd estimated(dimension, n), wanted(dimension, n);
  for (int i = 0; i < n; ++i) {
    const double* x = graph.vertices()[priors[i].vertex].estimate.data();
    for (int r = 0; r < dimension; ++r) {
      estimated(r, i) = x[r];
      wanted(r, i) = priors[i].target[r];
    }
  }
  const Eigen::VectorXd offset = wanted.rowwise().mean() - estimated.rowwise().mean();
  const Eigen::MatrixXd centred = estimated.colwise() - estimated.rowwise().mean();
  if (n >= dimension && SpanEnough(centred, dimension)) {
    const Eigen::MatrixXd t = Eigen::umeyama(estimated, wanted, /*with_scaling=*/false);
    if (kind == VertexKind::kSE2) {
      move->planar = SE2(t(0, 2), t(1, 2), std::atan2(t(1, 0), t(0, 0)));
    } else {
      const Eigen::Matrix3d rotation = t.topLeftCorner<3, 3>();
      move->spatial = SE3(t.topRightCorner<3, 1>(), Eigen::Quaterniond(rotation));
    }
    ++report->rigid;
    return true;
  }
  for (const PriorTarget& prior : priors) {
    if (!prior.full) continue;
    const double* x = graph.vertices()[prior.vertex].estimate.data();
    if (kind == VertexKind::kSE2) {
      move->planar = SE2::FromArray(prior.target.data()) * SE2::FromArray(x).Inverse();
    } else {
      move->spatial = SE3::FromArray(prior.target.data()) * SE3::FromArray(x).Inverse();
    }
    ++report->pose;
    return true;
  }
  if (kind == VertexKind::kSE2) {
    move->planar = SE2(offset[0], offset[1], 0.0);
  } else {
    move->spatial = SE3(offset, Eigen::Quaterniond::Identity());
  }
  ++report->translated;
  return true;
}

// How a vertex moves with its component: as a pose of that kind, or as a built-in point in the
// plane (kSE2) / in space (kSE3); false for other variables (nothing known moves them rigidly).
bool MotionOf(const Vertex& vertex, VertexKind* kind, bool* point) {
  *point = vertex.tag == kPointXYTag || vertex.tag == kPointXYZTag;
  if (*point) {
    *kind = vertex.tag == kPointXYTag ? VertexKind::kSE2 : VertexKind::kSE3;
    return true;
  }
  return PoseKindOfTag(vertex.tag, kind);
}

// `x` (a vertex moving as `kind` / `point`) moved by `move` into `moved`.
void Apply(const Move& move, VertexKind kind, bool point, const double* x, double* moved) {
  if (point && kind == VertexKind::kSE2) {
    (move.planar * SE2(x[0], x[1], 0.0)).ToArray(moved);  // the angle entry is not the point's
    moved[2] = 0.0;
  } else if (point) {
    const Eigen::Vector3d p = move.spatial.q * Eigen::Vector3d(x[0], x[1], x[2]) + move.spatial.t;
    for (int i = 0; i < 3; ++i) moved[i] = p[i];
  } else if (kind == VertexKind::kSE2) {
    (move.planar * SE2::FromArray(x)).ToArray(moved);
  } else {
    (move.spatial * SE3::FromArray(x)).ToArray(moved);
  }
}

}  // namespace

Status AlignToAbsolutePriors(PoseGraph* graph, PriorAlignmentReport* report) {
  PriorAlignmentReport out;
  const std::vector<Vertex>& vertices = graph->vertices();
  for (size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < graph->VariableTypeOf(vertices[i]).ambient_size; ++k) {
      if (!std::isfinite(vertices[i].estimate[k])) {
        return Status::InvalidArgument("vertex " + std::to_string(vertices[i].id) +
                                       ": estimate is not finite; cannot align to the priors");
      }
    }
  }
  const std::vector<std::vector<int>> components = graph->ConnectedComponents();
  std::vector<int> component_of(vertices.size(), -1);
  for (size_t c = 0; c < components.size(); ++c) {
    for (int index : components[c]) component_of[index] = static_cast<int>(c);
  }
  std::vector<std::vector<PriorTarget>> priors(components.size());
  for (const Factor& factor : graph->factors()) {
    const FactorType* type = graph->registry().Find(factor.tag);
    if (!type->is_absolute || !type->predict_absolute) continue;
    PriorTarget prior;
    prior.vertex = graph->VertexIndex(factor.vertices[0]);
    VertexKind kind;
    prior.full = !type->position_only && PoseKindOfTag(vertices[prior.vertex].tag, &kind);
    prior.target = vertices[prior.vertex].estimate;
    type->predict_absolute(factor, prior.target.data());
    bool finite = true;
    for (int k = 0; k < graph->VariableTypeOf(vertices[prior.vertex]).ambient_size; ++k) {
      finite = finite && std::isfinite(prior.target[k]);
    }
    if (finite) priors[component_of[prior.vertex]].push_back(prior);
  }
  // All moves are computed first, then applied: the graph changes only when every one is known.
  std::vector<std::pair<int, Move>> moves;
  std::vector<VertexKind> kind_of(components.size(), VertexKind::kSE2);
  for (size_t c = 0; c < components.size(); ++c) {
    bool fixed = false, mixed = false, point = false;
    VertexKind first = VertexKind::kSE2, kind = VertexKind::kSE2;
    mixed = !MotionOf(vertices[components[c].front()], &first, &point);
    for (int index : components[c]) {
      fixed = fixed || vertices[index].fixed;
      mixed = mixed || !MotionOf(vertices[index], &kind, &point) || kind != first;
    }
    // No single rigid motion type (or a variable it does not know): left alone.
    if (mixed) continue;
    kind_of[c] = first;
    Move move;
    if (!fixed && FitMove(*graph, first, priors[c], &move, &out))
      moves.push_back({static_cast<int>(c), move});
  }
  for (const auto& [c, move] : moves) {
    for (int index : components[c]) {
      Ambient moved{};
      VertexKind kind = kind_of[c];
      bool point = false;
      (void)MotionOf(vertices[index], &kind, &point);
      Apply(move, kind, point, vertices[index].estimate.data(), moved.data());
      CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertices[index].id, moved.data()));
    }
  }
  *report = out;
  return Status::Ok();
}

}  // namespace cairn
