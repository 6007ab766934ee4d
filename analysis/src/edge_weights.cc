#include "cairn/analysis/edge_weights.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Eigenvalues>

#include "cairn/core/enum_names.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/information.h"
#include "cairn/solvers/gauge.h"

namespace cairn {
namespace {

// Union-find over analysis indices.
int Find(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) i = (*parent)[i] = (*parent)[(*parent)[i]];
  return i;
}

int CountComponents(int n, const std::vector<WeightedEdge>& edges, std::vector<int>* root) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const WeightedEdge& e : edges) parent[Find(&parent, e.from)] = Find(&parent, e.to);
  int count = 0;
  root->resize(n);
  for (int i = 0; i < n; ++i) {
    (*root)[i] = Find(&parent, i);
    if ((*root)[i] == i) ++count;
  }
  return count;
}

double BlockEigenvalue(const Eigen::MatrixXd& block, bool smallest) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(block, Eigen::EigenvaluesOnly);
  return smallest ? solver.eigenvalues()(0) : solver.eigenvalues()(block.rows() - 1);
}

// A factor the graph-structure model takes: a relative pose, a pose prior or a position prior.
struct ModelledFactor {
  const Factor* factor;
  bool prior;
  bool position_only;
};

// First pass: the modelled factors and the graph's vertex kind (out->kind and the dimensions);
// the others count as out->ignored_factors.
Status ClassifyFactors(const PoseGraph& graph, GraphStructure* out,
                       std::vector<ModelledFactor>* modelled) {
  bool kind_set = false;
  for (const Factor& factor : graph.factors()) {
    const FactorType* type = graph.registry().Find(factor.tag);
    VertexKind kind = VertexKind::kSE2;
    (void)PoseKindOfTag(type->vertex_types[0],
                        &kind);  // every vertex is a pose (BuildGraphStructure checks)
    const int tangent = TangentSize(kind);
    const bool relative = factor.vertices.size() == 2 &&
                          type->vertex_types[1] == type->vertex_types[0] &&
                          type->error_size == tangent && !type->is_absolute;
    const bool pose_prior = factor.vertices.size() == 1 && type->is_absolute &&
                            !type->position_only && type->error_size == tangent;
    const bool position_prior = factor.vertices.size() == 1 && type->is_absolute &&
                                type->position_only &&
                                type->error_size == (kind == VertexKind::kSE2 ? 2 : 3);
    if (!relative && !pose_prior && !position_prior) {
      ++out->ignored_factors;
      continue;
    }
    if (!kind_set) {
      out->kind = kind;
      kind_set = true;
    } else if (kind != out->kind) {
      return Status::InvalidArgument(
          "graph-structure analysis needs one vertex kind; found both SE2 and SE3");
    }
    modelled->push_back({&factor, !relative, position_prior});
  }
  if (!kind_set) return Status::InvalidArgument("graph has no relative-pose factor to analyze");
  out->translation_dim = out->kind == VertexKind::kSE2 ? 2 : 3;
  out->rotation_dim = out->kind == VertexKind::kSE2 ? 1 : 3;
  return Status::Ok();
}

// The analysed vertices (those the modelled factors touch, in vertices() order) into out->ids and
// out->positions; `*analysis_index` maps graph vertex indices to them (-1: not analysed).
void IndexVertices(const PoseGraph& graph, const std::vector<ModelledFactor>& modelled,
                   GraphStructure* out, std::vector<int>* analysis_index) {
  const std::vector<Vertex>& vertices = graph.vertices();
  analysis_index->assign(vertices.size(), -1);
  for (const ModelledFactor& m : modelled) {
    for (VertexId id : m.factor->vertices) (*analysis_index)[graph.VertexIndex(id)] = 0;
  }
  for (size_t i = 0; i < vertices.size(); ++i) {
    if ((*analysis_index)[i] < 0) continue;
    (*analysis_index)[i] = static_cast<int>(out->ids.size());
    out->ids.push_back(vertices[i].id);
    const double* x = vertices[i].estimate.data();
    out->positions.emplace_back(x[0], x[1], out->kind == VertexKind::kSE2 ? 0.0 : x[2]);
  }
}

