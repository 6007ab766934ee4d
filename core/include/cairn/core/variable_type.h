#ifndef CAIRN_CORE_VARIABLE_TYPE_H_
#define CAIRN_CORE_VARIABLE_TYPE_H_

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <ceres/manifold.h>

#include "cairn/core/status.h"

namespace cairn {

// Everything cairn needs to know about one kind of vertex (a variable of the problem). Built-ins
// (the poses VERTEX_SE2 / VERTEX_SE3:QUAT, the points VERTEX_XY / VERTEX_TRACKXYZ) and a user's
// own variables are registered the same way, in the FactorRegistry that holds the factor types
// (FactorRegistry::Register).
//
// File line layout, unless `parse`/`write` are given:
//   TAG id v_1 ... v_n      n = ambient_size, the estimate's values in order
struct VariableType {
  std::string name;  // human-readable, used in messages ("needs an SE2 vertex"), e.g. "SE2"
  // File tag, e.g. "VERTEX_SE2"; unique among a registry's variable and factor tags.
  std::string tag;
  int ambient_size =
      0;  // values in the estimate = the Ceres parameter block, 1..kMaxVertexAmbientSize
  int tangent_size = 0;  // degrees of freedom, 1..ambient_size

  // The parameter block's Ceres manifold (ambient_size / tangent_size as above); null for a
  // Euclidean variable (then tangent_size == ambient_size). Its methods are const and it is
  // shared by every problem built on the registry, so it must keep no state.
  std::shared_ptr<ceres::Manifold> manifold;
  // The estimate a vertex gets when a file has factors but no vertex lines (before the spanning
  // tree places it): ambient_size values, e.g. the identity pose; empty means all zeros.
  std::vector<double> identity;

  // Optional. Normalizes a finite estimate in place (e.g. renormalizes a quaternion) or rejects
  // it; NormalizeEstimate calls it. The message should not carry a location.
  std::function<Status(double* estimate)> normalize;

  // Optional overrides of the default file layout: the values after the id (`fields`) into the
  // ambient estimate, and back (the text after the id, without a leading space).
  std::function<Status(const std::vector<std::string_view>& fields, double* estimate)> parse;
  std::function<std::string(const double* estimate)> write;

  // Optional, group-like variables (poses): a_b = a * b and a_inverse = a^-1 in the ambient
  // layout. With them a factor type marked relative_pose that has no predict functions of its
  // own still builds a spanning-tree initial guess (InitializeFromSpanningTree): X_1 = X_0 * Z,
  // X_0 = X_1 * Z^-1.
  std::function<void(const double* a, const double* b, double* a_b)> compose;
  std::function<void(const double* a, double* a_inverse)> inverse;

  // Holding one vertex of this type constant removes a connected graph's whole gauge freedom (a
  // pose; a point leaves the rotation about it free). The optimizer's gauge vertex and the
  // spanning tree's root are a component's lowest id among such vertices (else its lowest id).
  bool holds_gauge = false;
};

// A Euclidean variable of `dimension` values called `name`, tagged `tag`: no manifold, tangent_size
// = ambient_size = dimension, the origin as identity; every other field keeps its default (a
// group-like one sets compose, inverse and holds_gauge afterwards).
VariableType EuclideanVariableType(std::string name, std::string tag, int dimension);

// What every estimate given to a PoseGraph goes through (AddVertex, SetEstimate), so also every
// vertex line read: fails unless the first ambient_size values are finite, then applies
// type.normalize (the built-in SE3 pose renormalizes its quaternion unless it is unit to
// rounding already, and rejects a zero one). Messages carry no location.
Status NormalizeEstimate(const VariableType& type, double* estimate);

// The default file layout of `type` (see VariableType): the values after the id into
// `estimate` (ambient_size finite numbers), or which field is wrong.
Status ParseVariableFields(const VariableType& type, const std::vector<std::string_view>& fields,
                           double* estimate);
// The values after the id in the default layout, shortest exact number formatting.
std::string WriteVariableFields(const VariableType& type, const double* estimate);

}  // namespace cairn

#endif  // CAIRN_CORE_VARIABLE_TYPE_H_
