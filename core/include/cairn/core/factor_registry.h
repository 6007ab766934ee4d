#ifndef CAIRN_CORE_FACTOR_REGISTRY_H_
#define CAIRN_CORE_FACTOR_REGISTRY_H_

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <ceres/cost_function.h>

#include "cairn/core/factor.h"
#include "cairn/core/status.h"
#include "cairn/core/variable_type.h"
#include "cairn/core/vertex.h"

namespace cairn {

// Everything cairn needs to know about one kind of factor. Built-ins and a user's own factors are
// registered the same way (see RegisterBuiltinFactors and examples/custom_factor).
//
// File line layout, unless `parse`/`write` are given:
//   TAG id_1 ... id_n  [offset_id]  m_1 ... m_k  upper triangle of the information, row by row
// with n = vertex_types.size(), k = measurement_size and error_size*(error_size+1)/2 entries;
// offset_id only with carries_se3_offset.
struct FactorType {
  std::string name;  // human-readable, e.g. "relative_pose_se2"
  std::string tag;  // file tag, e.g. "EDGE_SE2"; unique among a registry's factor and variable tags
  // Tags of the connected vertices' variable types, in order, e.g. {"VERTEX_SE2", "VERTEX_XY"}.
  // They need not be registered before the factor type (a plugin's factors on the built-in
  // poses); a factor is checked against them when it is added to a graph.
  std::vector<std::string> vertex_types;
  int measurement_size = 0;  // number of measurement values
  int error_size = 0;        // dimension of the error = size of the information
  // True for factors that pin the graph to a global frame (absolute priors): a component with
  // one has no vertex held constant for gauge (but see position_only).
  bool is_absolute = false;
  // For unary absolute factors that pin only their vertex's position, not its rotation (GPS, a
  // localizer's position fix: EDGE_PRIOR_SE2_XY, EDGE_SE3_XYZ_PRIOR); error_size is the
  // position's dimension. One such prior leaves the rotation about it free, so they anchor a
  // component only on at least error_size distinct vertices (2 in the plane, 3 in space); with
  // fewer, only the gauge vertex's rotation is held (see Optimize).
  bool position_only = false;
  // The relative pose between two vertices of one variable type (EDGE_SE2, EDGE_SE3:QUAT): the
  // measurement Z is vertex 1 seen from vertex 0 in the variable's ambient layout, the error is
  // g2o's on Z^-1 * X_0^-1 * X_1 (error_size = the variable's tangent size). The first one
  // registered for a variable type is the one readers of other formats find through the
  // registry (FindRelativePoseFactor; TORO's EDGE2 / EDGE3); the spanning tree composes along
  // any of them with the variable type's compose/inverse when it has no predict functions.
  bool relative_pose = false;
  // g2o's line carries an SE3 offset parameter id after the vertex ids (EDGE_SE3_PRIOR,
  // EDGE_SE3_XYZ_PRIOR, EDGE_SE3_TRACKXYZ). cairn has no sensor offsets: the default layout
  // reads the id, requires 0 (the g2o reader checks that PARAMS_SE3OFFSET 0 is the identity)
  // and writes 0, and a written file holding such a factor starts with the identity offset 0.
  bool carries_se3_offset = false;

  // Required. Cost with error_size residuals = upper Cholesky factor of information * error,
  // parameter blocks = the vertices' ambient blocks in order. So chi2 = sum of squared residuals.
  std::function<std::unique_ptr<ceres::CostFunction>(const Factor&)> make_cost;

  // Optional. Checks and normalizes a parsed or user-built measurement (e.g. renormalizes a
  // quaternion, rejects a zero one). The message should not carry a location.
  std::function<Status(std::vector<double>* measurement)> normalize_measurement;

  // Optional overrides of the default file layout. `fields` are the tokens after the tag.
  std::function<Status(const std::vector<std::string_view>& fields, Factor* factor)> parse;
  std::function<std::string(const Factor& factor)> write;  // tokens after the tag

