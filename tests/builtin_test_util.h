// Helpers of the tests that use the built-in variable and factor types (cairn::factors): a
// registry holding them, the graph of inline g2o text over it, and a registry of the built-ins and
// an example's types. Everything needing core alone is in test_util.h, which this includes.
#ifndef CAIRN_TESTS_BUILTIN_TEST_UTIL_H_
#define CAIRN_TESTS_BUILTIN_TEST_UTIL_H_

#include <string>

#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/factors/builtin_factors.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn::testing {

// A registry holding the built-in factors, alive for the whole test program.
inline const FactorRegistry& BuiltinRegistry() {
  static const FactorRegistry* registry = NewRegistry(RegisterBuiltinFactors);
  return *registry;
}

// The graph of inline g2o text over the built-in factors; a text that does not read fails the
// test.
inline PoseGraph GraphFromText(const std::string& text) {
  PoseGraph graph(&BuiltinRegistry());
  const Status status = ReadText(text, &graph);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return graph;
}

// Registers the built-ins into `registry`, then what `register_types` adds (an example's own
// types), which a second call must refuse as already registered. Call in ASSERT_NO_FATAL_FAILURE.
inline void RegisterOverBuiltinsOnce(Status (*register_types)(FactorRegistry*),
                                     FactorRegistry* registry) {
  ASSERT_TRUE(RegisterBuiltinFactors(registry).ok());
  ASSERT_TRUE(register_types(registry).ok());
  EXPECT_THAT(register_types(registry).message(), ::testing::HasSubstr("already registered"));
}

// One line of each prior type as g2o writes them (an SE2 and an SE3 vertex, g2o's offset 0), for
// the prior readers' chi2 checks.
constexpr char kPriorLinesAsG2oWrites[] =
    "PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n"
    "VERTEX_SE2 1 1.5 2 0.25\n"
    "VERTEX_SE3:QUAT 2 1 2 3 0 0 0.6 0.8\n"
    "EDGE_PRIOR_SE2 1 1 2 -3.0 4 0 0 9 0 16\n"
    "EDGE_PRIOR_SE2_XY 1 1 1 2 0.5 3\n"
    "EDGE_SE3_PRIOR 2 0 1 2 2 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 100 0 0 100 0 100\n"
    "EDGE_SE3_XYZ_PRIOR 2 0 0 0 0 1 0 0 1 0 1\n";

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_BUILTIN_TEST_UTIL_H_
