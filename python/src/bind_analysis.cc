// Graph-structure analysis: cairn.t_optimality, d_optimality, tree_connectivity,
// exact_fisher_log_determinant, select_anchors.
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/analysis/anchor_selection.h"
#include "cairn/analysis/edge_weights.h"
#include "cairn/analysis/fisher_information.h"
#include "cairn/analysis/tree_connectivity.h"
#include "cairn/analysis/weighted_laplacian.h"
#include "enum_property.h"
#include "errors.h"
#include "fields.h"
#include "graph_handle.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

constexpr WeightRule kWeightRules[] = {WeightRule::kGeometricMean, WeightRule::kTraceMean,
                                       WeightRule::kLowerBound, WeightRule::kUpperBound};
constexpr AnchorMethod kAnchorMethods[] = {AnchorMethod::kGreedy, AnchorMethod::kGreedyRefactorize,
                                           AnchorMethod::kExhaustive};

WeightRule WeightRuleOf(const std::string& rule) {
  return ParseEnumName("rule", rule, NamesOf(kWeightRules, &WeightRuleName));
}

GraphStructure StructureOf(const GraphHandle& graph, const std::string& rule) {
  GraphStructure structure;
  ThrowIfError(BuildGraphStructure(graph.graph, WeightRuleOf(rule), &structure));
  return structure;
}

// The `rule` argument of the functions below.
#define CAIRN_RULE_DOC                                                                \
  "`rule` turns each information matrix into isotropic weights: geometric_mean (det-" \
  "preserving), trace_mean (trace-preserving), lower_bound or upper_bound."

// cairn.<name>(graph, rule): `measure` of the graph's structure under the weight rule.
template <typename Value>
void DefStructureMeasure(py::module_& m, const char* name,
                         Status (*measure)(const GraphStructure&, Value*), const char* default_rule,
                         const char* doc) {
  m.def(
      name,
      [measure](const GraphHandle& graph, const std::string& rule) {
        Value value{};
        ThrowIfError(measure(StructureOf(graph, rule), &value));
        return value;
      },
      py::arg("graph"), py::arg("rule") = default_rule, doc);
}

}  // namespace

void BindAnalysis(py::module_& m) {
  py::class_<DOptimality> d_optimality(m, "DOptimality", R"doc(
D-optimality (log det of the Fisher information): the graph-structure approximation
d_t tau_t + d_r tau_r, with rigorous lower and upper bounds (Khosoussi et al., IJRR 2019).)doc");
  CAIRN_PY_READONLY(d_optimality, approximation, lower, upper, translation_tau, rotation_tau,
                    dimension);

  py::class_<TreeConnectivity> connectivity(
      m, "TreeConnectivity", "Log weighted numbers of spanning trees (tau) of the graph.");
  CAIRN_PY_READONLY(connectivity, translation, rotation, unweighted, reduced_size);

  py::class_<AnchorPick>(m, "AnchorPick", "One chosen anchor.")
      .def_readonly("id", &AnchorPick::id)
      .def_readonly("objective", &AnchorPick::objective, "f(S) after this pick")
      .def_readonly("seconds", &AnchorPick::seconds);

  py::class_<AnchorSelection> selection(m, "AnchorSelection", "What select_anchors chose.");
  CAIRN_PY_READONLY(selection, initial_objective, picks, gain_evaluations, factorizations, seconds);
  selection.def_property_readonly(
      "ids",
      [](const AnchorSelection& self) {
        std::vector<VertexId> ids;
        for (const AnchorPick& pick : self.picks) ids.push_back(pick.id);
        return ids;
      },
      "the picks' vertex ids, in pick order");

  DefStructureMeasure(m, "t_optimality", &ComputeTOptimality, "trace_mean",
                      "T-optimality of the graph-structure FIM approximation. " CAIRN_RULE_DOC);
  m.def(
      "d_optimality",
      [](const GraphHandle& graph, const std::string& rule) {
        DOptimality value;
        ThrowIfError(ComputeDOptimality(graph.graph, WeightRuleOf(rule), &value));
        return value;
      },
      py::arg("graph"), py::arg("rule") = "geometric_mean",
      "D-optimality approximation and bounds. " CAIRN_RULE_DOC);
  DefStructureMeasure(m, "tree_connectivity", &ComputeTreeConnectivity, "geometric_mean",
                      "Tree-connectivity (log weighted spanning-tree counts). " CAIRN_RULE_DOC);
  m.def(
      "exact_fisher_log_determinant",
      [](const GraphHandle& graph) {
        double log_det = 0.0;
        int dimension = 0;
        ThrowIfError(ComputeExactFisherLogDeterminant(graph.graph, &log_det, &dimension));
        return std::make_pair(log_det, dimension);
      },
      py::arg("graph"),
      "The exact log det of J^T J at the current estimate and its dimension: (log_det, n).");
  m.def(
      "select_anchors",
      [](const GraphHandle& graph, int count, double translation_weight, double rotation_weight,
         const std::string& method, const std::string& rule, double max_seconds) {
        AnchorOptions options;
        options.count = count;
        options.max_seconds = max_seconds;
        options.translation_weight = translation_weight;
        options.rotation_weight = rotation_weight;
        AnchorSelection selection;
        ThrowIfError(SelectAnchors(
            StructureOf(graph, rule), options,
            ParseEnumName("method", method, NamesOf(kAnchorMethods, &AnchorMethodName)),
            &selection));
        return selection;
      },
      py::arg("graph"), py::arg("count") = 1, py::arg("translation_weight") = 1.0,
      py::arg("rotation_weight") = 1.0, py::arg("method") = "greedy",
      py::arg("rule") = "geometric_mean", py::arg("max_seconds") = 0.0, R"doc(
Chooses `count` poses to anchor with absolute priors (isotropic weights per metre^2 and per
rotation unit^2) so the D-optimality approximation grows the most: greedy (default, within
1 - 1/e of the best), greedy_refactorize or exhaustive (small graphs). greedy_refactorize stops
after the first pick past `max_seconds` (0: no limit), returning fewer picks.)doc");
}

}  // namespace python
}  // namespace cairn
