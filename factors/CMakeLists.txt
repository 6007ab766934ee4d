# The built-in variable types (poses, points) and factor types (relative poses, priors, the
# particle prior, point observations, loop cycles) and their registration: RegisterBuiltinFactors.
cairn_add_module(factors
  SOURCES
    src/relative_pose_se2.cc
    src/relative_pose_se3.cc
    src/relative_pose_se3_analytic.cc
    src/pose_prior.cc
    src/position_prior.cc
    src/particle_prior.cc
    src/pose_variables.cc
    src/point_variables.cc
    src/point_observation.cc
    src/builtin_factors.cc
    src/factor_type_util.cc
    src/graph_builders.cc
    src/loop_cycle.cc
  DEPENDS cairn::core)
