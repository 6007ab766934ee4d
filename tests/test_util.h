// Shared helpers of cairn's tests that need cairn::core alone: registries, reading and writing
// inline g2o text, factors made in code, the public datasets and the committed graphs, name
// parsers, random poses and information matrices, g2o's error computed independently of cairn
// (plain Eigen isometries), chi2 from the factors' costs, and a scratch directory. What needs the
// modules above core is beside it: the built-in factors (builtin_test_util.h) and simulated graphs
// (simulation_test_util.h).
#ifndef CAIRN_TESTS_TEST_UTIL_H_
#define CAIRN_TESTS_TEST_UTIL_H_

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/core/factor_registry.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#ifndef CAIRN_DATA_DIR
#define CAIRN_DATA_DIR "../shared/datasets"
#endif

namespace cairn::testing {

// A registry holding what `register_types` registers (the built-ins, a test's own types), for a
// test program to keep; a registration that fails fails the test.
inline const FactorRegistry* NewRegistry(Status (*register_types)(FactorRegistry*)) {
  auto* registry = new FactorRegistry;
  const Status status = register_types(registry);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return registry;
}

// Expects `status` to be an error of `code` whose message holds `expected` (the message is shown
// when it does not).
inline void ExpectError(const Status& status, Status::Code code, const std::string& expected) {
  EXPECT_EQ(status.code(), code);
  EXPECT_NE(status.message().find(expected), std::string::npos) << status.message();
}

// Reads g2o (or TORO) text given inline. `name` stands for the file name in messages and
// decides nothing else (the format is given explicitly).
inline Status ReadText(const std::string& text, PoseGraph* graph, ReadReport* report = nullptr,
                       const ReadOptions& options = ReadOptions(),
                       GraphFormat format = GraphFormat::kG2o,
                       const std::string& name = "inline.g2o") {
  std::istringstream in(text);
  return ReadGraphFromStream(in, name, format, options, graph, report);
}

// Whether inline g2o `text` reads into `graph` (its report into `report` if not null), for
// ASSERT_TRUE / EXPECT_TRUE: a failure says the reader's message.
inline ::testing::AssertionResult ReadsInto(const std::string& text, PoseGraph* graph,
                                            ReadReport* report = nullptr) {
  const Status status = ReadText(text, graph, report);
  if (status.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << status.ToString();
}

// Reads inline g2o `text` into `graph` with `options`, and returns what the reader reports; a
// text that does not read fails the test.
inline ReadReport ReadTextOrFail(const std::string& text, PoseGraph* graph,
                                 const ReadOptions& options = ReadOptions()) {
  ReadReport report;
  const Status status = ReadText(text, graph, &report, options);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return report;
}

// Expects `text` (in `format`, called `name` in messages) not to read into a graph over
// `registry`: the message names `where` ("bad.g2o:3: EDGE_SE2") and `why`, and the graph is left
// empty.
inline void ExpectReadFails(const FactorRegistry& registry, const std::string& text,
                            const std::string& where, const std::string& why,
                            GraphFormat format = GraphFormat::kG2o,
                            const std::string& name = "bad.g2o") {
  PoseGraph graph(&registry);
  const Status status = ReadText(text, &graph, nullptr, ReadOptions(), format, name);
  ASSERT_FALSE(status.ok()) << text;
  EXPECT_THAT(status.message(), ::testing::HasSubstr(where)) << text;
  EXPECT_THAT(status.message(), ::testing::HasSubstr(why)) << text;
  EXPECT_TRUE(graph.vertices().empty());
  EXPECT_TRUE(graph.factors().empty());
}

// The g2o text of `graph`, as WriteG2oToStream writes it.
inline std::string G2oText(const PoseGraph& graph) {
  std::ostringstream out;
  WriteG2oToStream(graph, out);
  return out.str();
}

// The lines of `text`, without their line ends.
// The whole text of the file at `path` ("" when it cannot be read).
inline std::string ReadFileText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

inline std::string DataPath(const std::string& file) {
  return std::string(CAIRN_DATA_DIR) + "/" + file;
}

#ifndef CAIRN_TEST_GRAPHS_DIR
#define CAIRN_TEST_GRAPHS_DIR "tests/graphs"
#endif

// A small graph committed in tests/graphs/ (landmarks_se2.g2o, landmarks_se3.g2o).
inline std::string TestGraphPath(const std::string& file) {
  return std::string(CAIRN_TEST_GRAPHS_DIR) + "/" + file;
}

// Reads the public dataset `file` (in CAIRN_DATA_DIR) into `graph` (a PoseGraph*, format from
// the extension): skips the calling test when the file is not there, fails it when it does not
// read.
#define CAIRN_READ_DATASET_OR_SKIP(file, graph)                                                   \
  do {                                                                                            \
    const std::string cairn_dataset_path = ::cairn::testing::DataPath(file);                      \
    const ::cairn::Status cairn_dataset_read = ::cairn::ReadGraph(                                \
        cairn_dataset_path, ::cairn::GraphFormat::kAuto, ::cairn::ReadOptions(), graph, nullptr); \
    if (cairn_dataset_read.code() == ::cairn::Status::Code::kNotFound) {                          \
      GTEST_SKIP() << cairn_dataset_path << " not found";                                         \
    }                                                                                             \
    ASSERT_TRUE(cairn_dataset_read.ok()) << cairn_dataset_read.ToString();                        \
  } while (false)

// Expects a library name parser (ParseGraphFormat, ParseAlignmentType, ...) to read each name
// as the value beside it.
template <typename T>
void ExpectParses(Status (*parse)(const std::string&, T*),
                  const std::vector<std::pair<std::string, T>>& names) {
  for (const auto& [name, expected] : names) {
    T value{};
    const Status status = parse(name, &value);
    EXPECT_TRUE(status.ok()) << name << ": " << status.ToString();
    EXPECT_EQ(value, expected) << name;
  }
}

// Expects a library format resolver (ResolveGraphFormat, ResolveTrajectoryFormat) to resolve
// each path with the format asked for (kAuto: from the extension) to the one beside them.
template <typename T>
void ExpectResolves(Status (*resolve)(const std::string&, T, T*),
                    const std::vector<std::tuple<std::string, T, T>>& cases) {
  for (const auto& [path, asked, expected] : cases) {
    T resolved{};
    const Status status = resolve(path, asked, &resolved);
    EXPECT_TRUE(status.ok()) << path << ": " << status.ToString();
    EXPECT_EQ(resolved, expected) << path;
  }
}

// Expects a format resolver to refuse to guess (kAuto) the format of `path`, with a message
// holding `expected`.
template <typename T>
void ExpectCannotResolve(Status (*resolve)(const std::string&, T, T*), const std::string& path,
                         const std::string& expected) {
  T resolved{};
  const Status status = resolve(path, T::kAuto, &resolved);
  EXPECT_FALSE(status.ok()) << path;
  EXPECT_THAT(status.message(), ::testing::HasSubstr(expected));
}

// Expects every value of `values` to read back from its name, and the name `bad` to be rejected
// with a message naming it and the output left as it was.
template <typename T>
void ExpectNamesRoundTrip(Status (*parse)(const std::string&, T*), const char* (*name)(T),
                          const std::vector<T>& values, const std::string& bad) {
  for (const T value : values) {
    T parsed = values.front() == value ? values.back() : values.front();
    const Status status = parse(name(value), &parsed);
    EXPECT_TRUE(status.ok()) << name(value) << ": " << status.ToString();
    EXPECT_EQ(parsed, value) << name(value);
  }
  T parsed = values.back();
  const Status status = parse(bad, &parsed);
  EXPECT_FALSE(status.ok()) << bad;
  EXPECT_NE(status.message().find(bad), std::string::npos) << status.message();
  EXPECT_EQ(parsed, values.back());
}

// ---------------------------------------------------------------------------------------------
// Random states.

using Matrix6d = Eigen::Matrix<double, 6, 6>;  // an SE3 factor's information
using Vector6d = Eigen::Matrix<double, 6, 1>;  // an SE3 factor's error

// Runs check(&rng, trial) for trial = 0 .. trials - 1 under SCOPED_TRACE("trial <n>"), every
// trial drawing from one generator seeded `seed`: the random-state loop of the cost tests. A
// fatal assertion in `check` ends its trial only.
template <typename Check>
void ForEachTrial(unsigned seed, int trials, const Check& check) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    check(&rng, trial);
  }
}

