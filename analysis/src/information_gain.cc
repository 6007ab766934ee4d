#include "cairn/analysis/information_gain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <unordered_map>

#include <Eigen/Cholesky>

#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/information.h"
#include "cairn/core/text_fields.h"
#include "cairn/solvers/cholmod_solver.h"
#include "cairn/solvers/fill_reducing_ordering.h"
#include "cairn/solvers/sparse_cholesky.h"
#include "laplacian_entries.h"

namespace cairn {
namespace {

// The factor shape the analysis models as an edge (BuildGraphStructure's "relative").
bool IsRelativePoseType(const FactorType& type) {
  VertexKind kind;
  return !type.is_absolute && type.vertex_types.size() == 2 &&
         type.vertex_types[0] == type.vertex_types[1] &&
         PoseKindOfTag(type.vertex_types[0], &kind) && type.error_size == TangentSize(kind);
}

// log(det(I + W^1/2 A^T L^-1 A W^1/2)) by the lemma on L's factor: one half solve per edge
// (the columns of Z), then the dense |edges| x |edges| matrix I + Z^T Z.
Status LemmaGain(const internal::SparseCholesky& cholesky, const std::vector<int>& row,
                 const std::vector<WeightedEdge>& edges, LaplacianPart part, Eigen::VectorXd* y,
                 double* tau) {
  const int m = static_cast<int>(edges.size());
  // Z columns, sparse: (rows, values) per edge.
  std::vector<std::vector<std::pair<int, double>>> z(m);
  std::vector<int> pattern;
  for (int k = 0; k < m; ++k) {
    const WeightedEdge& e = edges[k];
    const double w = std::sqrt(part == LaplacianPart::kTranslation ? e.translation : e.rotation);
    internal::SparseCholesky::SparseVector b;
    if (row[e.from] >= 0) b.push_back({row[e.from], w});
    if (row[e.to] >= 0) b.push_back({row[e.to], -w});
    cholesky.HalfSolve(b, y, &pattern);
    for (int j : pattern) {
      z[k].push_back({j, (*y)(j)});
      (*y)(j) = 0.0;
    }
  }
  // G = I + Z^T Z by merging sorted patterns.
  Eigen::MatrixXd g = Eigen::MatrixXd::Identity(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = a; b < m; ++b) {
      double dot = 0.0;
      size_t i = 0, j = 0;
      while (i < z[a].size() && j < z[b].size()) {
        if (z[a][i].first < z[b][j].first) {
          ++i;
        } else if (z[a][i].first > z[b][j].first) {
          ++j;
        } else {
          dot += z[a][i++].second * z[b][j++].second;
        }
      }
      g(a, b) += dot;
      if (b != a) g(b, a) += dot;
    }
  }
  *tau = 0.0;
  if (m == 0) return Status::Ok();
  Eigen::LLT<Eigen::MatrixXd> llt(g);
  if (llt.info() != Eigen::Success) return Status::Internal("I + Z^T Z is not positive definite");
  *tau = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  return Status::Ok();
}

// log det(L + A W A^T) - log det L, factorizing L + A W A^T in its own fill-reducing order, after
// checking that the factor fits in `max_factor_nonzeros`.
Status RefactorizedGain(const ReducedLaplacian& laplacian, double base_log_det,
                        const std::vector<WeightedEdge>& edges, LaplacianPart part,
                        double max_factor_nonzeros, double* tau) {
  const std::vector<int>& row = laplacian.row_of;
  const int n = static_cast<int>(laplacian.matrix.rows());
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(laplacian.matrix.nonZeros() + 4 * edges.size());
  std::vector<std::vector<int>> adjacency(n);
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian.matrix, j); it; ++it) {
      triplets.emplace_back(static_cast<int>(it.row()), j, it.value());
      if (it.row() != j) adjacency[j].push_back(static_cast<int>(it.row()));
    }
  }
  for (const WeightedEdge& e : edges) {
    const double w = part == LaplacianPart::kTranslation ? e.translation : e.rotation;
    const int a = row[e.from], b = row[e.to];
    if (internal::AppendEdgeEntries(a, b, w, &triplets)) {
      adjacency[a].push_back(b);
      adjacency[b].push_back(a);
    }
  }
  internal::EliminationOrder order;
  CAIRN_RETURN_IF_ERROR(internal::ChooseEliminationOrder(adjacency, 1.0, &order));
  if (order.factor_nonzeros > max_factor_nonzeros) {
    char message[256];
    std::snprintf(message, sizeof(message),
                  "its %zu edges make the factor of the graph's Laplacian with them hold %.3g "
                  "nonzeros (%.2g GB), more than max_factor_nonzeros = %.3g",
                  edges.size(), order.factor_nonzeros, order.factor_nonzeros * 12 / 1e9,
                  max_factor_nonzeros);
    return Status::InvalidArgument(message);
  }
  Eigen::SparseMatrix<double> matrix(n, n);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  internal::CholmodSolver cholesky;
  CAIRN_RETURN_IF_ERROR(cholesky.Factorize(matrix, order.order));
  // Adding information never lowers log det: a negative difference of the two factorizations'
  // log-determinants (each ~1e-15 relative) is rounding, and so is a tiny positive one.
  *tau = std::max(0.0, cholesky.LogDeterminant() - base_log_det);
  return Status::Ok();
}

}  // namespace

