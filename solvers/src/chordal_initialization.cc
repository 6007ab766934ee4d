#include "cairn/solvers/chordal_initialization.h"

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <Eigen/SparseCore>

#include "cairn/core/pose.h"
#include "cairn/solvers/cholmod_solver.h"
#include "cairn/solvers/fill_reducing_ordering.h"
#include "cairn/solvers/gauge.h"

namespace cairn {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// A relative-pose measurement in matrix form.
struct Edge {
  int a = 0;  // vertex indices
  int b = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // Z's rotation (2D: top-left 2x2)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // Z's translation (2D: z = 0)
  double rotation_weight = 1.0;
  Eigen::Matrix3d translation_information = Eigen::Matrix3d::Identity();  // in Z's frame
};

// The linear unknowns: one d-vector per free vertex; gauge vertices are known.
class Unknowns {
 public:
  Unknowns(int vertex_count, const std::vector<bool>& known, int dimension)
      : index_(vertex_count, -1), dimension_(dimension) {
    for (int i = 0; i < vertex_count; ++i) {
      if (!known[i]) index_[i] = count_++;
    }
  }
  int Index(int vertex) const { return index_[vertex]; }  // -1 when known
  int Size() const { return count_ * dimension_; }
  int dimension() const { return dimension_; }

 private:
  std::vector<int> index_;
  int count_ = 0;
  int dimension_;
};

// Adds w * ||M x_a - x_b - c||^2 (x_a, x_b of `unknowns`' dimension D, C right-hand sides; M
// and w D x D, c D x C) to the normal equations H x = g; known vertices move to the right-hand
// side (`known_a`, `known_b` hold their values).
template <int D, int C>
void AddTerm(const Unknowns& unknowns, int a, int b, const Eigen::Matrix<double, D, D>& m,
             const Eigen::Matrix<double, D, D>& w, const Eigen::Matrix<double, D, C>& c,
             const Eigen::Matrix<double, D, C>& known_a, const Eigen::Matrix<double, D, C>& known_b,
             Triplets* h, Eigen::MatrixXd* g) {
  using Block = Eigen::Matrix<double, D, D>;
  const int ia = unknowns.Index(a), ib = unknowns.Index(b);
  // Residual r = M x_a - x_b - c = A_a x_a + A_b x_b - c with A_a = M, A_b = -I.
  Eigen::Matrix<double, D, C> rhs = c;  // minus the known part of the residual
  if (ia < 0) rhs -= m * known_a;
  if (ib < 0) rhs += known_b;
  const auto add_block = [&](int row, int col, const Block& block) {
    for (int r = 0; r < D; ++r) {
      for (int k = 0; k < D; ++k) h->emplace_back(row * D + r, col * D + k, block(r, k));
    }
  };
  const Block mtw = m.transpose() * w;
  if (ia >= 0) {
    add_block(ia, ia, mtw * m);
    g->middleRows<D>(ia * D) += mtw * rhs;
  }
  if (ib >= 0) {
    add_block(ib, ib, w);
    g->middleRows<D>(ib * D) -= w * rhs;
  }
  if (ia >= 0 && ib >= 0) {
    add_block(ia, ib, -mtw);
    add_block(ib, ia, -mtw.transpose());
  }
}

// Solves H x = g with one CHOLMOD factorization by `cholesky`, eliminating the unknown vertices
// in `order` (of unknown indices), each vertex's d scalars together. The rotation and the
// translation systems have one pattern, so the second reuses the first's analysis.
Status Solve(const Unknowns& unknowns, const std::vector<int>& order, const Triplets& triplets,
             const Eigen::MatrixXd& g, internal::CholmodSolver* cholesky, Eigen::MatrixXd* x) {
  if (unknowns.Size() == 0) {
    *x = Eigen::MatrixXd(0, g.cols());
    return Status::Ok();
  }
  const int d = unknowns.dimension();
  Eigen::SparseMatrix<double> h(unknowns.Size(), unknowns.Size());
  h.setFromTriplets(triplets.begin(), triplets.end());
  const Status factorized = cholesky->Factorize(h, internal::ExpandBlockOrder(order, d));
  if (factorized.code() == Status::Code::kFailedPrecondition) {
    return Status::FailedPrecondition("chordal initialization: the linear system is singular");
  }
  CAIRN_RETURN_IF_ERROR(factorized);
  CAIRN_RETURN_IF_ERROR(cholesky->Solve(g, x));
  if (!x->allFinite())
    return Status::FailedPrecondition("chordal initialization: the linear solve failed");
  return Status::Ok();
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// World rotation and translation of a pose vertex's estimate.
void PoseOf(const Vertex& vertex, Eigen::Matrix3d* rotation, Eigen::Vector3d* translation) {
  if (IsPoseOfKind(vertex, VertexKind::kSE2)) {
    const SE2 pose = SE2::FromArray(vertex.estimate.data());
    rotation->setIdentity();
    rotation->topLeftCorner<2, 2>() = pose.Rotation();
    *translation << pose.t, 0.0;
  } else {
    const SE3 pose = SE3::FromArray(vertex.estimate.data());
    *rotation = pose.q.toRotationMatrix();
    *translation = pose.t;
  }
}

void SetPose(VertexKind kind, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
             double* estimate) {
  if (kind == VertexKind::kSE2) {
    SE2(translation.x(), translation.y(), std::atan2(rotation(1, 0), rotation(0, 0)))
        .ToArray(estimate);
  } else {
    SE3(translation, Eigen::Quaterniond(rotation)).ToArray(estimate);
  }
}

// The chordal edges: every binary factor with a forward prediction between two vertices of one
// kind whose error is a full tangent vector. `*reached` flags the vertices they touch.
std::vector<Edge> CollectEdges(const PoseGraph& graph, std::vector<bool>* reached) {
  std::vector<Edge> edges;
  reached->assign(graph.vertices().size(), false);
  for (const Factor& factor : graph.factors()) {
    const FactorType* type = graph.registry().Find(factor.tag);
    if (factor.vertices.size() != 2 || !type->predict_forward) continue;
    const Vertex& from = *graph.FindVertex(factor.vertices[0]);
    const Vertex& to = *graph.FindVertex(factor.vertices[1]);
    VertexKind kind = VertexKind::kSE2, to_kind = VertexKind::kSE2;
    (void)PoseKindOfTag(from.tag, &kind);  // every vertex is a pose (InitializeChordal checks)
    (void)PoseKindOfTag(to.tag, &to_kind);
    if (kind != to_kind || type->error_size != TangentSize(kind)) continue;
    Vertex identity = from;
    identity.estimate.fill(0.0);
    if (kind == VertexKind::kSE3) identity.estimate[6] = 1.0;
    Vertex measured = identity;
    type->predict_forward(factor, identity.estimate.data(), measured.estimate.data());
    Edge edge;
    edge.a = graph.VertexIndex(from.id);
    edge.b = graph.VertexIndex(to.id);
    PoseOf(measured, &edge.rotation, &edge.translation);
    const int t = kind == VertexKind::kSE2 ? 2 : 3;
    const int r = type->error_size - t;
    edge.rotation_weight = factor.information.bottomRightCorner(r, r).trace() / r;
    edge.translation_information.setIdentity();
    edge.translation_information.topLeftCorner(t, t) = factor.information.topLeftCorner(t, t);
    edges.push_back(edge);
    (*reached)[edge.a] = (*reached)[edge.b] = true;
  }
  return edges;
}

// The vertices whose poses are known (kept): the gauge (gauge.h) of the chordal edges alone.
// Absolute priors are not part of the relaxation (AlignToAbsolutePriors moves the result onto
// them), so FIX'd vertices keep their poses and a component without one keeps its lowest id's; so
// do vertices no chordal edge reaches.
std::vector<bool> KnownVertices(const std::vector<Vertex>& vertices, const std::vector<Edge>& edges,
                                const std::vector<bool>& reached) {
  const int n = static_cast<int>(vertices.size());
  GaugeInput input;
  for (const Vertex& vertex : vertices) input.nodes.push_back({vertex.id, vertex.fixed});
  for (const Edge& edge : edges) input.links.push_back({edge.a, edge.b});
  const GaugeChoice gauge = ChooseGauge(input);
  std::vector<bool> known(n, true);
  for (int i = 0; i < n; ++i) known[i] = !reached[i] || gauge.hold[i] != GaugeHold::kNothing;
  return known;
}

// The elimination order of the unknown vertices (numbered as Unknowns numbers them) for both
// linear systems, which share the graph of the edges between unknowns.
Status UnknownsOrder(const std::vector<Edge>& edges, const std::vector<bool>& known, int d,
                     std::vector<int>* order) {
  const Unknowns unknowns(static_cast<int>(known.size()), known, 1);
  std::vector<std::vector<int>> adjacency(unknowns.Size());
  for (const Edge& edge : edges) {
    const int a = unknowns.Index(edge.a), b = unknowns.Index(edge.b);
    if (a < 0 || b < 0 || a == b) continue;
    adjacency[a].push_back(b);
    adjacency[b].push_back(a);
  }
  internal::EliminationOrder elimination;
  CAIRN_RETURN_IF_ERROR(internal::ChooseEliminationOrder(adjacency, d, &elimination));
  *order = std::move(elimination.order);
  return Status::Ok();
}

// 1. Rotations (of the unknown vertices, in place). 3D: the rows r of each R satisfy
// r_b^T = Z^T r_a^T, one right-hand side per row. 2D: the first column c of R satisfies
// c_b = Rot(Z) c_a.
Status SolveRotations(const std::vector<Edge>& edges, const std::vector<bool>& known, bool planar,
                      const std::vector<int>& order, internal::CholmodSolver* cholesky,
                      std::vector<Eigen::Matrix3d>* rotations_out) {
  std::vector<Eigen::Matrix3d>& rotations = *rotations_out;
  const int n = static_cast<int>(known.size());
  const int d = planar ? 2 : 3;
  const int columns = planar ? 1 : 3;
  const Unknowns rotation_unknowns(n, known, d);
  Triplets triplets;
  triplets.reserve(edges.size() * 4 * d * d);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(rotation_unknowns.Size(), columns);
  for (const Edge& edge : edges) {
    if (planar) {
      // The first columns of R_a and R_b, c_b = Rot(Z) c_a.
      const Eigen::Matrix2d m = edge.rotation.topLeftCorner<2, 2>();
      AddTerm<2, 1>(rotation_unknowns, edge.a, edge.b, m,
                    edge.rotation_weight * Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(),
                    rotations[edge.a].topLeftCorner<2, 1>(),
                    rotations[edge.b].topLeftCorner<2, 1>(), &triplets, &g);
    } else {
      // Column k of R^T is row k of R.
      AddTerm<3, 3>(rotation_unknowns, edge.a, edge.b, edge.rotation.transpose(),
                    edge.rotation_weight * Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero(),
                    rotations[edge.a].transpose(), rotations[edge.b].transpose(), &triplets, &g);
    }
  }
  Eigen::MatrixXd x;
  CAIRN_RETURN_IF_ERROR(Solve(rotation_unknowns, order, triplets, g, cholesky, &x));
  for (int i = 0; i < n; ++i) {
    const int index = rotation_unknowns.Index(i);
    if (index < 0) continue;
    const Eigen::MatrixXd block = x.middleRows(index * d, d);
    if (planar) {
      const double norm = block.norm();
      if (!(norm > 1e-12))
        return Status::FailedPrecondition("chordal initialization: degenerate rotation");
      rotations[i].setIdentity();
      rotations[i].topLeftCorner<2, 2>() << block(0, 0) / norm, -block(1, 0) / norm,
          block(1, 0) / norm, block(0, 0) / norm;
    } else {
      rotations[i] = NearestRotation(block.transpose());
    }
  }
  return Status::Ok();
}

// 2. Translations (of the unknown vertices, in place): t_b = t_a + R_a t_ab, weighted by
// R_a R_z Omega_t R_z^T R_a^T (world frame).
Status SolveTranslations(const std::vector<Edge>& edges, const std::vector<bool>& known,
                         bool planar, const std::vector<int>& order,
                         const std::vector<Eigen::Matrix3d>& rotations,
                         internal::CholmodSolver* cholesky,
                         std::vector<Eigen::Vector3d>* translations_out) {
  std::vector<Eigen::Vector3d>& translations = *translations_out;
  const int n = static_cast<int>(known.size());
  const int d = planar ? 2 : 3;
  const Unknowns translation_unknowns(n, known, d);
  Triplets triplets;
  triplets.reserve(edges.size() * 4 * d * d);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(translation_unknowns.Size(), 1);
  for (const Edge& edge : edges) {
    const Eigen::Matrix3d frame = rotations[edge.a] * edge.rotation;
    const Eigen::Matrix3d w = frame * edge.translation_information * frame.transpose();
    const Eigen::Vector3d c = -(rotations[edge.a] * edge.translation);
    // r = t_a - t_b - c with c = -R_a t_ab, i.e. t_a + R_a t_ab - t_b.
    if (planar) {
      AddTerm<2, 1>(translation_unknowns, edge.a, edge.b, Eigen::Matrix2d::Identity(),
                    w.topLeftCorner<2, 2>(), c.head<2>(), translations[edge.a].head<2>(),
                    translations[edge.b].head<2>(), &triplets, &g);
    } else {
      AddTerm<3, 1>(translation_unknowns, edge.a, edge.b, Eigen::Matrix3d::Identity(), w, c,
                    translations[edge.a], translations[edge.b], &triplets, &g);
    }
  }
  Eigen::MatrixXd x;
  CAIRN_RETURN_IF_ERROR(Solve(translation_unknowns, order, triplets, g, cholesky, &x));
  for (int i = 0; i < n; ++i) {
    const int index = translation_unknowns.Index(i);
    if (index >= 0) translations[i].head(d) = x.middleRows(index * d, d);
  }
  return Status::Ok();
}

}  // namespace

Status InitializeChordal(PoseGraph* graph) {
  CAIRN_RETURN_IF_ERROR(CheckPoseVertices(*graph, "chordal initialization"));
  const std::vector<Vertex>& vertices = graph->vertices();
  const int n = static_cast<int>(vertices.size());
  std::vector<bool> reached;
  const std::vector<Edge> edges = CollectEdges(*graph, &reached);
  if (edges.empty())
    return Status::FailedPrecondition("chordal initialization: no relative-pose factors");

  const bool planar = IsPoseOfKind(vertices[edges.front().a], VertexKind::kSE2);
  for (const Edge& edge : edges) {
    if (IsPoseOfKind(vertices[edge.a], VertexKind::kSE2) != planar) {
      return Status::InvalidArgument("chordal initialization: the graph mixes SE2 and SE3 poses");
    }
  }
  const std::vector<bool> known = KnownVertices(vertices, edges, reached);
  std::vector<Eigen::Matrix3d> rotations(n);
  std::vector<Eigen::Vector3d> translations(n);
  for (int i = 0; i < n; ++i) PoseOf(vertices[i], &rotations[i], &translations[i]);
  std::vector<int> order;
  CAIRN_RETURN_IF_ERROR(UnknownsOrder(edges, known, planar ? 2 : 3, &order));
  internal::CholmodSolver cholesky;
  CAIRN_RETURN_IF_ERROR(SolveRotations(edges, known, planar, order, &cholesky, &rotations));
  CAIRN_RETURN_IF_ERROR(
      SolveTranslations(edges, known, planar, order, rotations, &cholesky, &translations));
  for (int i = 0; i < n; ++i) {
    if (known[i]) continue;
    double estimate[kMaxVertexAmbientSize];
    SetPose(planar ? VertexKind::kSE2 : VertexKind::kSE3, rotations[i], translations[i], estimate);
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertices[i].id, estimate));
  }
  return Status::Ok();
}

}  // namespace cairn
