// LoadFactorPlugin / LoadFactorPlugins on the tiny plugins of tests/plugins/, into a registry of
// the core's test types: a working one (its types arrive and its code runs), and each way a
// plugin can be wrong, after which the registry must be exactly as before. Clashes with the
// built-ins and a plugin's variable solved: tests/factors/factor_plugin_test.cc; the example
// plugin: tests/examples/.
#include "cairn/core/factor_plugin.h"

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <ceres/cost_function.h>

#include "cairn/core/atomic_file.h"
#include "cairn/core/graph_io.h"
#include "core_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "plugins/plugin_test_util.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

#ifdef CAIRN_TEST_PLUGIN_DIR

using testing::PluginPath;

// A registry with the core's test types (core_test_util.h), then the plugins.
using FactorPluginTest = testing::PluginLoadTestOn<testing::RegisterCoreTestTypes>;

TEST_F(FactorPluginTest, RegistersThePluginsTypesAndRunsItsCode) {
  std::vector<std::string> tags;
  const Status status = LoadFactorPlugin(PluginPath("good_plugin"), &registry_, &tags);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_THAT(tags, ElementsAre("TEST_PLUGIN_A", "TEST_PLUGIN_B"));
  EXPECT_EQ(registry_.Tags().size(), initial_tags_.size() + 2);
  const FactorType* type = registry_.Find("TEST_PLUGIN_B");
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->name, "test_x");
  EXPECT_THAT(type->vertex_types, ElementsAre(kVertexSE2Tag));

  // The plugin's make_cost: residual sqrt(information) * (x - m) = 2 * (5 - 2).
  Factor factor;
  factor.tag = "TEST_PLUGIN_B";
  factor.vertices = {0};
  factor.measurement = {2.0};
  factor.information = Eigen::MatrixXd::Constant(1, 1, 4.0);
  const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(factor);
  ASSERT_NE(cost, nullptr);
  ASSERT_EQ(cost->num_residuals(), 1);
  const double pose[3] = {5.0, -1.0, 0.3};
  const double* parameters[1] = {pose};
  double residual = 0.0;
  ASSERT_TRUE(cost->Evaluate(parameters, &residual, nullptr));
  EXPECT_DOUBLE_EQ(residual, 6.0);

  // Its tags are now taken: a graph accepts them like a built-in's.
  PoseGraph graph(&registry_);
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, pose).ok());
  EXPECT_TRUE(graph.AddFactor(factor).ok());
}

TEST_F(FactorPluginTest, LoadingTwiceClashesAndChangesNothing) {
  ASSERT_TRUE(LoadFactorPlugin(PluginPath("good_plugin"), &registry_).ok());
  const std::vector<std::string> loaded = registry_.Tags();
  const Status again = LoadFactorPlugin(PluginPath("good_plugin"), &registry_);
  EXPECT_FALSE(again.ok());
  EXPECT_THAT(again.message(), HasSubstr("tag 'TEST_PLUGIN_A' is already registered"));
  EXPECT_EQ(registry_.Tags(), loaded);
  // The first load's code is still there (dlclose of the second load only drops a reference).
  EXPECT_NE(registry_.Find("TEST_PLUGIN_A")->make_cost, nullptr);
}

TEST_F(FactorPluginTest, ATagRegisteredInCodeClashesAndNoneOfThePluginsTypesArrive) {
  FactorType mine = *registry_.Find("EDGE_TEST_SE2");
  mine.tag = "TEST_PLUGIN_B";
  ASSERT_TRUE(registry_.Register(mine).ok());
  initial_tags_ = registry_.Tags();
  ExpectLoadFails("good_plugin", "tag 'TEST_PLUGIN_B' is already registered (by 'test_se2')");
  EXPECT_EQ(registry_.Find("TEST_PLUGIN_A"), nullptr);
}

TEST_F(FactorPluginTest, MissingFile) {
  ExpectLoadFails("no_such_plugin", "cannot open plugin: ");
  const Status status = LoadFactorPlugin(PluginPath("no_such_plugin"), &registry_);
  EXPECT_THAT(status.message(), HasSubstr("No such file"));
}

TEST_F(FactorPluginTest, ABareNameIsAFileNotALibrarySearch) {
  // dlopen("libm.so.6") would find the system's libm on the library path.
  const Status status = LoadFactorPlugin("libm.so.6", &registry_);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), StartsWith("libm.so.6: cannot open plugin: ./libm.so.6"));
}

TEST_F(FactorPluginTest, NotASharedLibrary) {
  const testing::ScratchDir scratch;
  const std::string text_file = scratch.File("text.so");
  ASSERT_TRUE(WriteFileAtomically(text_file, "VERTEX_SE2 0 0 0 0\n").ok());
  const Status status = LoadFactorPlugin(text_file, &registry_);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(),
              StartsWith(text_file + ": not a loadable shared library: no ELF header"));
  EXPECT_EQ(registry_.Tags(), initial_tags_);
}