Status InformationGainOptions::Validate() const {
  if (max_lemma_edges < 0) return Status::InvalidArgument("max_lemma_edges must be >= 0");
  if (!(max_factor_nonzeros > 0.0))
    return Status::InvalidArgument("max_factor_nonzeros must be > 0");
  return Status::Ok();
}

struct InformationGainEvaluator::Impl {
  const GraphStructure* base = nullptr;
  InformationGainOptions options;
  ReducedLaplacian laplacian[2];
  internal::SparseCholesky cholesky[2];
  mutable Eigen::VectorXd buffer[2];
};

InformationGainEvaluator::InformationGainEvaluator() : impl_(std::make_unique<Impl>()) {}
InformationGainEvaluator::~InformationGainEvaluator() = default;

Status InformationGainEvaluator::Init(const GraphStructure& base,
                                      const InformationGainOptions& options) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  impl_->options = options;
  const LaplacianPart parts[2] = {LaplacianPart::kTranslation, LaplacianPart::kRotation};
  for (int p = 0; p < 2; ++p) {
    CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(base, parts[p], &impl_->laplacian[p]));
    // Nested dissection: a half solve walks its rows' elimination-tree paths, log2 n deep on a
    // chain where AMD's tree is n/2 deep, so many small sets cost O(sets log n), not O(sets n).
    const Eigen::SparseMatrix<double>& l = impl_->laplacian[p].matrix;
    std::vector<std::vector<int>> adjacency(l.rows());
    for (int j = 0; j < l.outerSize(); ++j) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it) {
        if (it.row() != j) adjacency[j].push_back(static_cast<int>(it.row()));
      }
    }
    internal::EliminationOrder order;
    CAIRN_RETURN_IF_ERROR(internal::ChooseEliminationOrder(
        adjacency, 1.0, internal::OrderingMethod::kNestedDissection, &order));
    CAIRN_RETURN_IF_ERROR(impl_->cholesky[p].Factorize(l, order.order));
    impl_->buffer[p] = Eigen::VectorXd::Zero(impl_->cholesky[p].size());
  }
  impl_->base = &base;
  return Status::Ok();
}

