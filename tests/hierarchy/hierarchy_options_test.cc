#include "cairn/hierarchy/hierarchy_options.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace cairn {
namespace {

TEST(HierarchyOptions, DefaultsAreValid) { EXPECT_TRUE(HierarchyOptions().Validate().ok()); }

TEST(HierarchyOptions, BadFieldsAreNamed) {
  auto message = [](HierarchyOptions options) { return options.Validate().message(); };
  HierarchyOptions o;
  o.levels = 0;
  EXPECT_NE(message(o).find("levels"), std::string::npos);
  o = HierarchyOptions();
  o.group_distance = {2};
  EXPECT_NE(message(o).find("group_distance needs"), std::string::npos);
  o.group_distance = {2, 0};
  EXPECT_NE(message(o).find("group_distance[1]"), std::string::npos);
  o = HierarchyOptions();
  o.propagation_translation = -1.0;
  EXPECT_NE(message(o).find("propagation_translation"), std::string::npos);
  o = HierarchyOptions();
  o.propagation_rotation = std::nan("");
  EXPECT_NE(message(o).find("propagation_rotation"), std::string::npos);
  o = HierarchyOptions();
  o.coarse_edge_iterations = 0;
  EXPECT_NE(message(o).find("coarse_edge_iterations"), std::string::npos);
  o = HierarchyOptions();
  o.refine_radius = -2;
  EXPECT_NE(message(o).find("refine_radius"), std::string::npos);
  o = HierarchyOptions();
  o.online_refine_max_seeds = -1;
  EXPECT_NE(message(o).find("online_refine_max_seeds"), std::string::npos);
  o = HierarchyOptions();
  o.online_top_level_tolerance = -1e-6;
  EXPECT_NE(message(o).find("online_top_level_tolerance"), std::string::npos);
  o.online_top_level_tolerance = std::nan("");
  EXPECT_NE(message(o).find("online_top_level_tolerance"), std::string::npos);
  o = HierarchyOptions();
  o.build_rounds = 0;
  EXPECT_NE(message(o).find("build_rounds"), std::string::npos);
  o = HierarchyOptions();
  o.consistency_samples = 3;
  EXPECT_NE(message(o).find("consistency_samples"), std::string::npos);
}

}  // namespace
}  // namespace cairn
