#include "cairn/hierarchy/hierarchy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <glog/logging.h>

#include "cairn/core/pose.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"
#include "consistency.h"
#include "hierarchy_impl.h"

namespace cairn {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void PoseHierarchy::Impl::SyncGraph0() const {
  for (const Node& node : levels[0].nodes) {
    const Vertex* vertex = graph0.FindVertex(node.id);
    if (!std::equal(node.pose.begin(), node.pose.begin() + AmbientSize(kind),
                    vertex->estimate.begin())) {
      CHECK(graph0.SetEstimate(node.id, node.pose.data()).ok());
    }
  }
}

const PoseGraph& PoseHierarchy::Impl::LevelGraph(int k) const {
  if (k == 0) {
    SyncGraph0();
    return graph0;
  }
  const Level& level = levels[k];
  if (level.cache != nullptr && level.cache_version == version) return *level.cache;
  auto graph = std::make_unique<PoseGraph>(registry);
  for (const Node& node : level.nodes) {
    const Status status = graph->AddVertex(node.id, kind, node.pose.data());
    LOG_IF(WARNING, !status.ok()) << "level " << k << ": node left out: " << status.ToString();
  }
  for (const Edge& edge : level.edges) {
    // Coarse factors are validated when made (coarse_edge_solver.cc); never abort on one here.
    const Status status = graph->AddFactor(edge.factor);
    LOG_IF(WARNING, !status.ok()) << "level " << k
                                  << ": coarse factor left out: " << status.ToString();
  }
  level.cache = std::move(graph);
  level.cache_version = version;
  return *level.cache;
}

Status PoseHierarchy::Create(const HierarchyOptions& options, VertexKind kind,
                             const FactorRegistry* registry, std::unique_ptr<PoseHierarchy>* out) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (registry == nullptr) return Status::InvalidArgument("PoseHierarchy needs a factor registry");
  const bool planar = kind == VertexKind::kSE2;
  for (const char* tag : {planar ? kRelativePoseSE2Tag : kRelativePoseSE3Tag,
                          planar ? kPosePriorSE2Tag : kPosePriorSE3Tag}) {
    if (registry->Find(tag) == nullptr) {
      return Status::InvalidArgument(
          std::string("the registry has no ") + tag +
          " (coarse levels need the built-in factors: RegisterBuiltinFactors)");
    }
  }
  out->reset(new PoseHierarchy(std::make_unique<Impl>(options, kind, registry)));
  return Status::Ok();
}

PoseHierarchy::PoseHierarchy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoseHierarchy::~PoseHierarchy() = default;

Status PoseHierarchy::AddVertex(VertexId id, const double* estimate) {
  if (estimate == nullptr)
    return Status::InvalidArgument("vertex " + std::to_string(id) + ": no estimate");
  return impl_->AddVertex(id, estimate, /*fixed=*/false);
}

Status PoseHierarchy::AddFactor(const Factor& factor) { return impl_->AddFactor(factor); }