inline double Uniform(std::mt19937* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

inline Eigen::Quaterniond RandomQuaternion(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  return q.normalized();  // either sign of w
}

// A random symmetric positive-definite matrix with sizeable off-diagonal entries, entries of
// order `scale`.
inline Eigen::MatrixXd RandomInformation(int n, std::mt19937* rng, double scale = 1.0) {
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = Uniform(rng, -1.0, 1.0);
  }
  Eigen::MatrixXd information = a.transpose() * a + 0.5 * Eigen::MatrixXd::Identity(n, n);
  information = 0.5 * (information + information.transpose());
  return scale * information;
}

// ---------------------------------------------------------------------------------------------
// g2o's error, computed with Eigen isometries only (independent of cairn's pose code).

inline Eigen::Isometry2d Isometry2(const double* xyt) {
  return Eigen::Translation2d(xyt[0], xyt[1]) * Eigen::Rotation2Dd(xyt[2]);
}

inline Eigen::Isometry3d Isometry3(const double* xyzq) {
  const Eigen::Quaterniond q(xyzq[6], xyzq[3], xyzq[4], xyzq[5]);
  return Eigen::Translation3d(xyzq[0], xyzq[1], xyzq[2]) * q.normalized();
}

// e = [t, wrap(theta)] of Z^-1 * (Xa^-1 * Xb).
inline Eigen::Vector3d G2oErrorSE2(const double* a, const double* b, const double* z) {
  const Eigen::Isometry2d d = Isometry2(z).inverse() * (Isometry2(a).inverse() * Isometry2(b));
  const Eigen::Matrix2d r = d.linear();
  return Eigen::Vector3d(d.translation().x(), d.translation().y(), std::atan2(r(1, 0), r(0, 0)));
}