Status InformationGainEvaluator::Evaluate(const std::vector<WeightedEdge>& edges,
                                          InformationGain* gain) const {
  if (impl_->base == nullptr)
    return Status::FailedPrecondition("InformationGainEvaluator::Init was not called");
  const GraphStructure& s = *impl_->base;
  const int n = s.vertex_count();
  for (const WeightedEdge& e : edges) {
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n || e.from == e.to) {
      return Status::InvalidArgument(
          "candidate edge has a vertex index out of range or is a self-loop");
    }
    if (!(std::isfinite(e.translation) && e.translation > 0.0 && std::isfinite(e.rotation) &&
          e.rotation > 0.0)) {
      return Status::InvalidArgument("candidate edge weights must be finite and positive");
    }
  }
  gain->edges = static_cast<int>(edges.size());
  const int m = static_cast<int>(edges.size());
  double tau[2] = {0.0, 0.0};
  const LaplacianPart parts[2] = {LaplacianPart::kTranslation, LaplacianPart::kRotation};
  for (int p = 0; p < 2; ++p) {
    // The lemma's dense |set| x |set| matrix is kept within the base factor's size; beyond,
    // one factorization per set costs less than its m^3 Cholesky.
    const double dense = static_cast<double>(m) * m;
    if (m <= impl_->options.max_lemma_edges ||
        (impl_->options.lemma_within_factor_size &&
         dense <= static_cast<double>(impl_->cholesky[p].factor_nonzeros()))) {
      CAIRN_RETURN_IF_ERROR(LemmaGain(impl_->cholesky[p], impl_->laplacian[p].row_of, edges,
                                      parts[p], &impl_->buffer[p], &tau[p]));
    } else {
      CAIRN_RETURN_IF_ERROR(RefactorizedGain(impl_->laplacian[p],
                                             impl_->cholesky[p].LogDeterminant(), edges, parts[p],
                                             impl_->options.max_factor_nonzeros, &tau[p]));
    }
  }
  gain->translation_tau_gain = tau[0];
  gain->rotation_tau_gain = tau[1];
  gain->d_opt_gain = s.translation_dim * tau[0] + s.rotation_dim * tau[1];
  double t_opt = 0.0;
  for (const WeightedEdge& e : edges) {
    const int t_ends = !s.translation_removed[e.from] + !s.translation_removed[e.to];
    const int r_ends = !s.rotation_removed[e.from] + !s.rotation_removed[e.to];
    t_opt += s.translation_dim * e.translation * t_ends + s.rotation_dim * e.rotation * r_ends;
  }
  gain->t_opt_gain = t_opt;
  return Status::Ok();
}

namespace {

// Analysis index by vertex id: one hash map per structure, not a scan per edge end.
using IndexById = std::unordered_map<VertexId, int>;
IndexById IndexesOf(const GraphStructure& structure) {
  IndexById index;
  index.reserve(structure.ids.size());
  for (int i = 0; i < structure.vertex_count(); ++i) index.emplace(structure.ids[i], i);
  return index;
}

Status EdgesOf(const PoseGraph& graph, const GraphStructure& structure, const IndexById& index,
               const CandidateSet& set, WeightRule rule, std::vector<WeightedEdge>* edges) {
  edges->clear();
  const auto index_of = [&index](VertexId id) {
    const auto found = index.find(id);
    return found == index.end() ? -1 : found->second;
  };
  for (const Factor& f : set.factors) {
    const FactorType* type = graph.registry().Find(f.tag);
    const std::string where = set.name + ": " + f.tag + ": ";
    if (type == nullptr) return Status::InvalidArgument(where + "unknown tag");
    if (f.vertices.size() != 2 || !IsRelativePoseType(*type) ||
        type->vertex_types[0] != VertexKindTag(structure.kind)) {
      return Status::InvalidArgument(where + "not a relative-pose factor between " +
                                     VertexKindName(structure.kind) + " vertices");
    }
    WeightedEdge e;
    e.from = index_of(f.vertices[0]);
    e.to = index_of(f.vertices[1]);
    if (e.from < 0 || e.to < 0) {
      return Status::NotFound(where + "vertex " +
                              std::to_string(e.from < 0 ? f.vertices[0] : f.vertices[1]) +
                              " is not in the analyzed graph");
    }
    if (e.from == e.to) return Status::InvalidArgument(where + "self-loop");
    Status status = IsotropicWeights(f.information, structure.translation_dim, rule, &e.translation,
                                     &e.rotation);
    if (!status.ok()) return status.WithPrefix(where.substr(0, where.size() - 2));
    edges->push_back(e);
  }
  return Status::Ok();
}

}  // namespace