// Second pass: the modelled factors' isotropic weights, as edges (relative poses) or ground
// weights (priors). `*any_full_prior` and `*position_prior_on` (per analysed vertex) say where
// the priors are.
Status AddWeights(const PoseGraph& graph, const std::vector<ModelledFactor>& modelled,
                  WeightRule rule, const std::vector<int>& analysis_index, GraphStructure* out,
                  bool* any_full_prior, std::vector<bool>* position_prior_on) {
  for (const ModelledFactor& m : modelled) {
    const Factor& f = *m.factor;
    if (m.position_only) {
      // Position prior: information is the translation block alone; its weight by the same rule
      // applied to a 1x1 "rotation" would be meaningless, so take the block's own statistic.
      const Eigen::MatrixXd& info = f.information;
      double w = 0.0;
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(info, Eigen::EigenvaluesOnly);
      const Eigen::VectorXd& ev = solver.eigenvalues();
      switch (rule) {
        case WeightRule::kGeometricMean:
          w = std::exp(ev.array().log().mean());
          break;
        case WeightRule::kTraceMean:
          w = ev.mean();
          break;
        case WeightRule::kLowerBound:
          w = ev(0);
          break;
        case WeightRule::kUpperBound:
          w = ev(ev.size() - 1);
          break;
      }
      const int v = analysis_index[graph.VertexIndex(f.vertices[0])];
      out->ground_translation[v] += w;
      (*position_prior_on)[v] = true;
      continue;
    }
    double wt = 0.0, wr = 0.0;
    Status status = IsotropicWeights(f.information, out->translation_dim, rule, &wt, &wr);
    if (!status.ok()) return status.WithPrefix(f.tag);
    if (m.prior) {
      const int v = analysis_index[graph.VertexIndex(f.vertices[0])];
      out->ground_translation[v] += wt;
      out->ground_rotation[v] += wr;
      *any_full_prior = true;
      continue;
    }
    WeightedEdge e;
    e.from = analysis_index[graph.VertexIndex(f.vertices[0])];
    e.to = analysis_index[graph.VertexIndex(f.vertices[1])];
    e.translation = wt;
    e.rotation = wr;
    out->edges.push_back(e);
  }
  return Status::Ok();
}

// The gauge (gauge.h) of the analysed graph: the coordinates Optimize holds are removed from the
// Laplacians.
Status RemoveGauge(const PoseGraph& graph, bool any_full_prior,
                   const std::vector<bool>& position_prior_on, GraphStructure* out) {
  const int n = out->vertex_count();
  GaugeInput input;
  for (int i = 0; i < n; ++i) {
    input.nodes.push_back(
        {out->ids[i], graph.FindVertex(out->ids[i])->fixed, out->kind == VertexKind::kSE2 ? 2 : 3});
    if (position_prior_on[i]) input.absolutes.push_back({i, true});
  }
  if (any_full_prior) input.absolutes.push_back({0, false});
  for (const WeightedEdge& e : out->edges) input.links.push_back({e.from, e.to});
  const GaugeChoice gauge = ChooseGauge(input);
  const GaugeChoice::Component& component = gauge.components.front();  // connected, checked before
  if (component.anchored && !component.has_fixed && !any_full_prior) {
    // Optimize holds nothing; the rotations are observable only through the translation rows'
    // coupling, which the Laplacian model leaves out: its rotation Laplacian is singular.
    return Status::FailedPrecondition(
        "the rotation Laplacian has no reference: position priors on " +
        std::to_string(component.position_prior_vertices) +
        " vertices fix the rotations only through the translation coupling, which the "
        "graph-structure model "
        "leaves out; add a pose prior or FIX a vertex to analyze this graph");
  }
  for (int i = 0; i < n; ++i) {
    if (gauge.hold[i] != GaugeHold::kNothing) out->rotation_removed[i] = true;
    if (gauge.hold[i] == GaugeHold::kWhole) out->translation_removed[i] = true;
  }
  return Status::Ok();
}

}  // namespace

