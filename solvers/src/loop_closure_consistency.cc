// Local pairwise consistency of loop closures (loop_closure_consistency.h).
//
// Conventions: a pose is (R, t) mapping its frame into the world's; a perturbation is on the
// right, X * (dt, Exp(dtheta)), with the tangent ordered translation first (SE2: dx dy dtheta;
// SE3: dx dy dz and the rotation vector). Ad(X) maps a right perturbation of Y into one of
// X * Y * X^-1 (Ad(X) = [[R, [t]x R], [0, R]]). Odometry is composed from the first pose of
// each piece of the chain, O_p; S_p sums the odometry covariances moved into the world frame,
// Ad(O_k+1) Sigma_k Ad(O_k+1)^T over the links before p, so D(a, b) = O_a^-1 O_b has the
// covariance Ad(O_b^-1) (S_max(a,b) - S_min(a,b)) Ad(O_b^-1)^T in b's frame.
#include "cairn/solvers/loop_closure_consistency.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "cairn/core/factor.h"
#include "cairn/core/pose.h"
#include "cairn/core/vertex.h"
#include "cairn/solvers/chi_square.h"

namespace cairn {
namespace {

template <int kDim>
struct Rigid {
  static constexpr int kTangent = kDim == 2 ? 3 : 6;
  using Rotation = Eigen::Matrix<double, kDim, kDim>;
  using Vector = Eigen::Matrix<double, kDim, 1>;
  using Tangent = Eigen::Matrix<double, kTangent, 1>;
  using Square = Eigen::Matrix<double, kTangent, kTangent>;

  Rotation R = Rotation::Identity();
  Vector t = Vector::Zero();

  Rigid operator*(const Rigid& other) const {
    Rigid product;
    product.R = R * other.R;
    product.t = R * other.t + t;
    return product;
  }
  Rigid Inverse() const {
    Rigid inverse;
    inverse.R = R.transpose();
    inverse.t = -(inverse.R * t);
    return inverse;
  }
  Square Adjoint() const;
  Tangent Error() const;  // (t, rotation angle or vector): zero at the identity
};

template <>
Rigid<2>::Square Rigid<2>::Adjoint() const {
  Square adjoint = Square::Zero();
  adjoint.topLeftCorner<2, 2>() = R;
  adjoint(0, 2) = t.y();
  adjoint(1, 2) = -t.x();
  adjoint(2, 2) = 1.0;
  return adjoint;
}

template <>
Rigid<3>::Square Rigid<3>::Adjoint() const {
  Eigen::Matrix3d skew;
  skew << 0.0, -t.z(), t.y(), t.z(), 0.0, -t.x(), -t.y(), t.x(), 0.0;
  Square adjoint = Square::Zero();
  adjoint.topLeftCorner<3, 3>() = R;
  adjoint.topRightCorner<3, 3>() = skew * R;
  adjoint.bottomRightCorner<3, 3>() = R;
  return adjoint;
}

template <>
Rigid<2>::Tangent Rigid<2>::Error() const {
  return Tangent(t.x(), t.y(), std::atan2(R(1, 0), R(0, 0)));
}

template <>
Rigid<3>::Tangent Rigid<3>::Error() const {
  const Eigen::AngleAxisd rotation(R);
  Tangent error;
  error << t, rotation.angle() * rotation.axis();
  return error;
}

Rigid<2> FromMeasurement2(const std::vector<double>& m) {
  Rigid<2> pose;
  pose.R = Eigen::Rotation2Dd(m[2]).toRotationMatrix();
  pose.t = Eigen::Vector2d(m[0], m[1]);
  return pose;
}

Rigid<3> FromMeasurement3(const std::vector<double>& m) {
  const SE3 se3 = SE3::FromArray(m.data());
  Rigid<3> pose;
  pose.R = se3.q.toRotationMatrix();
  pose.t = se3.t;
  return pose;
}

template <int kDim>
Rigid<kDim> FromMeasurement(const std::vector<double>& m) {
  if constexpr (kDim == 2) {
    return FromMeasurement2(m);
  } else {
    return FromMeasurement3(m);
  }
}

// The covariance of a relative-pose factor's measurement in the tangent above: the inverse of
// its information, whose error is g2o's (SE3: the quaternion's vector part, half the rotation
// vector, so those rows scale by 2).
template <int kDim>
typename Rigid<kDim>::Square MeasurementCovariance(const Eigen::MatrixXd& information) {
  using Square = typename Rigid<kDim>::Square;
  Square covariance = information.ldlt().solve(
      Eigen::MatrixXd::Identity(Rigid<kDim>::kTangent, Rigid<kDim>::kTangent));
  if constexpr (kDim == 3) {
    Eigen::Matrix<double, 6, 1> scale;
    scale << 1.0, 1.0, 1.0, 2.0, 2.0, 2.0;
    covariance = scale.asDiagonal() * covariance * scale.asDiagonal();
  }
  return covariance;
}

template <int kDim>
typename Rigid<kDim>::Square Moved(const Rigid<kDim>& by, const typename Rigid<kDim>::Square& c) {
  const typename Rigid<kDim>::Square adjoint = by.Adjoint();
  return adjoint * c * adjoint.transpose();
}

// The odometry chain of one pose kind: vertices of that kind by id, composed piece by piece.
template <int kDim>
struct Chain {
  using Pose = Rigid<kDim>;
  using Square = typename Pose::Square;
  std::vector<int> position_of_vertex;  // by vertex index; -1 for other kinds
  std::vector<int> piece;               // by position
  std::vector<Pose> pose;               // O_p
  std::vector<Square> sum;              // S_p

