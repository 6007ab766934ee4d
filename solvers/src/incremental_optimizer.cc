#include "cairn/solvers/incremental_optimizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "cairn/core/enum_names.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/core/variable_type.h"
#include "cairn/solvers/graph_problem.h"
#include "incremental_state.h"

namespace cairn {

constexpr internal::EnumName<UpdateSummary::Termination> kTerminationNames[] = {
    {UpdateSummary::Termination::kConvergence, "CONVERGENCE"},
    {UpdateSummary::Termination::kIterationLimit, "ITERATION_LIMIT"},
    {UpdateSummary::Termination::kTimeLimit, "TIME_LIMIT"},
    {UpdateSummary::Termination::kUserStop, "USER_STOP"},
    {UpdateSummary::Termination::kNoDecrease, "NO_DECREASE"}};

const char* TerminationName(UpdateSummary::Termination termination) {
  return internal::EnumNameOf(termination, kTerminationNames, "UNKNOWN");
}

Status IncrementalOptions::Validate() const {
  if (!(relinearize_threshold > 0.0) || !std::isfinite(relinearize_threshold))
    return Status::InvalidArgument("relinearize_threshold must be positive and finite");
  if (!(refactorize_fraction >= 0.0) || !std::isfinite(refactorize_fraction))
    return Status::InvalidArgument("refactorize_fraction must be >= 0 and finite");
  if (!(refresh_fill_ratio >= 1.0) || !std::isfinite(refresh_fill_ratio))
    return Status::InvalidArgument("refresh_fill_ratio must be >= 1 and finite");
  return Status::Ok();
}

namespace internal {

IncrementalState::IncrementalState(const FactorRegistry* registry,
                                   const IncrementalOptions& options)
    : registry_(registry), options_(options), graph_(registry) {}

Status IncrementalState::AddVertex(Vertex vertex) {
  CAIRN_RETURN_IF_ERROR(graph_.AddVertex(vertex));
  const Vertex& stored = graph_.vertices().back();
  IncrementalVariable variable;
  variable.point = stored.estimate;
  variable.held = stored.fixed;
  variables_.push_back(std::move(variable));
  parent_.push_back(static_cast<int>(parent_.size()));
  ComponentInfo info;
  const VariableType& type = graph_.VariableTypeOf(stored);
  info.has_fixed = stored.fixed;
  info.any_holds = type.holds_gauge;
  info.min_holds_id = stored.id;
  components_.push_back(info);
  return Status::Ok();
}

Status IncrementalState::AddFactor(Factor factor, int64_t* key) {
  CAIRN_RETURN_IF_ERROR(graph_.CheckFactor(&factor));
  IncrementalFactor slot;
  slot.type = registry_->Find(factor.tag);
  slot.cost = slot.type->make_cost(factor);
  if (slot.cost == nullptr)
    return Status::Internal(factor.tag + ": make_cost returned no cost function");
  CAIRN_RETURN_IF_ERROR(CheckCostShape(*registry_, *slot.type, *slot.cost));
  slot.loss = MakeLossFunction(factor.robust);
  for (VertexId id : factor.vertices) slot.variables.push_back(graph_.VertexIndex(id));
  slot.factor = std::move(factor);
  const int index = static_cast<int>(factors_.size());
  for (int v : slot.variables) variables_[v].factors.push_back(index);
  factors_.push_back(std::move(slot));
  pending_factors_.push_back(index);
  ++alive_factors_;
  if (key != nullptr) *key = index;
  return Status::Ok();
}

Status IncrementalState::RemoveFactor(int64_t key) {
  if (key < 0 || key >= static_cast<int64_t>(factors_.size()) || !factors_[key].alive)
    return Status::NotFound("no factor with key " + std::to_string(key));
  IncrementalFactor& slot = factors_[key];
  slot.alive = false;
  --alive_factors_;
  for (int v : slot.variables) {
    std::vector<int>& uses = variables_[v].factors;
    uses.erase(std::remove(uses.begin(), uses.end(), static_cast<int>(key)), uses.end());
    // A vertex left without factors leaves the system (its rows would be empty) and, if it was
    // a component's held gauge vertex, the gauge: both need a refresh.
    if (uses.empty() && slot.in_system) needs_refresh_ = true;
  }
  // Dropping a prior the system holds can change the gauge.
  if (slot.type->is_absolute && slot.in_system) needs_refresh_ = true;
  const auto pending = std::find(pending_factors_.begin(), pending_factors_.end(), key);
  if (pending != pending_factors_.end()) {
    pending_factors_.erase(pending);
  } else if (slot.in_system) {
    removed_factors_.push_back(static_cast<int>(key));
  }
  return Status::Ok();
}

Status IncrementalState::RemoveVertex(VertexId id) {
  const int index = graph_.VertexIndex(id);
  if (index < 0) return Status::NotFound("no vertex " + std::to_string(id));
  if (!variables_[index].factors.empty()) {
    return Status::FailedPrecondition("vertex " + std::to_string(id) + " is used by " +
                                      std::to_string(variables_[index].factors.size()) +
                                      " factor(s); remove them first");
  }
  CAIRN_RETURN_IF_ERROR(graph_.RemoveVertex(id));
  variables_.erase(variables_.begin() + index);
  for (IncrementalFactor& slot : factors_) {
    for (int& v : slot.variables) {
      if (v > index) --v;
    }
  }
  ResetComponents();
  needs_refresh_ = true;  // the system is rebuilt from the data
  return Status::Ok();
}

Status IncrementalState::Estimate(int index, double* estimate) const {
  const IncrementalVariable& variable = variables_[index];
  const VariableType& type = graph_.VariableTypeOf(graph_.vertices()[index]);
  if (variable.offset < 0 || delta_.size() == 0) {
    std::copy(variable.point.begin(), variable.point.begin() + type.ambient_size, estimate);
    return Status::Ok();
  }
  const double* step = delta_.data() + variable.offset;
  if (variable.manifold == nullptr) {
    for (int k = 0; k < type.ambient_size; ++k) estimate[k] = variable.point[k] + step[k];
    return Status::Ok();
  }
  if (!variable.manifold->Plus(variable.point.data(), step, estimate))
    return Status::Internal("vertex " + std::to_string(graph_.vertices()[index].id) +
                            ": the manifold's Plus failed");
  return Status::Ok();
}

Status IncrementalState::CurrentEstimates(std::vector<Point>* estimates) const {
  estimates->assign(variables_.size(), Point{});
  for (size_t v = 0; v < variables_.size(); ++v)
    CAIRN_RETURN_IF_ERROR(Estimate(static_cast<int>(v), (*estimates)[v].data()));
  return Status::Ok();
}

Status IncrementalState::Chi2(double* chi2) const {
  std::vector<Point> estimates;
  CAIRN_RETURN_IF_ERROR(CurrentEstimates(&estimates));
  *chi2 = 0.0;
  std::vector<const double*> values;
  for (const IncrementalFactor& slot : factors_) {
    if (!slot.alive) continue;
    values.clear();
    for (int v : slot.variables) values.push_back(estimates[v].data());
    double value = 0.0;
    CAIRN_RETURN_IF_ERROR(FactorChi2(*slot.cost, values, &value).WithPrefix(slot.factor.tag));
    *chi2 += value;
  }
  return Status::Ok();
}

Status IncrementalState::VarianceOfUnitWeight(double* variance, double* redundancy) const {
  *redundancy = 0.0;
  for (const IncrementalFactor& slot : factors_) {
    if (slot.alive) *redundancy += slot.type->error_size;
  }
  for (size_t v = 0; v < variables_.size(); ++v) {
    const IncrementalVariable& variable = variables_[v];
    if (variable.factors.empty() || variable.held) continue;
    *redundancy -= variable.offset >= 0
                       ? variable.tangent  // a gauge rotation held: its translation only
                       : graph_.VariableTypeOf(graph_.vertices()[v]).tangent_size;
  }
  if (*redundancy <= 0.0) {
    *variance = 1.0;
    return Status::Ok();
  }
  double chi2 = 0.0;
  CAIRN_RETURN_IF_ERROR(Chi2(&chi2));
  *variance = chi2 / *redundancy;
  return Status::Ok();
}

Status IncrementalState::ExportGraph(PoseGraph* graph) const {
  std::vector<Point> estimates;
  CAIRN_RETURN_IF_ERROR(CurrentEstimates(&estimates));
  PoseGraph out(registry_);
  for (size_t v = 0; v < variables_.size(); ++v) {
    Vertex vertex = graph_.vertices()[v];
    vertex.estimate = estimates[v];
    CAIRN_RETURN_IF_ERROR(out.AddVertex(std::move(vertex)));
  }
  for (const IncrementalFactor& slot : factors_) {
    if (slot.alive) CAIRN_RETURN_IF_ERROR(out.AddFactor(slot.factor));
  }
  *graph = std::move(out);
  return Status::Ok();
}

}  // namespace internal

class IncrementalOptimizer::Impl : public internal::IncrementalState {
 public:
  using IncrementalState::IncrementalState;
};

IncrementalOptimizer::IncrementalOptimizer(const FactorRegistry* registry,
                                           IncrementalOptions options)
    : impl_(std::make_unique<Impl>(registry, options)) {}
IncrementalOptimizer::~IncrementalOptimizer() = default;

Status IncrementalOptimizer::AddVertex(VertexId id, std::string_view tag, const double* estimate,
                                       bool fixed) {
  Vertex vertex;
  vertex.id = id;
  vertex.tag = std::string(tag);
  const VariableType* type = impl_->vertices().registry().FindVariable(tag);
  if (type == nullptr) return Status::InvalidArgument("unknown variable tag '" + vertex.tag + "'");
  if (estimate == nullptr)
    return Status::InvalidArgument("vertex " + std::to_string(id) + ": no estimate");
  std::copy(estimate, estimate + type->ambient_size, vertex.estimate.begin());
  vertex.fixed = fixed;
  return impl_->AddVertex(std::move(vertex));
}
Status IncrementalOptimizer::AddVertex(Vertex vertex) {
  return impl_->AddVertex(std::move(vertex));
}
Status IncrementalOptimizer::AddFactor(Factor factor, int64_t* key) {
  return impl_->AddFactor(std::move(factor), key);
}
Status IncrementalOptimizer::RemoveFactor(int64_t key) { return impl_->RemoveFactor(key); }
Status IncrementalOptimizer::RemoveVertex(VertexId id) { return impl_->RemoveVertex(id); }
Status IncrementalOptimizer::Update(const UpdateBudget& budget, UpdateSummary* summary) {
  UpdateSummary local;
  return impl_->Update(budget, summary != nullptr ? summary : &local);
}
Status IncrementalOptimizer::Estimate(VertexId id, double* estimate) const {
  if (estimate == nullptr) return Status::InvalidArgument("Estimate: no output");
  const int index = impl_->vertices().VertexIndex(id);
  if (index < 0) return Status::NotFound("no vertex " + std::to_string(id));
  return impl_->Estimate(index, estimate);
}
Status IncrementalOptimizer::VisitEstimates(
    const std::function<void(VertexId id, const double* estimate)>& visit) const {
  if (!visit) return Status::InvalidArgument("VisitEstimates: no visitor");
  const std::vector<Vertex>& vertices = impl_->vertices().vertices();
  std::array<double, kMaxVertexAmbientSize> estimate{};
  for (size_t v = 0; v < vertices.size(); ++v) {
    CAIRN_RETURN_IF_ERROR(impl_->Estimate(static_cast<int>(v), estimate.data()));
    visit(vertices[v].id, estimate.data());
  }
  return Status::Ok();
}
Status IncrementalOptimizer::ExportGraph(PoseGraph* graph) const {
  if (graph == nullptr) return Status::InvalidArgument("ExportGraph: no output");
  return impl_->ExportGraph(graph);
}
Status IncrementalOptimizer::Chi2(double* chi2) const {
  if (chi2 == nullptr) return Status::InvalidArgument("Chi2: no output");
  return impl_->Chi2(chi2);
}
Status IncrementalOptimizer::VarianceOfUnitWeight(double* variance, double* redundancy) const {
  if (variance == nullptr) return Status::InvalidArgument("VarianceOfUnitWeight: no output");
  double unused = 0.0;
  return impl_->VarianceOfUnitWeight(variance, redundancy != nullptr ? redundancy : &unused);
}
Status IncrementalOptimizer::MarginalCovariance(VertexId id, Eigen::MatrixXd* covariance) const {
  if (covariance == nullptr) return Status::InvalidArgument("MarginalCovariance: no output");
  return impl_->MarginalCovariance(std::vector<VertexId>{id}, covariance);
}
Status IncrementalOptimizer::MarginalCovariance(const std::vector<VertexId>& ids,
                                                Eigen::MatrixXd* covariance) const {
  if (covariance == nullptr) return Status::InvalidArgument("MarginalCovariance: no output");
  return impl_->MarginalCovariance(ids, covariance);
}
Status IncrementalOptimizer::CheckFactor(const Factor& factor) const {
  return impl_->CheckFactor(factor);
}
Status IncrementalOptimizer::GateDistance(const std::vector<Factor>& candidates,
                                          GateResult* result) const {
  if (result == nullptr) return Status::InvalidArgument("GateDistance: no output");
  return impl_->GateDistance(candidates, result);
}
const FactorRegistry& IncrementalOptimizer::registry() const {
  return impl_->vertices().registry();
}
int IncrementalOptimizer::vertex_count() const {
  return static_cast<int>(impl_->vertices().vertices().size());
}
int IncrementalOptimizer::factor_count() const { return impl_->alive_factors(); }
int IncrementalOptimizer::refactorizations() const { return impl_->refactorizations(); }
double IncrementalOptimizer::factor_nonzeros() const { return impl_->factor_nonzeros(); }

}  // namespace cairn
