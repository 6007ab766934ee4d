#ifndef CAIRN_CORE_FACTOR_H_
#define CAIRN_CORE_FACTOR_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/vertex.h"

namespace cairn {

// One measurement in the graph. Its behaviour (error, cost function, file line) belongs to the
// FactorType registered under `tag`; the factor itself is plain data.
struct Factor {
  std::string tag;                  // file tag of its FactorType, e.g. "EDGE_SE3:QUAT"
  std::vector<VertexId> vertices;   // in the order the FactorType's vertex_kinds declares
  std::vector<double> measurement;  // layout defined by the FactorType (measurement_size values)
  // Symmetric positive definite, error_size x error_size, in the factor's error coordinates.
  Eigen::MatrixXd information;
  // The file line this factor came from, if any; written back verbatim (factors never change).
  std::string source_text;
};

}  // namespace cairn

#endif  // CAIRN_CORE_FACTOR_H_
