# What tools and experiments use around a solve: simulated worlds and planted outliers,
# trajectories (TUM and g2o vertices; KITTI written only) and their evaluation (ATE/RPE), SVG
# plots, JSON output.
cairn_add_module(toolkit
  SOURCES
    src/simulation.cc
    src/simulated_worlds.cc
    src/outliers.cc
    src/trajectory.cc
    src/kitti_trajectory.cc
    src/trajectory_evaluation.cc
    src/svg_plot.cc
    src/svg_elements.cc
    src/graph_plot.cc
    src/json_writer.cc
  DEPENDS cairn::core cairn::factors)
