#include "benchmarks/graph_ate.h"

namespace cairn {
namespace internal {

Status GraphAte(const PoseGraph& estimate, const PoseGraph& reference, AlignmentType alignment,
                AteResult* ate, std::vector<PosePair>* pairs) {
  std::vector<PosePair> own;
  std::vector<PosePair>* paired = pairs != nullptr ? pairs : &own;
  CAIRN_RETURN_IF_ERROR(
      AssociateById(TrajectoryFromGraph(estimate), TrajectoryFromGraph(reference), paired));
  return ComputeAte(*paired, alignment, ate);
}

Status GraphAteRmse(const PoseGraph& estimate, const PoseGraph& reference, AlignmentType alignment,
                    double* rmse) {
  AteResult ate;
  CAIRN_RETURN_IF_ERROR(GraphAte(estimate, reference, alignment, &ate));
  *rmse = ate.statistics.rmse;
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