  // Optional, binary factors only: the estimate of vertices[1] predicted from vertices[0]
  // (and back), used to build an initial guess by composing along a spanning tree. Either may
  // be missing: a landmark observation predicts the point from the pose, not the pose back.
  std::function<void(const Factor&, const double* from, double* to)> predict_forward;
  std::function<void(const Factor&, const double* to, double* from)> predict_backward;
  // Optional, unary absolute factors only: writes the pose the factor alone asks of its vertex
  // into `estimate` (ambient layout): the whole pose, or with position_only only the position
  // entries (the rotation left as it is). Used to move an initial guess onto the priors
  // (AlignToAbsolutePriors).
  std::function<void(const Factor&, double* estimate)> predict_absolute;
};

// Bounds FactorRegistry::Register enforces.
constexpr int kMaxFactorErrorSize = 64;
constexpr int kMaxFactorMeasurementSize = 1024;
constexpr int kMaxFactorVertices = 16;

// A plain object holding the known factor types and variable types by tag. No global instance:
// make one, call RegisterBuiltinFactors(&registry), add your own, and hand it to the graph.
// Variable types live here too, not in a sibling registry: a graph, a reader and a plugin then
// take one object, and one tag namespace keeps every g2o line's tag unambiguous.
class FactorRegistry {
 public:
  // Fails on an empty, duplicate or reserved tag (VERTEX_SE2, VERTEX_SE3:QUAT, FIX,
  // PARAMS_SE3OFFSET, a registered variable tag, anything with whitespace or starting with
  // '#'), a missing make_cost, no vertex types, sizes out of the bounds above, position_only /
  // predict_absolute on a type that is not unary and absolute, or relative_pose on a type that
  // is not binary between two vertices of one variable type. Whether make_cost's cost matches the
  // sizes is checked when it is built.
  Status Register(FactorType type);
  // Fails on an empty, duplicate or reserved tag (FIX, PARAMS_SE3OFFSET, a registered factor
  // tag, whitespace, a '#' start), ambient_size out of 1..kMaxVertexAmbientSize, tangent_size out
  // of 1..ambient_size, a manifold of other sizes, none with tangent_size != ambient_size, an
  // identity of the wrong size or not finite, parse without write, or only one of compose and
  // inverse.
  Status Register(VariableType type);
  // Moves every type of `other` (already validated by its Register) into this registry. If one
  // of its tags is registered here already, fails naming it and changes neither registry, so a
  // set of types (e.g. a plugin's, see LoadFactorPlugin) arrives entirely or not at all.
  Status MergeFrom(FactorRegistry* other);
  const FactorType* Find(std::string_view tag) const;
  const VariableType* FindVariable(std::string_view tag) const;
  // The first relative_pose factor type registered between two vertices of the variable type
  // `variable_tag` (this registry's before a merged one's), or null.
  const FactorType* FindRelativePoseFactor(std::string_view variable_tag) const;
  std::vector<std::string> Tags() const;          // factor tags, sorted
  std::vector<std::string> VariableTags() const;  // variable tags, sorted

 private:
  std::map<std::string, FactorType, std::less<>> types_;
  std::map<std::string, VariableType, std::less<>> variables_;
  std::map<std::string, std::string, std::less<>> relative_pose_of_;  // variable tag -> factor tag
};

// The default file layout of `type` (see FactorType, also carries_se3_offset): parses the
// fields after the tag into `factor` (tag, vertices, measurement, information) or says which
// field is wrong.
Status ParseFactorFields(const FactorType& type, const std::vector<std::string_view>& fields,
                         Factor* factor);
// Parses the fields after `type`'s tag: its own `parse`, its result checked for shape (vertex
// count, information size), else the default layout. Used by every reader of factor lines.
Status ParseFactorLine(const FactorType& type, const std::vector<std::string_view>& fields,
                       Factor* factor);
// The fields after the tag in the default layout, shortest exact number formatting.
std::string WriteFactorFields(const FactorType& type, const Factor& factor);

}  // namespace cairn

#endif  // CAIRN_CORE_FACTOR_REGISTRY_H_