  // D(a, b) = O_a^-1 O_b and its covariance in b's frame; a and b in one piece.
  void Relative(int a, int b, Pose* d, Square* covariance) const {
    const Pose to_b = pose[b].Inverse();
    *d = pose[a].Inverse() * pose[b];
    *covariance = Moved<kDim>(to_b, a < b ? Square(sum[b] - sum[a]) : Square(sum[a] - sum[b]));
  }
};

bool IsRelativePoseBetween(const PoseGraph& graph, const Factor& factor, VertexKind kind) {
  if (!IsBinaryFactor(factor)) return false;
  const FactorType* type = graph.registry().Find(factor.tag);
  if (type == nullptr || !type->relative_pose) return false;
  for (VertexId id : factor.vertices) {
    const Vertex* vertex = graph.FindVertex(id);
    if (vertex == nullptr || !IsPoseOfKind(*vertex, kind)) return false;
  }
  return true;
}

template <int kDim>
Chain<kDim> BuildChain(const PoseGraph& graph, VertexKind kind) {
  using Pose = Rigid<kDim>;
  const std::vector<Vertex>& vertices = graph.vertices();
  std::vector<int> order;
  for (size_t v = 0; v < vertices.size(); ++v) {
    if (IsPoseOfKind(vertices[v], kind)) order.push_back(static_cast<int>(v));
  }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return vertices[a].id < vertices[b].id; });
  // The first odometry factor from each vertex index to its successor id (either direction).
  std::unordered_map<int, size_t> link_from;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    if (!IsRelativePoseBetween(graph, factor, kind) || ClassifyEdge(factor) != EdgeKind::kOdometry)
      continue;
    const VertexId low = std::min(factor.vertices[0], factor.vertices[1]);
    link_from.emplace(graph.VertexIndex(low), f);
  }
  Chain<kDim> chain;
  chain.position_of_vertex.assign(vertices.size(), -1);
  for (size_t p = 0; p < order.size(); ++p) {
    chain.position_of_vertex[order[p]] = static_cast<int>(p);
    const auto link = p == 0 ? link_from.end() : link_from.find(order[p - 1]);
    const bool linked =
        link != link_from.end() && vertices[order[p]].id - 1 == vertices[order[p - 1]].id;
    if (!linked) {
      chain.piece.push_back(p == 0 ? 0 : chain.piece.back() + 1);
      chain.pose.push_back(Pose());
      chain.sum.push_back(Chain<kDim>::Square::Zero());
      continue;
    }
    const Factor& factor = graph.factors()[link->second];
    Pose z = FromMeasurement<kDim>(factor.measurement);
    typename Pose::Square sigma = MeasurementCovariance<kDim>(factor.information);
    if (factor.vertices[0] != vertices[order[p - 1]].id) {  // measured from p to p - 1
      sigma = Moved<kDim>(z, sigma);
      z = z.Inverse();
    }
    chain.piece.push_back(chain.piece.back());
    chain.pose.push_back(chain.pose.back() * z);
    chain.sum.push_back(chain.sum.back() + Moved<kDim>(chain.pose.back(), sigma));
  }
  return chain;
}

// A loop closure oriented from its earlier end i to its later end j (positions).
template <int kDim>
struct Closure {
  size_t factor = 0;
  int i = 0, j = 0;
  Rigid<kDim> z;
  typename Rigid<kDim>::Square sigma;
};

