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
#include "cairn/core/vertex.h"

namespace cairn {

// Everything cairn needs to know about one kind of factor. Built-ins and a user's own factors are
// registered the same way (see RegisterBuiltinFactors and examples/custom_factor).
//
// File line layout, unless `parse`/`write` are given:
//   TAG id_1 ... id_n  m_1 ... m_k  upper triangle of the information, row by row
// with n = vertex_kinds.size(), k = measurement_size and error_size*(error_size+1)/2 entries.
struct FactorType {
  std::string name;                      // human-readable, e.g. "relative_pose_se2"
  std::string tag;                       // file tag, e.g. "EDGE_SE2"; unique in a registry
  std::vector<VertexKind> vertex_kinds;  // kinds of the connected vertices, in order
  int measurement_size = 0;              // number of measurement values
  int error_size = 0;                    // dimension of the error = size of the information
  // True for factors that pin the graph to a global frame (absolute priors): a component with
  // one has no vertex held constant for gauge (but see position_only).
  bool is_absolute = false;
  // For unary absolute factors that pin only their vertex's position, not its rotation (GPS, a
  // localizer's position fix: EDGE_PRIOR_SE2_XY, EDGE_SE3_XYZ_PRIOR). One such prior leaves the
  // rotation about it free, so they anchor a component only on at least 2 distinct vertices
  // (SE2) or 3 (SE3); with fewer, only the gauge vertex's rotation is held (see Optimize).
  bool position_only = false;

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
  // (and back), used to build an initial guess by composing along a spanning tree.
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

// A plain object holding the known factor types by tag. No global instance: make one, call
// RegisterBuiltinFactors(&registry), add your own, and hand it to the graph.
class FactorRegistry {
 public:
  // Fails on an empty, duplicate or reserved tag (VERTEX_SE2, VERTEX_SE3:QUAT, FIX,
  // PARAMS_SE3OFFSET, anything with whitespace or starting with '#'), a missing make_cost, no
  // vertex kinds, sizes out of the bounds above, or position_only / predict_absolute on a type
  // that is not unary and absolute. Whether make_cost's cost matches the sizes is checked when it is built.
  Status Register(FactorType type);
  // Moves every type of `other` (already validated by its Register) into this registry. If one
  // of its tags is registered here already, fails naming it and changes neither registry, so
  // a set of types (e.g. a plugin's, see LoadFactorPlugin) arrives entirely or not at all.
  Status MergeFrom(FactorRegistry* other);
  const FactorType* Find(std::string_view tag) const;
  std::vector<std::string> Tags() const;

 private:
  std::map<std::string, FactorType, std::less<>> types_;
};

// The default file layout of `type` (see FactorType): parses the fields after the tag into
// `factor` (tag, vertices, measurement, information) or says which field is wrong.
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
