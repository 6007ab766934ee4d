#ifndef CAIRN_SOLVERS_GAUGE_H_
#define CAIRN_SOLVERS_GAUGE_H_

#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/vertex.h"

namespace cairn {

// cairn's gauge rule, the one place it is decided. A pose graph's relative factors fix poses only
// up to a rigid motion per connected component; the rule picks what to hold so that each
// component has exactly one solution:
//   1. FIX'd vertices are held whole, and a component with one holds nothing else.
//   2. A component is anchored (holds nothing) by a full absolute factor (a pose prior), or by
//      position-only priors (FactorType::position_only) on at least 2 distinct vertices (SE2) or
//      3 (SE3): the priors' position dimension (their error_size).
//   3. Otherwise its gauge vertex is held: the lowest id among the vertices whose variable type
//      holds_gauge (a pose; a landmark leaves the rotation about it free), else the lowest id. It
//      is held whole without position priors, only its rotation with position priors on too few
//      vertices (they fix the position, not the rotation about them); a gauge vertex that is not
//      a pose has no rotation of its own and is held whole.
// Priors on 3 collinear SE3 positions leave the roll about that line to the relative factors; that
// is observability, not gauge, and is not checked.

// What the rule needs of a graph, independent of how a caller stores it (a PoseGraph, a hierarchy
// level). Node indices are the caller's.
struct GaugeInput {
  struct Node {
    VertexId id = 0;
    bool fixed = false;
    // Distinct position-only prior vertices that anchor a component led by this node (2 for SE2,
    // 3 for SE3), unless its priors give their position_size.
    int position_priors_to_anchor = 2;
    // VariableType::holds_gauge: a candidate for the gauge vertex (rule 3).
    bool holds_gauge = true;
    // A built-in pose (VertexKind), whose rotation coordinates can be held alone (kRotation);
    // any other gauge vertex is held whole.
    bool is_pose = true;
  };
  struct AbsoluteFactor {
    int node = 0;
    bool position_only = false;
    // For a position-only factor, the dimension of the position it fixes (its error_size); the
    // largest among a component's priors is how many distinct vertices anchor it. 0: the gauge
    // node's position_priors_to_anchor decides.
    int position_size = 0;
  };
  std::vector<Node> nodes;
  // Factors joining two or more nodes (connectivity); unary factors are left out.
  std::vector<std::vector<int>> links;
  std::vector<AbsoluteFactor> absolutes;
};

enum class GaugeHold { kNothing, kWhole, kRotation };

struct GaugeChoice {
  std::vector<GaugeHold> hold;  // per node
  // Per component (in order of their lowest id): its nodes by ascending id, the node that leads it
  // (a FIX'd node of lowest id, else its gauge vertex of rule 3: a spanning tree's root) and
  // whether it is anchored by absolute factors (rule 2).
  struct Component {
    std::vector<int> nodes;
    int root = 0;
    bool has_fixed = false;
    bool anchored = false;
    int position_prior_vertices = 0;  // distinct vertices with position-only priors
  };
  std::vector<Component> components;
};

// Applies the rule; O(nodes + links + absolutes). Every index in `links` and `absolutes` must be a
// node index (a caller's bug otherwise: CHECK-fails).
GaugeChoice ChooseGauge(const GaugeInput& input);

// The rule's input for a whole graph: every vertex (its variable type's holds_gauge, whether it is
// a pose), every factor of two or more vertices as a link, every absolute factor
// (FactorType::is_absolute) as an absolute (position_size = a position-only one's error_size).
GaugeInput GaugeInputOf(const PoseGraph& graph);
// The same for the vertices of `graph` and the given factors instead of its own (a caller that
// keeps its factors elsewhere); every factor's vertices must be in `graph`.
GaugeInput GaugeInputOf(const PoseGraph& graph, const std::vector<const Factor*>& factors);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_GAUGE_H_
