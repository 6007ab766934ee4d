#include "cairn/solvers/graph_problem.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include <glog/logging.h>

#include "cairn/solvers/gauge.h"

namespace cairn {
namespace internal {

GraphProblem::GraphProblem(const PoseGraph& graph) : graph_(graph) {
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.enable_fast_removal = false;
  problem_ = std::make_unique<ceres::Problem>(options);
}

namespace {

// A factor's cost with its residuals and Jacobians scaled by sqrt(*weight), read at each
// evaluation.
class WeightedCost : public ceres::CostFunction {
 public:
  WeightedCost(std::unique_ptr<ceres::CostFunction> cost, const double* weight)
      : cost_(std::move(cost)), weight_(weight) {
    set_num_residuals(cost_->num_residuals());
    *mutable_parameter_block_sizes() = cost_->parameter_block_sizes();
  }
  bool Evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!cost_->Evaluate(parameters, residuals, jacobians)) return false;
    const double scale = std::sqrt(std::max(0.0, *weight_));
    const int m = num_residuals();
    for (int k = 0; k < m; ++k) residuals[k] *= scale;
    if (jacobians == nullptr) return true;
    for (size_t p = 0; p < parameter_block_sizes().size(); ++p) {
      if (jacobians[p] == nullptr) continue;
      for (int k = 0; k < m * parameter_block_sizes()[p]; ++k) jacobians[p][k] *= scale;
    }
    return true;
  }
  const ceres::CostFunction& inner() const { return *cost_; }

 private:
  std::unique_ptr<ceres::CostFunction> cost_;
  const double* weight_;
};

}  // namespace

Status GraphProblem::FactorChi2s(std::vector<double>* chi2) const {
  chi2->assign(costs_.size(), 0.0);
  std::vector<double> residual;
  for (size_t f = 0; f < costs_.size(); ++f) {
    residual.assign(costs_[f]->num_residuals(), 0.0);
    if (!costs_[f]->Evaluate(factor_blocks_[f].data(), residual.data(), nullptr)) {
      return Status::Internal("factor " + std::to_string(f) + ": evaluating its residual failed");
    }
    double sum = 0.0;
    for (double r : residual) sum += r * r;
    if (!std::isfinite(sum))
      return Status::Internal("factor " + std::to_string(f) + ": residual is not finite");
    (*chi2)[f] = sum;
  }
  return Status::Ok();
}

Status GraphProblem::Build(bool robust, OptimizerSummary* summary, const double* factor_weights) {
  const std::vector<Vertex>& vertices = graph_.vertices();
  offsets_.resize(vertices.size());
  int size = 0;
  std::vector<const VariableType*> types(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) {
    types[i] = &graph_.VariableTypeOf(vertices[i]);
    offsets_[i] = size;
    size += types[i]->ambient_size;
  }
  parameters_.resize(size);
  for (size_t i = 0; i < vertices.size(); ++i) {
    std::copy(vertices[i].estimate.begin(), vertices[i].estimate.begin() + types[i]->ambient_size,
              parameters_.begin() + offsets_[i]);
  }
  std::vector<bool> used(vertices.size(), false);
  std::vector<double*> blocks;
  for (const Factor& factor : graph_.factors()) {
    const FactorType* type = graph_.registry().Find(factor.tag);
    std::unique_ptr<ceres::CostFunction> cost = type->make_cost(factor);
    if (cost == nullptr)
      return Status::Internal(factor.tag + ": make_cost returned no cost function");
    CAIRN_RETURN_IF_ERROR(CheckCostShape(graph_.registry(), *type, *cost));
    blocks.clear();
    for (VertexId id : factor.vertices) {
      const int index = graph_.VertexIndex(id);
      if (!used[index]) {
        used[index] = true;
        // Null for a Euclidean variable: Ceres' default.
        problem_->AddParameterBlock(Block(index), types[index]->ambient_size,
                                    types[index]->manifold.get());
      }
      blocks.push_back(Block(index));
    }
    std::unique_ptr<ceres::LossFunction> loss = robust ? MakeLossFunction(factor.robust) : nullptr;
    costs_.push_back(cost.get());
    factor_blocks_.push_back(blocks);
    if (factor_weights != nullptr) {
      const double* weight = factor_weights + (costs_.size() - 1);
      cost = std::make_unique<WeightedCost>(std::move(cost), weight);
    }
    problem_->AddResidualBlock(cost.release(), loss.release(), blocks);
  }
  FixGauge(used, summary);
  return Status::Ok();
}

