// Helpers of the tests that use the built-in variable and factor types (cairn::factors): a
// registry holding them and the graph of inline g2o text over it. Everything needing core alone
// is in test_util.h, which this includes.
#ifndef CAIRN_TESTS_BUILTIN_TEST_UTIL_H_
#define CAIRN_TESTS_BUILTIN_TEST_UTIL_H_

#include <string>

#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/factors/builtin_factors.h"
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

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_BUILTIN_TEST_UTIL_H_