// The squared Mahalanobis distance of the cycle through closures a and b (see the header).
template <int kDim>
double CycleDistance(const Chain<kDim>& chain, const Closure<kDim>& a, const Closure<kDim>& b) {
  using Pose = Rigid<kDim>;
  using Square = typename Pose::Square;
  Pose d_i, d_j;
  Square sigma_i, sigma_j;
  chain.Relative(a.i, b.i, &d_i, &sigma_i);
  chain.Relative(a.j, b.j, &d_j, &sigma_j);
  const Pose m = d_i.Inverse() * a.z * d_j;
  const Pose e = b.z.Inverse() * m;
  const Square covariance = sigma_j + Moved<kDim>(d_j.Inverse(), a.sigma) +
                            Moved<kDim>(m.Inverse(), sigma_i) + Moved<kDim>(e.Inverse(), b.sigma);
  const typename Pose::Tangent error = e.Error();
  return error.dot(covariance.ldlt().solve(error));
}

// The pairs to compare: each closure with its nearest others within the window.
template <int kDim>
std::vector<std::pair<int, int>> NearbyPairs(const Chain<kDim>& chain,
                                             const std::vector<Closure<kDim>>& closures,
                                             const ConsistencyOptions& options) {
  const int64_t w = options.window;
  const auto cell_key = [](int64_t ci, int64_t cj) { return ci * 4294967311LL + cj; };
  std::unordered_map<int64_t, std::vector<int>> cells;
  for (size_t c = 0; c < closures.size(); ++c)
    cells[cell_key(closures[c].i / w, closures[c].j / w)].push_back(static_cast<int>(c));
  std::vector<std::pair<int, int>> pairs;
  std::vector<std::pair<int, int>> near;  // (distance, closure)
  for (size_t c = 0; c < closures.size(); ++c) {
    const Closure<kDim>& a = closures[c];
    near.clear();
    for (int64_t di = -1; di <= 1; ++di) {
      for (int64_t dj = -1; dj <= 1; ++dj) {
        const auto cell = cells.find(cell_key(a.i / w + di, a.j / w + dj));
        if (cell == cells.end()) continue;
        for (int other : cell->second) {
          const Closure<kDim>& b = closures[other];
          const int distance = std::abs(a.i - b.i) + std::abs(a.j - b.j);
          if (other == static_cast<int>(c) || distance > w) continue;
          if (chain.piece[a.i] != chain.piece[b.i] || chain.piece[a.j] != chain.piece[b.j])
            continue;
          near.emplace_back(distance, other);
        }
      }
    }
    const size_t keep = std::min(near.size(), static_cast<size_t>(options.max_neighbours));
    std::partial_sort(near.begin(), near.begin() + keep, near.end());
    for (size_t k = 0; k < keep; ++k) {
      const int other = near[k].second;
      pairs.emplace_back(std::min<int>(c, other), std::max<int>(c, other));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

// Removes, one at a time, the closure with the most conflicts among those left (fewest
// supports on a tie) until none is left in conflict; `alive` marks those left.
void RemoveConflicts(const std::vector<std::vector<int>>& conflicts,
                     const std::vector<std::vector<int>>& supports, std::vector<bool>* alive,
                     std::vector<int>* support_left) {
  const size_t n = conflicts.size();
  std::vector<int> conflict_count(n);
  support_left->resize(n);
  std::set<std::tuple<int, int, int>> queue;  // (-conflicts, supports, closure)
  for (size_t c = 0; c < n; ++c) {
    conflict_count[c] = static_cast<int>(conflicts[c].size());
    (*support_left)[c] = static_cast<int>(supports[c].size());
    queue.emplace(-conflict_count[c], (*support_left)[c], static_cast<int>(c));
  }
  alive->assign(n, true);
  while (!queue.empty() && std::get<0>(*queue.begin()) < 0) {
    const int removed = std::get<2>(*queue.begin());
    queue.erase(queue.begin());
    (*alive)[removed] = false;
    const auto lower = [&](const std::vector<int>& neighbours, std::vector<int>* count) {
      for (int other : neighbours) {
        if (!(*alive)[other]) continue;
        queue.erase({-conflict_count[other], (*support_left)[other], other});
        --(*count)[other];
        queue.emplace(-conflict_count[other], (*support_left)[other], other);
      }
    };
    lower(conflicts[removed], &conflict_count);
    lower(supports[removed], support_left);
  }
}

// The connected components of the consistent pairs among the supported closures.
template <int kDim>
void AppendClusters(const std::vector<Closure<kDim>>& closures,
                    const std::vector<std::vector<int>>& supports,
                    const std::vector<bool>& supported,
                    std::vector<std::vector<size_t>>* clusters) {
  std::vector<bool> seen(closures.size(), false);
  std::vector<int> stack;
  for (size_t start = 0; start < closures.size(); ++start) {
    if (!supported[start] || seen[start]) continue;
    std::vector<size_t> cluster;
    stack.assign(1, static_cast<int>(start));
    seen[start] = true;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      cluster.push_back(closures[c].factor);
      for (int other : supports[c]) {
        if (supported[other] && !seen[other]) {
          seen[other] = true;
          stack.push_back(other);
        }
      }
    }
    std::sort(cluster.begin(), cluster.end());
    clusters->push_back(std::move(cluster));
  }
}

template <int kDim>
void CheckKind(const PoseGraph& graph, VertexKind kind, const ConsistencyOptions& options,
               ConsistencyReport* report) {
  const Chain<kDim> chain = BuildChain<kDim>(graph, kind);
  std::vector<Closure<kDim>> closures;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    if (!IsRelativePoseBetween(graph, factor, kind) ||
        ClassifyEdge(factor) != EdgeKind::kLoopClosure)
      continue;
    Closure<kDim> closure;
    closure.factor = f;
    closure.i = chain.position_of_vertex[graph.VertexIndex(factor.vertices[0])];
    closure.j = chain.position_of_vertex[graph.VertexIndex(factor.vertices[1])];
    closure.z = FromMeasurement<kDim>(factor.measurement);
    closure.sigma = MeasurementCovariance<kDim>(factor.information);
    if (closure.i > closure.j) {
      std::swap(closure.i, closure.j);
      closure.sigma = Moved<kDim>(closure.z, closure.sigma);
      closure.z = closure.z.Inverse();
    }
    closures.push_back(closure);
  }
  const double threshold = ChiSquareQuantile(Rigid<kDim>::kTangent, options.inlier_probability);
  std::vector<std::vector<int>> conflicts(closures.size()), supports(closures.size());
  for (const auto& [a, b] : NearbyPairs(chain, closures, options)) {
    const bool consistent = CycleDistance(chain, closures[a], closures[b]) <= threshold;
    ++report->pairs;
    report->inconsistent_pairs += !consistent;
    (consistent ? supports : conflicts)[a].push_back(b);
    (consistent ? supports : conflicts)[b].push_back(a);
  }
  std::vector<bool> alive;
  std::vector<int> support_left;
  RemoveConflicts(conflicts, supports, &alive, &support_left);
  std::vector<bool> supported(closures.size(), false);
  for (size_t c = 0; c < closures.size(); ++c) {
    const size_t f = closures[c].factor;
    if (conflicts[c].empty() && supports[c].empty()) {
      report->unchecked.push_back(f);
    } else if (!alive[c]) {
      report->rejected.push_back(f);
    } else {
      supported[c] = support_left[c] >= options.min_support;
      (supported[c] ? report->supported : report->unsupported).push_back(f);
    }
  }
  AppendClusters(closures, supports, supported, &report->clusters);
}

}  // namespace

