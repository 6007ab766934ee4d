# The HOG-Man hierarchy: groups, coarse edges, online updates, and the batch hierarchical solve.
cairn_add_module(hierarchy
  SOURCES
    src/hierarchy_options.cc
    src/local_solver.cc
    src/coarse_edge_solver.cc
    src/coarse_edge.cc
    src/hierarchy.cc
    src/consistency.cc
    src/hierarchical_solve.cc
  DEPENDS cairn::solvers)
