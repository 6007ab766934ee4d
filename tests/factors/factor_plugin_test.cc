// LoadFactorPlugin into a registry with the built-in factors, as the tools load plugins: the test
// plugins that reuse a built-in's tag register nothing, and a plugin's variable type and factor
// read and write like built-in ones (optimized: tests/solvers/builtin_factors_optimize_test.cc).
// The rest of the loader's tests, on the core's test types: tests/core/factor_plugin_test.cc.
#include "cairn/core/factor_plugin.h"

#include <sstream>
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/builtin_factors.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/plugin_test_util.h"

namespace cairn {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

#ifdef CAIRN_TEST_PLUGIN_DIR

using testing::PluginPath;

// A registry with the built-ins, then the plugins.
using FactorPluginTest = testing::PluginLoadTestOn<RegisterBuiltinFactors>;

TEST_F(FactorPluginTest, ClashWithABuiltinRegistersNothing) {
  ExpectLoadFails("clashing_plugin", "tag 'EDGE_SE2' is already registered");
  EXPECT_EQ(registry_.Find("TEST_PLUGIN_NEW"), nullptr);
}

TEST_F(FactorPluginTest, RegistersAVariableTypeAndAFactorOnIt) {
  const std::vector<std::string> builtin_variables = registry_.VariableTags();
  std::vector<std::string> tags;
  const Status status = LoadFactorPlugin(PluginPath("variable_plugin"), &registry_, &tags);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_THAT(tags, ElementsAre("VERTEX_TEST_X", "TEST_X_PRIOR"));  // variables first
  EXPECT_EQ(registry_.VariableTags().size(), builtin_variables.size() + 1);
  const VariableType* variable = registry_.FindVariable("VERTEX_TEST_X");
  ASSERT_NE(variable, nullptr);
  EXPECT_EQ(variable->name, "test_x");
  EXPECT_EQ(variable->ambient_size, 1);

  // A graph reads and writes the plugin's variable like a built-in one.
  PoseGraph graph(&registry_);
  ASSERT_TRUE(testing::ReadsInto("VERTEX_TEST_X 4 5\nTEST_X_PRIOR 4 2 4\n", &graph));
  EXPECT_NEAR(testing::CostChi2(graph), 4.0 * 9.0, 1e-12);
  std::ostringstream written;
  WriteG2oToStream(graph, written);
  EXPECT_THAT(written.str(), StartsWith("VERTEX_TEST_X 4 5\n"));
  EXPECT_THAT(written.str(), HasSubstr("TEST_X_PRIOR 4 2 4\n"));
}

TEST_F(FactorPluginTest, VariableClashWithABuiltinRegistersNothing) {
  const std::vector<std::string> variables = registry_.VariableTags();
  ExpectLoadFails("clashing_variable_plugin",
                  "variable tag 'VERTEX_XY' is already registered (by 'XY')");
  EXPECT_EQ(registry_.VariableTags(), variables);
  EXPECT_EQ(registry_.FindVariable("VERTEX_TEST_X"), nullptr);
  EXPECT_EQ(registry_.Find("TEST_X_PRIOR"), nullptr);
}

#else  // !CAIRN_TEST_PLUGIN_DIR

TEST(FactorPluginTest, NeedsSharedLibraries) {
  GTEST_SKIP() << "built with CAIRN_SHARED_LIBS=OFF: no plugins";
}

#endif  // CAIRN_TEST_PLUGIN_DIR

}  // namespace
}  // namespace cairn
