// What the tests of LoadFactorPlugin share (tests/core/factor_plugin_test.cc, against the core's
// test types; tests/factors/factor_plugin_test.cc, against the built-ins, and the optimization of a
// plugin's variable in tests/solvers/builtin_factors_optimize_test.cc): the test plugins'
// paths and a fixture whose failed loads must leave the registry as it was.
#ifndef CAIRN_TESTS_PLUGINS_PLUGIN_TEST_UTIL_H_
#define CAIRN_TESTS_PLUGINS_PLUGIN_TEST_UTIL_H_

#include <string>
#include <vector>

#include "cairn/core/factor_plugin.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

// Only with shared libraries (CAIRN_SHARED_LIBS), which the plugins need.
#ifdef CAIRN_TEST_PLUGIN_DIR

namespace cairn::testing {

// The test plugin `name` (tests/plugins/CMakeLists.txt), built beside the others.
inline std::string PluginPath(const std::string& name) {
  return std::string(CAIRN_TEST_PLUGIN_DIR) + "/" + name + ".so";
}

// A registry holding the types a program registers before it loads plugins (Start), and its
// tags then.
class PluginLoadTest : public ::testing::Test {
 protected:
  void Start(Status (*register_types)(FactorRegistry*)) {
    ASSERT_TRUE(register_types(&registry_).ok());
    initial_tags_ = registry_.Tags();
  }

  // Loading the test plugin `name` fails with a message starting with its path and containing
  // `expected`, and leaves the registry's tags as they were.
  void ExpectLoadFails(const std::string& name, const std::string& expected) {
    const std::string path = PluginPath(name);
    const Status status = LoadFactorPlugin(path, &registry_);
    EXPECT_FALSE(status.ok());
    EXPECT_THAT(status.message(), ::testing::StartsWith(path + ": "));
    EXPECT_THAT(status.message(), ::testing::HasSubstr(expected));
    EXPECT_EQ(registry_.Tags(), initial_tags_);
  }

  FactorRegistry registry_;
  std::vector<std::string> initial_tags_;
};

// The fixture of a test program: PluginLoadTest started on `register_types` before each test.
template <Status (*register_types)(FactorRegistry*)>
class PluginLoadTestOn : public PluginLoadTest {
 protected:
  void SetUp() override { Start(register_types); }
};

}  // namespace cairn::testing

#endif  // CAIRN_TEST_PLUGIN_DIR

#endif  // CAIRN_TESTS_PLUGINS_PLUGIN_TEST_UTIL_H_