void GraphProblem::WriteBack(PoseGraph* graph) const {
  for (size_t i = 0; i < graph->vertices().size(); ++i) {
    const double* block = parameters_.data() + offsets_[i];
    if (!problem_->HasParameterBlock(block) || problem_->IsParameterBlockConstant(block)) continue;
    // Estimates come from valid blocks on their manifolds, so this cannot fail.
    (void)graph->SetEstimate(graph->vertices()[i].id, block);
  }
}

FreeBlockStructure GraphProblem::ComputeFreeBlockStructure() {
  FreeBlockStructure structure;
  const int vertex_count = static_cast<int>(graph_.vertices().size());
  structure.block_of_vertex.assign(vertex_count, -1);
  std::unordered_map<const double*, int> block_of_pointer;
  for (int v = 0; v < vertex_count; ++v) {
    double* pointer = Block(v);
    if (!problem_->HasParameterBlock(pointer) || problem_->IsParameterBlockConstant(pointer))
      continue;
    structure.block_of_vertex[v] = static_cast<int>(structure.pointers.size());
    block_of_pointer[pointer] = structure.block_of_vertex[v];
    structure.pointers.push_back(pointer);
    structure.tangent_sizes.push_back(problem_->ParameterBlockTangentSize(pointer));
  }
  problem_->GetResidualBlocks(&structure.residuals);
  structure.residual_blocks.resize(structure.residuals.size());
  structure.adjacency.resize(structure.pointers.size());
  std::vector<double*> parameters;
  for (size_t r = 0; r < structure.residuals.size(); ++r) {
    problem_->GetParameterBlocksForResidualBlock(structure.residuals[r], &parameters);
    std::vector<int>& blocks = structure.residual_blocks[r];
    for (const double* pointer : parameters) {
      const auto it = block_of_pointer.find(pointer);
      blocks.push_back(it == block_of_pointer.end() ? -1 : it->second);
    }
    for (int a : blocks) {
      for (int b : blocks) {
        if (a >= 0 && b >= 0 && a != b) structure.adjacency[a].push_back(b);
      }
    }
  }
  return structure;
}

Status CheckCostShape(const FactorRegistry& registry, const FactorType& type,
                      const ceres::CostFunction& cost) {
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  bool ok = cost.num_residuals() == type.error_size && sizes.size() == type.vertex_types.size();
  for (size_t i = 0; ok && i < sizes.size(); ++i) {
    const VariableType* variable = registry.FindVariable(type.vertex_types[i]);
    ok = variable != nullptr && sizes[i] == variable->ambient_size;
  }
  if (ok) return Status::Ok();
  return Status::InvalidArgument(
      type.tag +
      ": cost function shape does not match the factor type "
      "(residuals = error_size, one block per vertex of its ambient size)");
}

void GraphProblem::FixGauge(const std::vector<bool>& used, OptimizerSummary* summary) {
  const std::vector<Vertex>& vertices = graph_.vertices();
  const GaugeChoice gauge = ChooseGauge(GaugeInputOf(graph_));
  summary->components = 0;
  for (const GaugeChoice::Component& component : gauge.components) {
    if (!used[component.nodes.front()]) continue;  // an isolated vertex: not in the problem
    ++summary->components;
    for (int index : component.nodes) {
      if (gauge.hold[index] == GaugeHold::kWhole) {
        problem_->SetParameterBlockConstant(Block(index));
        summary->constant_vertices.push_back(vertices[index].id);
      } else if (gauge.hold[index] == GaugeHold::kRotation) {
        // Position free, rotation coordinates held (SE2 theta; SE3 qx qy qz qw). The rule holds
        // only a pose's rotation (GaugeInput::Node::is_pose).
        VertexKind kind = VertexKind::kSE2;
        CHECK(PoseKindOfTag(vertices[index].tag, &kind)) << "rotation held on a non-pose vertex";
        problem_->SetManifold(Block(index),
                              kind == VertexKind::kSE2 ? &se2_rotation_held_ : &se3_rotation_held_);
        summary->rotation_constant_vertices.push_back(vertices[index].id);
      }
    }
  }
}

}  // namespace internal
}  // namespace cairn