// dlopen of a shared library cut short maps segments past the end of the file and dies with
// SIGBUS on touching them; the check refuses it first.
TEST_F(FactorPluginTest, TruncatedSharedLibraryIsRefusedNotLoaded) {
  std::ifstream good(PluginPath("good_plugin"), std::ios::binary);
  ASSERT_TRUE(good) << PluginPath("good_plugin");
  std::string head(4096, '\0');
  ASSERT_TRUE(good.read(head.data(), static_cast<std::streamsize>(head.size())));
  const testing::ScratchDir scratch;
  const std::string truncated = scratch.File("truncated.so");
  ASSERT_TRUE(WriteFileAtomically(truncated, head).ok());
  const Status status = LoadFactorPlugin(truncated, &registry_);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(
      status.message(),
      StartsWith(truncated + ": not a loadable shared library: truncated: loadable segment"));
  EXPECT_EQ(registry_.Tags(), initial_tags_);
}

TEST_F(FactorPluginTest, DirectoryIsRefused) {
  const testing::ScratchDir scratch;
  const Status status = LoadFactorPlugin(scratch.File(""), &registry_);
  EXPECT_THAT(status.message(), HasSubstr("not a loadable shared library: not a regular file"));
}

TEST_F(FactorPluginTest, MissingEntryPoint) {
  ExpectLoadFails("no_entry_point_plugin", "no entry point 'cairn_factor_plugin'");
}

TEST_F(FactorPluginTest, AbiVersionMismatch) {
  ExpectLoadFails("newer_abi_plugin",
                  "plugin ABI version " + std::to_string(kFactorPluginAbiVersion + 1) +
                      ", this cairn has " + std::to_string(kFactorPluginAbiVersion));
}

TEST_F(FactorPluginTest, TypeSizeMismatch) {
  ExpectLoadFails("other_headers_plugin", "built against different cairn headers");
}

TEST_F(FactorPluginTest, VariableTypeSizeMismatch) {
  ExpectLoadFails("other_variable_headers_plugin", "built against different cairn headers");
}

TEST_F(FactorPluginTest, LoadingAVariablePluginTwiceChangesNothing) {
  ASSERT_TRUE(LoadFactorPlugin(PluginPath("variable_plugin"), &registry_).ok());
  const std::vector<std::string> variables = registry_.VariableTags();
  initial_tags_ = registry_.Tags();
  ExpectLoadFails("variable_plugin", "is already registered");
  EXPECT_EQ(registry_.VariableTags(), variables);
}

TEST_F(FactorPluginTest, FailingRegistrationRegistersNothing) {
  ExpectLoadFails("failing_plugin",
                  "plugin 'failing' failed to register its factors: no calibration file");
  EXPECT_EQ(registry_.Find("TEST_PLUGIN_FIRST"), nullptr);
}

TEST_F(FactorPluginTest, ThrowingRegistrationIsAStatus) {
  ExpectLoadFails("throwing_plugin",
                  "plugin 'throwing' failed to register its factors: threw out of coffee");
}

TEST_F(FactorPluginTest, RegisteringNothingIsAnError) {
  ExpectLoadFails("empty_plugin", "plugin 'empty' registered no factor type");
}

TEST_F(FactorPluginTest, ListsLoadInOrderAndStopAtTheFirstFailure) {
  EXPECT_TRUE(LoadFactorPlugins("", &registry_).ok());
  EXPECT_EQ(registry_.Tags(), initial_tags_);
  // The list is checked before anything is loaded.
  const Status empty_item = LoadFactorPlugins(PluginPath("good_plugin") + ",,x.so", &registry_);
  EXPECT_THAT(empty_item.message(), HasSubstr("empty plugin path in the list"));
  EXPECT_EQ(registry_.Tags(), initial_tags_);
  // The good plugin, then the missing one: the first stays registered.
  const Status missing =
      LoadFactorPlugins(PluginPath("good_plugin") + "," + PluginPath("no_such_plugin"), &registry_);
  EXPECT_THAT(missing.message(), StartsWith(PluginPath("no_such_plugin") + ": cannot open plugin"));
  EXPECT_NE(registry_.Find("TEST_PLUGIN_A"), nullptr);
}

#else  // !CAIRN_TEST_PLUGIN_DIR

TEST(FactorPluginTest, NeedsSharedLibraries) {
  GTEST_SKIP() << "built with CAIRN_SHARED_LIBS=OFF: no plugins";
}

#endif  // CAIRN_TEST_PLUGIN_DIR

}  // namespace
}  // namespace cairn
