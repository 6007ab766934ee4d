#ifndef CAIRN_CORE_FACTOR_H_
#define CAIRN_CORE_FACTOR_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/robust_kernel.h"
#include "cairn/core/vertex.h"

namespace cairn {

// One measurement in the graph. Its behaviour (error, cost function, file line) belongs to the
// FactorType registered under `tag`; the factor itself is plain data.
struct Factor {
  std::string tag;                  // file tag of its FactorType, e.g. "EDGE_SE3:QUAT"
  std::vector<VertexId> vertices;   // in the order the FactorType's vertex_types declares
  std::vector<double> measurement;  // layout defined by the FactorType (measurement_size values)
  // Symmetric positive definite, error_size x error_size, in the factor's error coordinates.
  Eigen::MatrixXd information;
  // The file line this factor came from, if any; written back verbatim (the measurement never
  // changes).
  std::string source_text;
  // Applied to this factor's chi2 in the optimizer; not part of the file line (g2o has none).
  RobustKernel robust;
};

// A factor of type `tag` (its vertices, measurement and information, no robust kernel), not yet
// checked: PoseGraph::AddFactor and IncrementalOptimizer::AddFactor check it.
Factor MakeFactor(std::string tag, std::vector<VertexId> vertices, std::vector<double> measurement,
                  Eigen::MatrixXd information);

// Odometry: a binary factor between consecutive ids (|id_1 - id_0| == 1); loop closure: any
// other binary factor.
enum class EdgeKind { kOdometry, kLoopClosure };
bool IsBinaryFactor(const Factor& factor);
EdgeKind ClassifyEdge(const Factor& factor);  // factor must be binary

}  // namespace cairn

#endif  // CAIRN_CORE_FACTOR_H_
