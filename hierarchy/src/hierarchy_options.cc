#include "cairn/hierarchy/hierarchy_options.h"

#include <cmath>
#include <string>

namespace cairn {

Status HierarchyOptions::Validate() const {
  if (levels < 1 || levels > 16) {
    return Status::InvalidArgument("hierarchy levels must be in [1, 16], got " +
                                   std::to_string(levels));
  }
  if (!group_distance.empty() && static_cast<int>(group_distance.size()) != levels - 1) {
    return Status::InvalidArgument(
        "group_distance needs levels - 1 = " + std::to_string(levels - 1) + " entries, got " +
        std::to_string(group_distance.size()));
  }
  for (size_t k = 0; k < group_distance.size(); ++k) {
    if (group_distance[k] < 1) {
      return Status::InvalidArgument("group_distance[" + std::to_string(k) +
                                     "] must be >= 1, got " + std::to_string(group_distance[k]));
    }
  }
  if (default_group_distance < 1) {
    return Status::InvalidArgument("default_group_distance must be >= 1, got " +
                                   std::to_string(default_group_distance));
  }
  if (!std::isfinite(propagation_translation) || propagation_translation < 0.0) {
    return Status::InvalidArgument("propagation_translation must be finite and >= 0 (metres)");
  }
  if (!std::isfinite(propagation_rotation) || propagation_rotation < 0.0) {
    return Status::InvalidArgument("propagation_rotation must be finite and >= 0 (radians)");
  }
  if (coarse_edge_iterations < 1) {
    return Status::InvalidArgument("coarse_edge_iterations must be >= 1, got " +
                                   std::to_string(coarse_edge_iterations));
  }
  if (top_level_iterations < 0 || build_top_level_iterations < 0 || refine_iterations < 0) {
    return Status::InvalidArgument(
        "top_level_iterations, build_top_level_iterations and refine_iterations must be >= 0");
  }
  if (online_refine_radius < 0 || online_refine_iterations < 0) {
    return Status::InvalidArgument(
        "online_refine_radius and online_refine_iterations must be >= 0");
  }
  if (build_rounds < 1) {
    return Status::InvalidArgument("build_rounds must be >= 1, got " +
                                   std::to_string(build_rounds));
  }
  if (online_refine_max_seeds < 0) {
    return Status::InvalidArgument("online_refine_max_seeds must be >= 0");
  }
  if (refine_moved_from_level < 0) {
    return Status::InvalidArgument("refine_moved_from_level must be >= 0");
  }
  if (refine_radius < 0) {
    return Status::InvalidArgument("refine_radius must be >= 0, got " +
                                   std::to_string(refine_radius));
  }
  if (!std::isfinite(relative_chi2_tolerance) || relative_chi2_tolerance < 0.0) {
    return Status::InvalidArgument("relative_chi2_tolerance must be finite and >= 0");
  }
  if (!std::isfinite(top_level_relinearize_threshold) || top_level_relinearize_threshold <= 0.0) {
    return Status::InvalidArgument("top_level_relinearize_threshold must be finite and > 0");
  }
  if (!(coarse_factor_change >= 0.0)) {
    return Status::InvalidArgument("coarse_factor_change must be >= 0 (nats; infinity: never)");
  }
  if (!std::isfinite(online_top_level_tolerance) || online_top_level_tolerance < 0.0) {
    return Status::InvalidArgument("online_top_level_tolerance must be finite and >= 0");
  }
  if (consistency_samples < 100) {
    return Status::InvalidArgument("consistency_samples must be >= 100, got " +
                                   std::to_string(consistency_samples));
  }
  return Status::Ok();
}

}  // namespace cairn