Status PoseHierarchy::Update(HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  HierarchyStepStats local;
  const std::vector<int> new_nodes = impl_->pending_nodes;
  impl_->ProcessPending(&local);
  local.grouping_seconds = Seconds(start);
  const auto top_start = std::chrono::steady_clock::now();
  if (impl_->options.incremental_top_level) {
    CAIRN_RETURN_IF_ERROR(
        impl_->UpdateTopIncrementally(impl_->options.top_level_iterations, &local));
  } else {
    CAIRN_RETURN_IF_ERROR(impl_->OptimizeTop(impl_->options.top_level_iterations,
                                             impl_->options.online_top_level_tolerance,
                                             /*force=*/false, &local));
  }
  local.top_level_seconds = Seconds(top_start);
  const auto propagation_start = std::chrono::steady_clock::now();
  impl_->Propagate(new_nodes, /*refine=*/true, impl_->options.online_refine_max_seeds, &local);
  local.propagation_seconds = Seconds(propagation_start);
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::Build(const PoseGraph& graph, HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  if (!impl_->levels[0].nodes.empty())
    return Status::FailedPrecondition("Build needs an empty hierarchy");
  if (&graph.registry() != impl_->registry) {
    // Tags are looked up in the hierarchy's registry; a different registry may still know them.
    VLOG(1) << "Build: the graph's registry differs from the hierarchy's";
  }
  CAIRN_RETURN_IF_ERROR(impl_->InsertGraph(graph));
  HierarchyStepStats local;
  impl_->ProcessPending(&local);
  CAIRN_RETURN_IF_ERROR(impl_->OptimizeTop(impl_->options.build_top_level_iterations,
                                           impl_->options.relative_chi2_tolerance, /*force=*/true,
                                           &local));
  // Top-down sweep: every level refined against its parents (all nodes are new), so level 0
  // without a final pass follows the coarse solution beyond rigid group moves.
  std::vector<int> all(impl_->levels[0].nodes.size());
  std::iota(all.begin(), all.end(), 0);
  impl_->Propagate(all, /*refine=*/true, /*seed_budget=*/0, &local);
  for (int round = 1; round < impl_->options.build_rounds; ++round) {
    CAIRN_RETURN_IF_ERROR(impl_->BuildRound(&local));
  }
  impl_->ResetTopEngine();
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::PropagateCorrections(HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  HierarchyStepStats local;
  impl_->Propagate({}, /*refine=*/false, /*seed_budget=*/0, &local);
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::RefineAround(VertexId id, int radius, HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  Impl& impl = *impl_;
  if (!impl.pending_nodes.empty() || !impl.pending_edges.empty()) {
    return Status::FailedPrecondition("RefineAround: call Update first (insertions are queued)");
  }
  auto it = impl.levels[0].index.find(id);
  if (it == impl.levels[0].index.end()) {
    return Status::NotFound("vertex " + std::to_string(id) + " is not in the hierarchy");
  }
  if (radius < 0) radius = impl.options.refine_radius;
  HierarchyStepStats local;
  std::vector<int> changed;
  if (impl.top() == 0) impl.ResetTopEngine();  // level 0 is the top: its poses change here
  CAIRN_RETURN_IF_ERROR(impl.RefineRegion(0, {it->second}, radius, {},
                                          impl.options.refine_iterations, &changed, &local)
                            .WithPrefix("RefineAround " + std::to_string(id)));
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::OptimizeLevel0(const OptimizerOptions& options, OptimizerSummary* summary) {
  Impl& impl = *impl_;
  if (!impl.pending_nodes.empty() || !impl.pending_edges.empty()) {
    return Status::FailedPrecondition("OptimizeLevel0: call Update first (insertions are queued)");
  }
  impl.SyncGraph0();
  if (impl.graph0.factors().empty()) {  // nothing to optimize (e.g. a single vertex)
    CAIRN_RETURN_IF_ERROR(options.Validate());
    if (summary != nullptr) *summary = OptimizerSummary();
    return Status::Ok();
  }
  OptimizerSummary local_summary;
  CAIRN_RETURN_IF_ERROR(
      Optimize(&impl.graph0, options, summary != nullptr ? summary : &local_summary));
  for (Impl::Node& node : impl.levels[0].nodes)
    node.pose = impl.graph0.FindVertex(node.id)->estimate;
  HierarchyStepStats stats;
  impl.RecomputeAll(
      impl.options.final_pass_summarizes_optimum ? 0 : impl.options.coarse_edge_iterations, &stats);
  return Status::Ok();
}

Status PoseHierarchy::SetNodePose(int level, VertexId id, const double* estimate) {
  if (level < 0 || level >= num_levels())
    return Status::InvalidArgument("no level " + std::to_string(level));
  Impl::Level& l = impl_->levels[level];
  auto it = l.index.find(id);
  if (it == l.index.end()) {
    return Status::NotFound("no node " + std::to_string(id) + " at level " + std::to_string(level));
  }
  const int a = AmbientSize(impl_->kind);
  Impl::Pose pose{};
  std::copy(estimate, estimate + a, pose.begin());
  for (int i = 0; i < a; ++i) {
    if (!std::isfinite(pose[i])) return Status::InvalidArgument("non-finite estimate");
  }
  if (impl_->kind == VertexKind::kSE3) {
    const double norm = Eigen::Map<const Eigen::Vector4d>(pose.data() + 3).norm();
    if (norm < 1e-12) return Status::InvalidArgument("zero quaternion");
    for (int i = 3; i < 7; ++i) pose[i] /= norm;
  } else {
    pose[2] = WrapAngle(pose[2]);
  }
  l.nodes[it->second].pose = pose;
  l.all_chi2_stale = true;
  if (level == impl_->top()) impl_->ResetTopEngine();
  ++impl_->version;
  return Status::Ok();
}

VertexKind PoseHierarchy::kind() const { return impl_->kind; }
const HierarchyOptions& PoseHierarchy::options() const { return impl_->options; }
int PoseHierarchy::num_levels() const { return static_cast<int>(impl_->levels.size()); }

const PoseGraph& PoseHierarchy::level(int k) const {
  CHECK(k >= 0 && k < num_levels()) << "no level " << k;
  return impl_->LevelGraph(k);
}

int PoseHierarchy::num_nodes(int k) const {
  if (k < 0 || k >= num_levels()) return 0;
  return static_cast<int>(impl_->levels[k].nodes.size());
}

const double* PoseHierarchy::NodeEstimate(int k, VertexId id) const {
  if (k < 0 || k >= num_levels()) return nullptr;
  const Impl::Level& l = impl_->levels[k];
  auto it = l.index.find(id);
  return it == l.index.end() ? nullptr : l.nodes[it->second].pose.data();
}

std::vector<GroupMembership> PoseHierarchy::Groups(int k) const {
  std::vector<GroupMembership> out;
  if (k < 0 || k + 1 >= num_levels()) return out;
  const Impl::Level& low = impl_->levels[k];
  const Impl::Level& up = impl_->levels[k + 1];
  for (const Impl::Node& node : low.nodes) {
    if (node.group < 0) continue;
    out.push_back({node.id, up.nodes[node.group].id, node.depth});
  }
  return out;
}

std::vector<VertexId> PoseHierarchy::GroupMembers(int k, VertexId group) const {
  std::vector<VertexId> out;
  if (k < 0 || k + 1 >= num_levels()) return out;
  const Impl::Level& up = impl_->levels[k + 1];
  auto it = up.index.find(group);
  if (it == up.index.end()) return out;
  for (int m : up.nodes[it->second].members) out.push_back(impl_->levels[k].nodes[m].id);
  return out;
}

bool PoseHierarchy::AncestorAt(VertexId id, int level, VertexId* ancestor) const {
  if (level < 0 || level >= num_levels()) return false;
  auto it = impl_->levels[0].index.find(id);
  if (it == impl_->levels[0].index.end()) return false;
  int n = it->second;
  for (int k = 0; k < level; ++k) {
    n = impl_->levels[k].nodes[n].group;
    if (n < 0) return false;
  }
  *ancestor = impl_->levels[level].nodes[n].id;
  return true;
}

Status PoseHierarchy::ComputeLevelCovariances(int k, const std::vector<VertexId>& ids,
                                              std::vector<VertexCovariance>* out) const {
  if (k < 0 || k >= num_levels()) return Status::InvalidArgument("no level " + std::to_string(k));
  return ComputeMarginalCovariances(level(k), ids, out);
}

Status PoseHierarchy::ComputeConsistencyReport(int level_index,
                                               const OptimizerOptions& full_options,
                                               ConsistencyReport* report) const {
  if (level_index < 1 || level_index >= num_levels()) {
    return Status::InvalidArgument("the consistency report needs a coarse level in [1, " +
                                   std::to_string(num_levels() - 1) + "], got " +
                                   std::to_string(level_index));
  }
  return internal::CompareWithFullProblem(level(0), level(level_index), level_index, impl_->options,
                                          full_options, report);
}

}  // namespace cairn
