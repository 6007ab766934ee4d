#include "cairn/solvers/cycle_space_solver.h"

#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "cairn/core/enum_names.h"
#include "cairn/solvers/cycle_basis.h"
#include "cairn/solvers/optimizer.h"
#include "cycle_augmented_lagrangian.h"
#include "cycle_lagrange.h"
#include "cycle_problem.h"

namespace cairn {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

Status CycleSolverOptions::Validate() const {
  if (max_iterations < 1)
    return Status::InvalidArgument("cycle solver max_iterations must be >= 1");
  if (!(max_reduced_nonzeros >= 1))
    return Status::InvalidArgument("cycle solver max_reduced_nonzeros must be >= 1");
  if (!(max_reduced_products >= 1))
    return Status::InvalidArgument("cycle solver max_reduced_products must be >= 1");
  if (max_inner_iterations < 1)
    return Status::InvalidArgument("cycle solver max_inner_iterations must be >= 1");
  if (!(stall_tolerance > 0.0) || !std::isfinite(stall_tolerance)) {
    return Status::InvalidArgument("cycle solver stall_tolerance must be positive and finite");
  }
  if (!(constraint_tolerance > 0.0) || !std::isfinite(constraint_tolerance)) {
    return Status::InvalidArgument("cycle solver constraint_tolerance must be positive and finite");
  }
  if (!(function_tolerance >= 0.0) || !std::isfinite(function_tolerance)) {
    return Status::InvalidArgument("cycle solver function_tolerance must be >= 0 and finite");
  }
  return Status::Ok();
}

constexpr internal::EnumName<CycleSolverOptions::Method> kCycleMethodNames[] = {
    {CycleSolverOptions::Method::kLagrange, "lagrange"},
    {CycleSolverOptions::Method::kAugmentedLagrangian, "augmented_lagrangian"}};

CAIRN_ENUM_NAME_FUNCTIONS(CycleSolverOptions::Method, kCycleMethodNames, "cycle method",
                          ParseCycleMethod, CycleMethodName)

Status OptimizeCycleSpace(PoseGraph* graph, const CycleSolverOptions& options,
                          CycleSolverSummary* summary) {
  const Clock::time_point start = Clock::now();
  CAIRN_RETURN_IF_ERROR(options.Validate());
  VertexKind kind = VertexKind::kSE2;
  CAIRN_RETURN_IF_ERROR(internal::CheckCycleGraph(*graph, &kind));
  CycleSolverSummary out;
  out.vertices = static_cast<int>(graph->vertices().size());
  out.edges = static_cast<int>(graph->factors().size());
  out.factors = out.edges;
  CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &out.initial_chi2));
  CycleBasis basis;
  CAIRN_RETURN_IF_ERROR(BuildCycleBasis(*graph, &basis, options.basis));
  out.basis_seconds = Since(start);
  out.components = static_cast<int>(basis.roots.size());
  out.loops = static_cast<int>(basis.loops.size());
  std::vector<internal::CycleConstraint> constraints;
  CAIRN_RETURN_IF_ERROR(internal::BuildCycleConstraints(*graph, basis, kind, options.path_equations,
                                                        &constraints, &out.path_equations));
  for (const internal::CycleConstraint& constraint : constraints) {
    out.loop_steps += static_cast<long long>(constraint.steps.size());
  }

  internal::CycleProblem problem(*graph, kind);
  CAIRN_RETURN_IF_ERROR(problem.Build(constraints, options.start));
  const Clock::time_point solve_start = Clock::now();
  if (options.method == CycleSolverOptions::Method::kLagrange) {
    CAIRN_RETURN_IF_ERROR(internal::SolveLagrange(options, &problem, &out));
    out.edge_chi2 = problem.EdgeChi2();
  } else {
    internal::SolveAugmentedLagrangian(options, &problem, &out);
  }
  out.max_loop_residual = problem.MaxConstraintError();
  out.solve_seconds = Since(solve_start);
  out.converged = out.termination == "CONVERGENCE";

  CAIRN_RETURN_IF_ERROR(
      internal::WriteRecoveredPoses(basis, kind, out.termination, &problem, graph));
  CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &out.final_chi2));
  out.total_seconds = Since(start);
  *summary = std::move(out);
  return Status::Ok();
}

}  // namespace cairn
