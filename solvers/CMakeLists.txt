# Solving a graph: the Ceres problem of a graph and its gauge, the vertex-space optimizer,
# initial guesses (chordal, alignment onto priors), elimination orders, marginal covariances
# (block sparse Cholesky and its selected inverse) and their JSON file, sparse Cholesky, the
# cycle basis and the cycle-space solver.
cairn_add_module(solvers
  SOURCES
    src/gauge.cc
    src/graph_problem.cc
    src/jacobian_check.cc
    src/optimizer.cc
    src/levenberg_marquardt.cc
    src/block_normal_equations.cc
    src/graduated_non_convexity.cc
    src/loop_closure_consistency.cc
    src/consistent_optimization.cc
    src/dynamic_cholesky.cc
    src/factor_linearization.cc
    src/incremental_optimizer.cc
    src/incremental_system.cc
    src/incremental_update.cc
    src/incremental_marginals.cc
    src/online_closure_gate.cc
    src/chi_square.cc
    src/chordal_initialization.cc
    src/initial_guess.cc
    src/prior_alignment.cc
    src/fill_reducing_ordering.cc
    src/block_sparse_cholesky.cc
    src/cholmod_solver.cc
    src/covariance.cc
    src/covariance_io.cc
    src/sparse_cholesky.cc
    src/cycle_basis.cc
    src/cycle_problem.cc
    src/cycle_lagrange.cc
    src/cycle_line_search.cc
    src/cycle_augmented_lagrangian.cc
    src/cycle_space_solver.cc
  DEPENDS cairn::core cairn::factors
  PRIVATE_DEPENDS CHOLMOD::CHOLMOD)
