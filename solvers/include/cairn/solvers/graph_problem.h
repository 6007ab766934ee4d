#ifndef CAIRN_SOLVERS_GRAPH_PROBLEM_H_
#define CAIRN_SOLVERS_GRAPH_PROBLEM_H_

#include <memory>
#include <vector>

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include "cairn/core/manifolds.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/core/status.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {
namespace internal {

// A user factor whose cost does not match its declared shape (residuals = error_size, one block
// per vertex of its variable type's ambient size) would CHECK-fail inside Ceres: InvalidArgument
// instead.
Status CheckCostShape(const FactorRegistry& registry, const FactorType& type,
                      const ceres::CostFunction& cost);

// The free (non-constant) parameter blocks of a built GraphProblem and which of them share a
// residual block: the block structure of J^T J.
struct FreeBlockStructure {
  std::vector<int> block_of_vertex;  // vertex index -> free block, -1 when constant or unused
  std::vector<double*> pointers;     // by free block, in vertex order
  std::vector<int> tangent_sizes;    // by free block
  std::vector<ceres::ResidualBlockId> residuals;
  // Per residual: each parameter's free block, -1 constant.
  std::vector<std::vector<int>> residual_blocks;
  std::vector<std::vector<int>> adjacency;  // by free block: the others it shares a residual with
};

// The ceres::Problem for a graph, over a contiguous copy of the estimates.
class GraphProblem {
 public:
  explicit GraphProblem(const PoseGraph& graph);

  // Adds every vertex with a factor and every factor; holds gauge vertices constant (and
  // reports them and the component count in `summary`). With `robust`, each factor's robust
  // kernel becomes its Ceres loss; without, every loss is the plain square, so the problem's
  // cost is chi2 / 2.
  // With `factor_weights` (one per factor, null: none), factor f's residuals are scaled by
  // sqrt(factor_weights[f]), read at every evaluation: a caller re-weights factors between
  // solves (GNC) by writing the array, which must outlive the problem.
  Status Build(bool robust, OptimizerSummary* summary, const double* factor_weights = nullptr);

  // Each factor's chi2 (its own information, without weight or kernel) at the blocks' current
  // values, in factor order. Internal when a cost fails or is not finite.
  Status FactorChi2s(std::vector<double>* chi2) const;

  // Copies the free blocks back; constant and unused vertices keep their exact values.
  void WriteBack(PoseGraph* graph) const;

  ceres::Problem* problem() { return problem_.get(); }
  // After Build.
  FreeBlockStructure ComputeFreeBlockStructure();
  // The parameter block of vertices()[index] (in the problem only if a factor uses it).
  double* Block(int index) { return parameters_.data() + offsets_[index]; }

 private:
  // Holds what cairn's gauge rule (gauge.h) says: FIX'd vertices, else an unanchored
  // component's gauge vertex (the lowest id among the vertices whose type holds_gauge, else the
  // lowest id), whole or only its rotation (a pose's; another variable is held whole).
  void FixGauge(const std::vector<bool>& used, OptimizerSummary* summary);

  const PoseGraph& graph_;
  std::vector<double> parameters_;
  std::vector<int> offsets_;
  // The manifolds of the variable types are theirs (VariableType::manifold); these hold a pose's
  // rotation for the gauge.
  ceres::SubsetManifold se2_rotation_held_{3, {2}};
  ceres::SubsetManifold se3_rotation_held_{7, {3, 4, 5, 6}};
  // Per factor: its cost (unweighted) and parameter blocks, for FactorChi2s.
  std::vector<const ceres::CostFunction*> costs_;
  std::vector<std::vector<double*>> factor_blocks_;
  std::unique_ptr<ceres::Problem> problem_;  // last: destroyed before the blocks and manifolds
};

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_GRAPH_PROBLEM_H_