Status CandidateEdges(const PoseGraph& graph, const GraphStructure& structure,
                      const CandidateSet& set, WeightRule rule, std::vector<WeightedEdge>* edges) {
  return EdgesOf(graph, structure, IndexesOf(structure), set, rule, edges);
}

Status RankCandidateSets(const PoseGraph& graph, const std::vector<CandidateSet>& sets,
                         WeightRule rule, std::vector<InformationGain>* ranked,
                         const InformationGainOptions& options) {
  GraphStructure structure;
  CAIRN_RETURN_IF_ERROR(BuildGraphStructure(graph, rule, &structure));
  InformationGainEvaluator evaluator;
  CAIRN_RETURN_IF_ERROR(evaluator.Init(structure, options));
  const IndexById index = IndexesOf(structure);
  std::vector<InformationGain> out;
  for (const CandidateSet& set : sets) {
    std::vector<WeightedEdge> edges;
    CAIRN_RETURN_IF_ERROR(EdgesOf(graph, structure, index, set, rule, &edges));
    InformationGain gain;
    CAIRN_RETURN_IF_ERROR(
        evaluator.Evaluate(edges, &gain).WithPrefix("candidate set '" + set.name + "'"));
    gain.name = set.name;
    out.push_back(gain);
  }
  std::stable_sort(out.begin(), out.end(), [](const InformationGain& a, const InformationGain& b) {
    return a.d_opt_gain > b.d_opt_gain || (a.d_opt_gain == b.d_opt_gain && a.name < b.name);
  });
  *ranked = std::move(out);
  return Status::Ok();
}

Status ReadCandidateSetsFromStream(std::istream& in, const std::string& name,
                                   const PoseGraph& graph, std::vector<CandidateSet>* sets) {
  std::vector<CandidateSet> out;
  bool in_named_set = false;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = name + ":" + std::to_string(line_number);
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.empty() || fields[0][0] == '#') continue;
    if (fields[0] == "CANDIDATE") {
      if (fields.size() < 2) return Status::InvalidArgument(where + ": CANDIDATE: expected a name");
      std::string set_name(fields[1]);
      for (size_t i = 2; i < fields.size(); ++i) set_name += " " + std::string(fields[i]);
      out.push_back({set_name, {}});
      in_named_set = true;
      continue;
    }
    const std::string tag(fields[0]);
    const FactorType* type = graph.registry().Find(tag);
    if (type == nullptr) return Status::InvalidArgument(where + ": " + tag + ": unknown tag");
    Factor factor;
    factor.tag = tag;
    Status status = ParseFactorLine(*type, {fields.begin() + 1, fields.end()}, &factor);
    if (status.ok() && factor.vertices.size() != 2)
      status = Status::InvalidArgument("not a binary factor");
    if (status.ok() && !IsRelativePoseType(*type)) {
      status = Status::InvalidArgument(
          "not a relative-pose factor (two vertices of one kind, error of its tangent size)");
    }
    if (!status.ok()) return status.WithPrefix(where + ": " + tag);
    // The graph's own validation (vertices, kinds, sizes, information), as for any factor.
    status = graph.CheckFactor(&factor);
    if (!status.ok()) return status.WithPrefix(where);
    factor.source_text = line;
    if (!in_named_set) out.push_back({"line " + std::to_string(line_number), {}});
    out.back().factors.push_back(std::move(factor));
  }
  if (out.empty()) return Status::InvalidArgument(name + ": no candidate edges");
  for (const CandidateSet& set : out) {
    if (set.factors.empty())
      return Status::InvalidArgument(name + ": candidate set '" + set.name + "' has no edges");
  }
  *sets = std::move(out);
  return Status::Ok();
}

Status ReadCandidateSets(const std::string& path, const PoseGraph& graph,
                         std::vector<CandidateSet>* sets) {
  std::ifstream in(path);
  if (!in) return Status::IoError(path + ": cannot open");
  return ReadCandidateSetsFromStream(in, path, graph, sets);
}

}  // namespace cairn