// e = [t, q.vec()] of Z^-1 * (Xa^-1 * Xb), q taken with w >= 0.
inline Vector6d G2oErrorSE3(const double* a, const double* b, const double* z) {
  const Eigen::Isometry3d d = Isometry3(z).inverse() * (Isometry3(a).inverse() * Isometry3(b));
  Eigen::Quaterniond q(Eigen::Matrix3d(d.linear()));
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  Vector6d e;
  e << d.translation(), q.vec();
  return e;
}

// EDGE_SE2_XY: e = Xa^-1 p - z (the point in the pose's frame).
inline Eigen::Vector2d G2oErrorSE2XY(const double* pose, const double* point, const double* z) {
  return Isometry2(pose).inverse() * Eigen::Vector2d(point[0], point[1]) -
         Eigen::Vector2d(z[0], z[1]);
}

// EDGE_SE3_TRACKXYZ with the identity offset: e = Xa^-1 p - z.
inline Eigen::Vector3d G2oErrorSE3XYZ(const double* pose, const double* point, const double* z) {
  return Isometry3(pose).inverse() * Eigen::Vector3d(point[0], point[1], point[2]) -
         Eigen::Vector3d(z[0], z[1], z[2]);
}

// chi2 = sum e^T Omega e over the graph's factors, computed from the graph's data with the
// functions above (the built-in relative-pose and point-observation tags only).
inline double IndependentChi2(const PoseGraph& graph) {
  double chi2 = 0.0;
  for (const Factor& factor : graph.factors()) {
    const double* a = graph.FindVertex(factor.vertices[0])->estimate.data();
    const double* b = graph.FindVertex(factor.vertices[1])->estimate.data();
    if (factor.tag == "EDGE_SE2") {
      const Eigen::Vector3d e = G2oErrorSE2(a, b, factor.measurement.data());
      chi2 += e.dot(factor.information * e);
    } else if (factor.tag == "EDGE_SE3:QUAT") {
      const Vector6d e = G2oErrorSE3(a, b, factor.measurement.data());
      chi2 += e.dot(factor.information * e);
    } else if (factor.tag == "EDGE_SE2_XY") {
      const Eigen::Vector2d e = G2oErrorSE2XY(a, b, factor.measurement.data());
      chi2 += e.dot(factor.information * e);
    } else if (factor.tag == "EDGE_SE3_TRACKXYZ") {
      const Eigen::Vector3d e = G2oErrorSE3XYZ(a, b, factor.measurement.data());
      chi2 += e.dot(factor.information * e);
    } else {
      ADD_FAILURE() << "IndependentChi2: unexpected tag " << factor.tag;
    }
  }
  return chi2;
}

// chi2 as the factors' own costs give it: each factor's FactorType::make_cost evaluated at the
// estimates, its squared residuals summed (robust kernels not applied). What solvers' ComputeChi2
// computes, for the tests below solvers; a cost that is missing, fails or is not finite fails the
// test.
inline double CostChi2(const PoseGraph& graph) {
  double chi2 = 0.0;
  std::vector<const double*> blocks;
  for (const Factor& factor : graph.factors()) {
    const FactorType* type = graph.registry().Find(factor.tag);
    const std::unique_ptr<ceres::CostFunction> cost =
        type == nullptr ? nullptr : type->make_cost(factor);
    if (cost == nullptr) {
      ADD_FAILURE() << "CostChi2: no cost for " << factor.tag;
      continue;
    }
    blocks.clear();
    for (VertexId id : factor.vertices) blocks.push_back(graph.FindVertex(id)->estimate.data());
    std::vector<double> residual(cost->num_residuals(), std::numeric_limits<double>::quiet_NaN());
    if (!cost->Evaluate(blocks.data(), residual.data(), nullptr)) {
      ADD_FAILURE() << "CostChi2: evaluating " << factor.tag << " failed";
    }
    for (double r : residual) {
      if (!std::isfinite(r)) ADD_FAILURE() << "CostChi2: " << factor.tag << " residual " << r;
      chi2 += r * r;
    }
  }
  return chi2;
}

// ---------------------------------------------------------------------------------------------
// A fresh directory under the test temp dir, removed with everything in it on destruction.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = ::testing::TempDir() + "cairn_test_XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    const char* made = ::mkdtemp(buffer.data());
    EXPECT_NE(made, nullptr) << "mkdtemp failed for " << pattern;
    path_ = made != nullptr ? std::string(made) : std::string();
  }
  ~ScratchDir() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }
  // Names of the directory's entries, sorted.
  std::vector<std::string> List() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::string path_;
};

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_TEST_UTIL_H_