bool IsCheckedLoopClosure(const PoseGraph& graph, const Factor& factor) {
  return (IsRelativePoseBetween(graph, factor, VertexKind::kSE2) ||
          IsRelativePoseBetween(graph, factor, VertexKind::kSE3)) &&
         ClassifyEdge(factor) == EdgeKind::kLoopClosure;
}

Status ConsistencyOptions::Validate() const {
  if (!(inlier_probability > 0.0 && inlier_probability < 1.0))
    return Status::InvalidArgument("consistency: inlier_probability must be in (0, 1)");
  if (window < 1 || window > 1000)
    return Status::InvalidArgument("consistency: window must be in [1, 1000]");
  if (max_neighbours < 1)
    return Status::InvalidArgument("consistency: max_neighbours must be >= 1");
  if (min_support < 1) return Status::InvalidArgument("consistency: min_support must be >= 1");
  return Status::Ok();
}

Status CheckLoopClosureConsistency(const PoseGraph& graph, const ConsistencyOptions& options,
                                   ConsistencyReport* report) {
  const auto start = std::chrono::steady_clock::now();
  CAIRN_RETURN_IF_ERROR(options.Validate());
  *report = ConsistencyReport();
  CheckKind<2>(graph, VertexKind::kSE2, options, report);
  CheckKind<3>(graph, VertexKind::kSE3, options, report);
  for (std::vector<size_t>* list :
       {&report->supported, &report->unsupported, &report->rejected, &report->unchecked})
    std::sort(list->begin(), list->end());
  std::sort(report->clusters.begin(), report->clusters.end(),
            [](const std::vector<size_t>& a, const std::vector<size_t>& b) {
              return a.size() != b.size() ? a.size() > b.size() : a < b;
            });
  report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

}  // namespace cairn
