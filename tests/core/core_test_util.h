// The types the core's tests build graphs from, so that they link cairn::core alone: a registry
// of test-only types in place of the built-in ones (cairn::factors, whose own behaviour is tested
// in tests/factors/).
//   VERTEX_SE2 [x y theta], VERTEX_SE3:QUAT [x y z qx qy qz qw]: the core's pose tags
//     (vertex.h). The planar pose composes through Eigen isometries; the spatial one lives on
//     core's SE3Manifold, starts as the identity in an edges-only file and has its quaternion made
//     unit (simply: divided by its norm; a zero one is refused), not composed.
//   VERTEX_TEST_POINT [x y]: a point, Euclidean, not holding the gauge.
//   EDGE_TEST_SE2 (3 values, 3x3 information), EDGE_TEST_SE3 (7 values, unit quaternion, 6x6):
//     the relative poses of the two poses; EDGE_TEST_SEEN (2 values, 2x2): a point seen from a
//     planar pose. Shapes only, with no cost: core builds no problem.
#ifndef CAIRN_TESTS_CORE_CORE_TEST_UTIL_H_
#define CAIRN_TESTS_CORE_CORE_TEST_UTIL_H_

#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/core/factor_registry.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/status.h"
#include "cairn/core/variable_type.h"
#include "cairn/core/vertex.h"
#include "gtest/gtest.h"
#include "plugins/test_plugin.h"
#include "test_util.h"

namespace cairn::testing {

inline constexpr char kTestPointTag[] = "VERTEX_TEST_POINT";

// Makes the quaternion [qx qy qz qw] at `q` unit, or refuses a zero one.
inline Status MakeUnitQuaternion(double* q) {
  Eigen::Map<Eigen::Vector4d> coefficients(q);
  const double norm = coefficients.norm();
  if (norm == 0.0) return Status::InvalidArgument("quaternion is zero");
  coefficients /= norm;
  return Status::Ok();
}

// [x y theta] of a planar isometry.
inline void PlanarPoseOf(const Eigen::Isometry2d& isometry, double* xyt) {
  xyt[0] = isometry.translation().x();
  xyt[1] = isometry.translation().y();
  xyt[2] = Eigen::Rotation2Dd(isometry.linear()).angle();
}

// a * b and a^-1 of planar poses [x y theta], through Eigen isometries (not cairn's SE2).
inline void ComposePlanarPoses(const double* a, const double* b, double* a_b) {
  PlanarPoseOf(Isometry2(a) * Isometry2(b), a_b);
}
inline void InvertPlanarPose(const double* a, double* a_inverse) {
  PlanarPoseOf(Isometry2(a).inverse(), a_inverse);
}

inline VariableType TestPoseSE2Type() {
  VariableType type;
  type.name = VertexKindName(VertexKind::kSE2);
  type.tag = kVertexSE2Tag;
  type.ambient_size = type.tangent_size = 3;
  type.compose = ComposePlanarPoses;
  type.inverse = InvertPlanarPose;
  type.holds_gauge = true;
  return type;
}

inline VariableType TestPoseSE3Type() {
  VariableType type;
  type.name = VertexKindName(VertexKind::kSE3);
  type.tag = kVertexSE3Tag;
  type.ambient_size = 7;
  type.tangent_size = 6;
  type.manifold = std::make_shared<SE3Manifold>();
  type.identity = {0, 0, 0, 0, 0, 0, 1};  // of a vertex made for an edges-only file
  type.normalize = [](double* estimate) { return MakeUnitQuaternion(estimate + 3); };
  type.holds_gauge = true;
  return type;
}

inline VariableType TestPointType() {
  VariableType type;
  type.name = "point";
  type.tag = kTestPointTag;
  type.ambient_size = type.tangent_size = 2;
  return type;
}

// The types above into `registry`.
inline Status RegisterCoreTestTypes(FactorRegistry* registry) {
  for (VariableType variable : {TestPoseSE2Type(), TestPoseSE3Type(), TestPointType()}) {
    CAIRN_RETURN_IF_ERROR(registry->Register(std::move(variable)));
  }
  FactorType se2 = cairn_test_plugins::ShapeOnly("test_se2", "EDGE_TEST_SE2",
                                                 {kVertexSE2Tag, kVertexSE2Tag}, 3, 3);
  se2.relative_pose = true;
  FactorType se3 = cairn_test_plugins::ShapeOnly("test_se3", "EDGE_TEST_SE3",
                                                 {kVertexSE3Tag, kVertexSE3Tag}, 7, 6);
  se3.relative_pose = true;
  se3.normalize_measurement = [](std::vector<double>* z) {
    return MakeUnitQuaternion(z->data() + 3);
  };
  for (FactorType factor : {se2, se3,
                            cairn_test_plugins::ShapeOnly("test_seen", "EDGE_TEST_SEEN",
                                                          {kVertexSE2Tag, kTestPointTag}, 2, 2)}) {
    CAIRN_RETURN_IF_ERROR(registry->Register(std::move(factor)));
  }
  return Status::Ok();
}

// A registry holding the types above, alive for the whole test program.
inline const FactorRegistry& CoreTestRegistry() {
  static const FactorRegistry* registry = NewRegistry(RegisterCoreTestTypes);
  return *registry;
}

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_CORE_CORE_TEST_UTIL_H_
