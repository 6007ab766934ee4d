# Graph-structure analysis: edge weights, weighted Laplacians, tree connectivity, Fisher
# information (D-/T-optimality), anchor selection, information gain of candidate edges.
cairn_add_module(analysis
  SOURCES
    src/edge_weights.cc
    src/weighted_laplacian.cc
    src/tree_connectivity.cc
    src/fisher_information.cc
    src/anchor_selection.cc
    src/information_gain.cc
  DEPENDS cairn::solvers)
