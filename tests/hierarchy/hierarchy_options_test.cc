#include "cairn/hierarchy/hierarchy_options.h"

#include <cmath>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace cairn {
namespace {

TEST(HierarchyOptions, DefaultsAreValid) { EXPECT_TRUE(HierarchyOptions().Validate().ok()); }

// Each bad value (set on the defaults) fails Validate with a message naming the field.
TEST(HierarchyOptions, BadFieldsAreNamed) {
  using Change = void (*)(HierarchyOptions*);
  const std::pair<std::string, Change> bad[] = {
      {"levels", [](HierarchyOptions* o) { o->levels = 0; }},
      {"group_distance needs", [](HierarchyOptions* o) { o->group_distance = {2}; }},
      {"group_distance[1]",
       [](HierarchyOptions* o) {
         o->group_distance = {2, 0};
       }},
      {"propagation_translation", [](HierarchyOptions* o) { o->propagation_translation = -1.0; }},
      {"propagation_rotation", [](HierarchyOptions* o) { o->propagation_rotation = std::nan(""); }},
      {"coarse_edge_iterations", [](HierarchyOptions* o) { o->coarse_edge_iterations = 0; }},
      {"refine_radius", [](HierarchyOptions* o) { o->refine_radius = -2; }},
      {"online_refine_max_seeds", [](HierarchyOptions* o) { o->online_refine_max_seeds = -1; }},
      {"top_level_relinearize_threshold",
       [](HierarchyOptions* o) { o->top_level_relinearize_threshold = 0.0; }},
      {"top_level_relinearize_threshold",
       [](HierarchyOptions* o) { o->top_level_relinearize_threshold = std::nan(""); }},
      {"coarse_factor_change", [](HierarchyOptions* o) { o->coarse_factor_change = -1.0; }},
      {"coarse_factor_change", [](HierarchyOptions* o) { o->coarse_factor_change = std::nan(""); }},
      {"online_top_level_tolerance",
       [](HierarchyOptions* o) { o->online_top_level_tolerance = -1e-6; }},
      {"online_top_level_tolerance",
       [](HierarchyOptions* o) { o->online_top_level_tolerance = std::nan(""); }},
      {"build_rounds", [](HierarchyOptions* o) { o->build_rounds = 0; }},
      {"consistency_samples", [](HierarchyOptions* o) { o->consistency_samples = 3; }},
  };
  for (const auto& [field, change] : bad) {
    HierarchyOptions options;
    change(&options);
    EXPECT_NE(options.Validate().message().find(field), std::string::npos) << field;
  }
}

}  // namespace
}  // namespace cairn
