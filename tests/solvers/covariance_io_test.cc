// WriteCovariancesJson: every block, its kind and gauge flag, the schema version and convergence,
// in the documented layout.
#include "cairn/solvers/covariance_io.h"

#include <fstream>
#include <iterator>

#include "cairn/version.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

TEST(CovarianceIoTest, JsonHoldsEveryBlock) {
  VertexCovariance a, b;
  a.id = 3;
  a.kind = VertexKind::kSE2;
  a.covariance = Eigen::Matrix3d::Identity() * 0.25;
  b.id = 4;
  b.kind = VertexKind::kSE3;
  b.gauge = true;
  b.covariance = Eigen::MatrixXd::Zero(6, 6);
  testing::ScratchDir dir;
  const std::string path = dir.File("covariances.json");
  ASSERT_TRUE(WriteCovariancesJson({a, b}, {}, /*converged=*/false, path).ok());
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("\"id\": 3, \"kind\": \"SE2\", \"gauge\": false, \"covariance\": "
                              "[[0.25, 0, 0], [0, 0.25, 0], [0, 0, 0.25]]"));
  EXPECT_THAT(text, HasSubstr("\"id\": 4, \"kind\": \"SE3\", \"gauge\": true"));
  EXPECT_THAT(text,
              HasSubstr("\"convention\": \"world-frame pose perturbation: SE2 [dx dy dtheta], "
                        "SE3 [dx dy dz dphi_x dphi_y dphi_z] with R_true = Exp(dphi) R; "
                        "metres, radians; relative to the gauge\",\n"));
  EXPECT_THAT(text,
              HasSubstr("{\n  \"schema_version\": " + std::to_string(CAIRN_JSON_SCHEMA_VERSION) +
                        ",\n  \"converged\": false,"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("\"pairs\"")));
}

}  // namespace
}  // namespace cairn