constexpr internal::EnumName<WeightRule> kWeightRuleNames[] = {
    {WeightRule::kGeometricMean, "geometric_mean"},
    {WeightRule::kTraceMean, "trace_mean"},
    {WeightRule::kLowerBound, "lower_bound"},
    {WeightRule::kUpperBound, "upper_bound"}};

const char* WeightRuleName(WeightRule rule) { return internal::EnumNameOf(rule, kWeightRuleNames); }

Status IsotropicWeights(const Eigen::MatrixXd& information, int translation_dim, WeightRule rule,
                        double* translation_weight, double* rotation_weight) {
  const int n = static_cast<int>(information.rows());
  if (translation_dim < 1 || translation_dim >= n) {
    return Status::InvalidArgument("information of size " + std::to_string(n) +
                                   " has no rotation block after " +
                                   std::to_string(translation_dim) + " translation rows");
  }
  CAIRN_RETURN_IF_ERROR(ValidateInformation(information, n));
  const int r = n - translation_dim;
  const Eigen::MatrixXd t_block = information.topLeftCorner(translation_dim, translation_dim);
  const Eigen::MatrixXd r_block = information.bottomRightCorner(r, r);
  switch (rule) {
    case WeightRule::kGeometricMean:
      // exp(mean log eigenvalue), computed from the LLT's diagonal to stay finite.
      *translation_weight =
          std::exp(2.0 * t_block.llt().matrixL().toDenseMatrix().diagonal().array().log().sum() /
                   translation_dim);
      *rotation_weight = std::exp(
          2.0 * r_block.llt().matrixL().toDenseMatrix().diagonal().array().log().sum() / r);
      break;
    case WeightRule::kTraceMean:
      *translation_weight = t_block.trace() / translation_dim;
      *rotation_weight = r_block.trace() / r;
      break;
    case WeightRule::kLowerBound:
    case WeightRule::kUpperBound: {
      const bool lower = rule == WeightRule::kLowerBound;
      const double a = BlockEigenvalue(t_block, lower);
      const double b = BlockEigenvalue(r_block, lower);
      Eigen::VectorXd s(n);
      s.head(translation_dim).setConstant(1.0 / std::sqrt(a));
      s.tail(r).setConstant(1.0 / std::sqrt(b));
      const Eigen::MatrixXd scaled = s.asDiagonal() * information * s.asDiagonal();
      const double c = BlockEigenvalue(scaled, lower);
      *translation_weight = c * a;
      *rotation_weight = c * b;
      break;
    }
  }
  if (!(std::isfinite(*translation_weight) && *translation_weight > 0.0 &&
        std::isfinite(*rotation_weight) && *rotation_weight > 0.0)) {
    return Status::InvalidArgument(
        "information matrix gives a non-positive or non-finite isotropic weight");
  }
  return Status::Ok();
}

