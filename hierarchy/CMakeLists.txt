# The HOG-Man hierarchy: groups, coarse edges, online updates, and the batch hierarchical solve.
cairn_add_module(hierarchy
  SOURCES
    src/hierarchy_options.cc
    src/local_solver.cc
    src/coarse_edge_solver.cc
    src/coarse_factor_divergence.cc
    src/coarse_edge.cc
    src/hierarchy.cc
    src/hierarchy_insertion.cc
    src/hierarchy_grouping.cc
    src/hierarchy_coarse_edges.cc
    src/hierarchy_level_problem.cc
    src/hierarchy_propagation.cc
    src/hierarchy_refinement.cc
    src/consistency.cc
    src/hierarchical_solve.cc
  DEPENDS cairn::solvers)