Status BuildGraphStructure(const PoseGraph& graph, WeightRule rule, GraphStructure* structure) {
  CAIRN_RETURN_IF_ERROR(CheckPoseVertices(graph, "graph-structure analysis"));
  GraphStructure out;
  std::vector<ModelledFactor> modelled;
  CAIRN_RETURN_IF_ERROR(ClassifyFactors(graph, &out, &modelled));
  std::vector<int> analysis_index;
  IndexVertices(graph, modelled, &out, &analysis_index);
  const int n = out.vertex_count();
  out.ground_translation.assign(n, 0.0);
  out.ground_rotation.assign(n, 0.0);
  out.translation_removed.assign(n, false);
  out.rotation_removed.assign(n, false);
  bool any_full_prior = false;
  std::vector<bool> position_prior_on(n, false);
  CAIRN_RETURN_IF_ERROR(
      AddWeights(graph, modelled, rule, analysis_index, &out, &any_full_prior, &position_prior_on));
  if (out.edges.empty())
    return Status::InvalidArgument("graph has no relative-pose factor to analyze");
  std::vector<int> root;
  const int components = CountComponents(n, out.edges, &root);
  if (components != 1) {
    return Status::FailedPrecondition(
        "graph is disconnected: " + std::to_string(components) +
        " components through its relative-pose factors (the tree-connectivity "
        "of a disconnected graph is -infinity; analyze each component)");
  }
  CAIRN_RETURN_IF_ERROR(RemoveGauge(graph, any_full_prior, position_prior_on, &out));
  CAIRN_RETURN_IF_ERROR(ValidateGraphStructure(out));
  *structure = std::move(out);
  return Status::Ok();
}

Status ValidateGraphStructure(const GraphStructure& s) {
  const int n = s.vertex_count();
  if (n < 1) return Status::InvalidArgument("graph structure has no vertices");
  if (!((s.translation_dim == 2 && s.rotation_dim == 1) ||
        (s.translation_dim == 3 && s.rotation_dim == 3))) {
    return Status::InvalidArgument("graph structure dimensions must be (2, 1) or (3, 3)");
  }
  if (s.positions.size() != static_cast<size_t>(n) ||
      s.ground_translation.size() != static_cast<size_t>(n) ||
      s.ground_rotation.size() != static_cast<size_t>(n) ||
      s.translation_removed.size() != static_cast<size_t>(n) ||
      s.rotation_removed.size() != static_cast<size_t>(n)) {
    return Status::InvalidArgument(
        "graph structure: per-vertex vectors must have one entry per vertex");
  }
  for (size_t k = 0; k < s.edges.size(); ++k) {
    const WeightedEdge& e = s.edges[k];
    const std::string where = "edge " + std::to_string(k) + ": ";
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n) {
      return Status::InvalidArgument(where + "vertex index out of range");
    }
    if (e.from == e.to) return Status::InvalidArgument(where + "self-loop");
    if (!(std::isfinite(e.translation) && e.translation > 0.0 && std::isfinite(e.rotation) &&
          e.rotation > 0.0)) {
      return Status::InvalidArgument(where + "weights must be finite and positive (translation " +
                                     std::to_string(e.translation) + ", rotation " +
                                     std::to_string(e.rotation) + ")");
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(s.ground_translation[i]) && s.ground_translation[i] >= 0.0 &&
          std::isfinite(s.ground_rotation[i]) && s.ground_rotation[i] >= 0.0)) {
      return Status::InvalidArgument("vertex " + std::to_string(i) +
                                     ": ground weights must be finite and >= 0");
    }
    if (!std::isfinite(s.positions[i].squaredNorm())) {
      return Status::InvalidArgument("vertex " + std::to_string(i) + ": position is not finite");
    }
  }
  std::vector<int> root;
  const int components = CountComponents(n, s.edges, &root);
  if (components != 1) {
    return Status::FailedPrecondition(
        "graph is disconnected: " + std::to_string(components) +
        " components (the tree-connectivity of a disconnected graph is -infinity)");
  }
  bool translation_grounded = false, rotation_grounded = false;
  for (int i = 0; i < n; ++i) {
    translation_grounded |= s.translation_removed[i] || s.ground_translation[i] > 0.0;
    rotation_grounded |= s.rotation_removed[i] || s.ground_rotation[i] > 0.0;
  }
  if (!translation_grounded || !rotation_grounded) {
    return Status::FailedPrecondition(std::string("graph structure has no gauge for its ") +
                                      (translation_grounded ? "rotation" : "translation") +
                                      " part: remove a vertex or give one a ground (prior) weight");
  }
  return Status::Ok();
}

}  // namespace cairn
