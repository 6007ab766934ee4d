// The linear system of IncrementalOptimizer: the Gauss-Newton normal equations at the variables'
// linearization points, factorized once in a fill-reducing order and then modified (the
// Gauss-Newton update that solves and relinearizes it: incremental_update.cc).
//
// Conventions: system scalars are numbered in elimination order; a variable's scalars are
// [offset, offset + tangent). New variables take the next free scalars (eliminated last, as in
// iSAM). gradient_ holds b = -sum_f J_f^T r_f, delta_ the solution of (J^T J) delta = b.

#include <algorithm>
#include <string>

#include "cairn/core/variable_type.h"
#include "cairn/core/vertex.h"
#include "cairn/solvers/fill_reducing_ordering.h"
#include "cairn/solvers/gauge.h"
#include "incremental_state.h"

namespace cairn::internal {

int IncrementalState::Find(int index) {
  while (parent_[index] != index) {
    parent_[index] = parent_[parent_[index]];
    index = parent_[index];
  }
  return index;
}

Status IncrementalState::LinearizeSlot(int slot) {
  IncrementalFactor& factor = factors_[slot];
  FactorVertices& vertices = linearize_scratch_;  // kept: no allocation per factor
  vertices.values.clear();
  vertices.manifolds.clear();
  vertices.tangent_sizes.clear();
  for (int v : factor.variables) {
    const IncrementalVariable& variable = variables_[v];
    vertices.values.push_back(variable.point.data());
    vertices.manifolds.push_back(variable.manifold);
    vertices.tangent_sizes.push_back(variable.offset >= 0 ? variable.tangent : 0);
  }
  return LinearizeFactor(*factor.cost, factor.loss.get(), vertices, &factor.linearization)
      .WithPrefix(factor.factor.tag + " factor " + std::to_string(slot));
}

void IncrementalState::AccumulateGradient(const IncrementalFactor& factor, double sign) {
  const FactorLinearization& linearization = factor.linearization;
  int column = 0;
  for (int v : factor.variables) {
    const IncrementalVariable& variable = variables_[v];
    if (variable.offset < 0) continue;
    gradient_.segment(variable.offset, variable.tangent).noalias() -=
        sign * linearization.jacobian.middleCols(column, variable.tangent).transpose() *
        linearization.residual;
    column += variable.tangent;
  }
}

void IncrementalState::SystemScalarsOf(const IncrementalFactor& factor,
                                       std::vector<int>* scalars) const {
  scalars->clear();
  for (int v : factor.variables) {
    const IncrementalVariable& variable = variables_[v];
    for (int k = 0; variable.offset >= 0 && k < variable.tangent; ++k)
      scalars->push_back(variable.offset + k);
  }
}

void IncrementalState::AppendColumns(const IncrementalFactor& factor, int limit,
                                     SparseColumns* c) const {
  const RowMajorMatrix& jacobian = factor.linearization.jacobian;
  for (int row = 0; row < jacobian.rows(); ++row) {
    int column = 0;
    for (int v : factor.variables) {
      const IncrementalVariable& variable = variables_[v];
      if (variable.offset < 0) continue;
      if (variable.offset < limit) {
        for (int k = 0; k < variable.tangent; ++k) {
          c->Add(variable.offset + k, jacobian(row, column + k));
        }
      }
      column += variable.tangent;
    }
    c->EndColumn();
  }
}

void IncrementalState::ResetComponents() {
  const int count = static_cast<int>(variables_.size());
  parent_.resize(count);
  components_.assign(count, ComponentInfo{});
  for (int v = 0; v < count; ++v) {
    parent_[v] = v;
    const Vertex& vertex = graph_.vertices()[v];
    ComponentInfo& info = components_[v];
    info.has_fixed = vertex.fixed;
    info.any_holds = graph_.VariableTypeOf(vertex).holds_gauge;
    info.min_holds_id = vertex.id;
  }
}

Status IncrementalState::Refresh() {
  // The gauge, chosen anew (gauge.h), and the components it leaves.
  std::vector<const Factor*> alive;
  alive.reserve(alive_factors_);
  for (const IncrementalFactor& slot : factors_) {
    if (slot.alive) alive.push_back(&slot.factor);
  }
  const GaugeChoice gauge = ChooseGauge(GaugeInputOf(graph_, alive));
  // (Formed before anything is assigned, so a failure leaves the state as it was.)
  std::vector<Point> estimates;
  CAIRN_RETURN_IF_ERROR(CurrentEstimates(&estimates));
  ResetComponents();
  system_components_ = 0;
  for (const GaugeChoice::Component& component : gauge.components) {
    bool with_factors = false;
    for (int v : component.nodes) with_factors = with_factors || !variables_[v].factors.empty();
    if (!with_factors) continue;
    ++system_components_;
    const int root = component.nodes.front();
    for (int v : component.nodes) parent_[v] = root;
    ComponentInfo& info = components_[root];
    info.in_system = true;
    info.has_fixed = component.has_fixed;
    info.stable = component.has_fixed || component.anchored;
    info.gauge_id = graph_.vertices()[component.root].id;
    info.gauge_holds = graph_.VariableTypeOf(graph_.vertices()[component.root]).holds_gauge;
  }
  // Which variables are in the system, with which manifold.
  std::vector<char> in_system(variables_.size(), 0);
  for (size_t v = 0; v < variables_.size(); ++v) {
    IncrementalVariable& variable = variables_[v];
    const Vertex& vertex = graph_.vertices()[v];
    const VariableType& type = graph_.VariableTypeOf(vertex);
    // A vertex without factors is its own component to the rule, held whole; here it is only
    // not in the system yet (fresh), and enters it with its first factor.
    const bool with_factors = !variable.factors.empty();
    variable.held = vertex.fixed || (with_factors && gauge.hold[v] == GaugeHold::kWhole);
    variable.rotation_held = with_factors && gauge.hold[v] == GaugeHold::kRotation;
    variable.manifold = type.manifold.get();
    variable.tangent = type.tangent_size;
    if (variable.rotation_held) {
      VertexKind kind = VertexKind::kSE2;
      PoseKindOfTag(vertex.tag, &kind);  // the rule holds a rotation only on a pose
      variable.manifold = kind == VertexKind::kSE2 ? &se2_rotation_held_ : &se3_rotation_held_;
      variable.tangent = variable.manifold->TangentSize();
    }
    in_system[v] = !variable.held && with_factors;
  }
  return Refactorize(in_system, estimates);
}

Status IncrementalState::Refactorize(const std::vector<char>& in_system,
                                     const std::vector<Point>& estimates) {
  // The current estimate becomes every variable's linearization point.
  const int count = static_cast<int>(variables_.size());
  for (int v = 0; v < count; ++v) variables_[v].point = estimates[v];
  // A fill-reducing order of the variables in the system.
  std::vector<int> system_index(count, -1);
  std::vector<int> system_variables;
  double scalars = 0.0;
  for (int v = 0; v < count; ++v) {
    variables_[v].offset = -1;
    if (!in_system[v]) continue;
    system_index[v] = static_cast<int>(system_variables.size());
    system_variables.push_back(v);
    scalars += variables_[v].tangent;
  }
  std::vector<std::vector<int>> adjacency(system_variables.size());
  for (const IncrementalFactor& slot : factors_) {
    if (!slot.alive) continue;
    for (int a : slot.variables) {
      for (int b : slot.variables) {
        if (a != b && system_index[a] >= 0 && system_index[b] >= 0)
          adjacency[system_index[a]].push_back(system_index[b]);
      }
    }
  }
  EliminationOrder order;
  const double block_size = system_variables.empty() ? 1.0 : scalars / system_variables.size();
  CAIRN_RETURN_IF_ERROR(ChooseEliminationOrder(adjacency, block_size, &order));
  used_ = 0;
  for (int k : order.order) {
    IncrementalVariable& variable = variables_[system_variables[k]];
    variable.offset = used_;
    used_ += variable.tangent;
  }
  capacity_ = 2 * used_ + 8 * kMaxVertexAmbientSize;
  variable_at_scalar_.assign(capacity_, -1);
  for (int v : system_variables) variable_at_scalar_[variables_[v].offset] = v;
  // The normal equations at the points: b and J^T J's upper triangle.
  gradient_ = Eigen::VectorXd::Zero(capacity_);
  delta_ = Eigen::VectorXd::Zero(capacity_);
  std::vector<int> scalars_of;
  for (size_t s = 0; s < factors_.size(); ++s) {
    IncrementalFactor& slot = factors_[s];
    slot.in_system = false;
    if (!slot.alive) continue;
    CAIRN_RETURN_IF_ERROR(LinearizeSlot(static_cast<int>(s)));
    SystemScalarsOf(slot, &scalars_of);
    if (scalars_of.empty()) continue;
    slot.in_system = true;
    AccumulateGradient(slot, 1.0);
  }
  SparseColumns upper;
  UpperTriangle(&upper);
  pending_factors_.clear();
  removed_factors_.clear();
  CAIRN_RETURN_IF_ERROR(cholesky_.Factorize(capacity_, upper));
  ++refactorizations_;
  nonzeros_per_scalar_ = (cholesky_.factor_nonzeros() - (capacity_ - used_)) / std::max(1, used_);
  needs_refresh_ = false;
  return Status::Ok();
}

bool IncrementalState::RemovalsAreReplaced() const {
  for (int slot : removed_factors_) {
    const std::vector<int>& removed = factors_[slot].variables;
    bool replaced = false;
    for (int other : variables_[removed[0]].factors) {  // alive factors only
      const std::vector<int>& vars = factors_[other].variables;
      // pending_factors_ ascends (slots are handed out in order, never reused).
      replaced = std::binary_search(pending_factors_.begin(), pending_factors_.end(), other) &&
                 std::all_of(removed.begin(), removed.end(), [&](int v) {
                   return std::find(vars.begin(), vars.end(), v) != vars.end();
                 });
      if (replaced) break;
    }
    if (!replaced) return false;
  }
  return true;
}

bool IncrementalState::PendingFitsIncrementally() {
  if (needs_refresh_ || !cholesky_.factorized()) return false;
  if (used_ > 0 && (cholesky_.factor_nonzeros() - (capacity_ - used_)) / used_ >
                       options_.refresh_fill_ratio * nonzeros_per_scalar_) {
    return false;
  }
  // Merge the pending factors' vertices into components; a change of the gauge needs a refresh.
  for (int slot : pending_factors_) {
    const std::vector<int>& vars = factors_[slot].variables;
    for (size_t k = 1; k < vars.size(); ++k) {
      int a = Find(vars[0]);
      int b = Find(vars[k]);
      if (a == b) continue;
      if (components_[a].in_system && components_[b].in_system) return false;  // two maps join
      if (components_[b].in_system) std::swap(a, b);
      ComponentInfo& kept = components_[a];
      const ComponentInfo& joined = components_[b];
      if (kept.in_system && !kept.stable) {
        if (joined.has_fixed) return false;
        if (joined.any_holds && (!kept.gauge_holds || joined.min_holds_id < kept.gauge_id))
          return false;  // the gauge vertex would change
      }
      if (!kept.in_system) {
        kept.has_fixed = kept.has_fixed || joined.has_fixed;
        if (joined.any_holds && (!kept.any_holds || joined.min_holds_id < kept.min_holds_id)) {
          kept.min_holds_id = joined.min_holds_id;
        }
        kept.any_holds = kept.any_holds || joined.any_holds;
      }
      parent_[b] = a;
    }
  }
  std::vector<int> fresh;
  for (int slot : pending_factors_) {
    const IncrementalFactor& factor = factors_[slot];
    if (factor.type->is_absolute && !components_[Find(factor.variables[0])].stable) return false;
    for (int v : factor.variables) {
      if (!components_[Find(v)].in_system) return false;  // a new component: its own gauge
      if (variables_[v].offset < 0 && !variables_[v].held) fresh.push_back(v);
    }
  }
  std::sort(fresh.begin(), fresh.end());
  fresh.erase(std::unique(fresh.begin(), fresh.end()), fresh.end());
  int needed = 0;
  for (int v : fresh) needed += graph_.VariableTypeOf(graph_.vertices()[v]).tangent_size;
  if (used_ + needed > capacity_) return false;
  if (!RemovalsAreReplaced()) {
    // A removal may split a component (its parts then need their own gauges): count them.
    std::vector<int> parent(variables_.size());
    for (size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
    const auto find = [&](int v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    int components = 0;
    for (size_t v = 0; v < parent.size(); ++v) components += variables_[v].factors.empty() ? 0 : 1;
    for (const IncrementalFactor& factor : factors_) {
      if (!factor.alive) continue;
      for (size_t k = 1; k < factor.variables.size(); ++k) {
        const int a = find(factor.variables[0]);
        const int b = find(factor.variables[k]);
        if (a != b) {
          parent[b] = a;
          --components;
        }
      }
    }
    if (components != system_components_) return false;
  }
  return true;
}

Status IncrementalState::ApplyPending() {
  // New variables take the next scalars, in the order they were added.
  const int first_new = used_;
  std::vector<int> fresh;
  for (int slot : pending_factors_) {
    for (int v : factors_[slot].variables) {
      IncrementalVariable& variable = variables_[v];
      if (variable.offset != -1 || variable.held) continue;
      variable.offset = -2;  // marked; placed below
      fresh.push_back(v);
    }
  }
  std::sort(fresh.begin(), fresh.end());
  for (int v : fresh) {
    IncrementalVariable& variable = variables_[v];
    const VariableType& type = graph_.VariableTypeOf(graph_.vertices()[v]);
    variable.manifold = type.manifold.get();
    variable.tangent = type.tangent_size;
    variable.rotation_held = false;
    variable.offset = used_;
    variable_at_scalar_[used_] = v;
    used_ += variable.tangent;
  }
  // New factors: the old variables' part of J^T J is an update, the new variables' rows are
  // added after it (each one's leading block is then already final, so every step stays
  // positive definite).
  SparseColumns update;
  std::vector<SparseColumns> new_rows(used_ - first_new);
  std::vector<int> scalars_of;
  for (int slot : pending_factors_) {
    IncrementalFactor& factor = factors_[slot];
    CAIRN_RETURN_IF_ERROR(LinearizeSlot(slot));
    SystemScalarsOf(factor, &scalars_of);
    if (scalars_of.empty()) continue;
    factor.in_system = true;
    AccumulateGradient(factor, 1.0);
    AppendColumns(factor, first_new, &update);
    const Eigen::MatrixXd jtj =
        factor.linearization.jacobian.transpose() * factor.linearization.jacobian;
    for (size_t p = 0; p < scalars_of.size(); ++p) {
      if (scalars_of[p] < first_new) continue;
      for (size_t q = 0; q < scalars_of.size(); ++q) {
        if (scalars_of[q] <= scalars_of[p])
          new_rows[scalars_of[p] - first_new].Add(scalars_of[q], jtj(p, q));
      }
    }
  }
  update.Finish();
  CAIRN_RETURN_IF_ERROR(cholesky_.Modify(true, update));
  for (size_t k = 0; k < new_rows.size(); ++k) {
    new_rows[k].EndColumn();
    new_rows[k].Finish();
    CAIRN_RETURN_IF_ERROR(cholesky_.AddRow(first_new + static_cast<int>(k), new_rows[k]));
  }
  // Removed factors: a downdate last, from a matrix that holds them and everything new.
  SparseColumns downdate;
  for (int slot : removed_factors_) {
    IncrementalFactor& factor = factors_[slot];
    AccumulateGradient(factor, -1.0);
    AppendColumns(factor, used_, &downdate);
    factor.in_system = false;
  }
  downdate.Finish();
  CAIRN_RETURN_IF_ERROR(cholesky_.Modify(false, downdate));
  pending_factors_.clear();
  removed_factors_.clear();
  return Status::Ok();
}

void IncrementalState::UpperTriangle(SparseColumns* upper) const {
  // Column block of each variable v in the system: J_u^T J_v summed over v's factors, for every
  // variable u of those factors eliminated no later than v, rows in elimination order.
  struct Term {
    int offset, tangent;     // u's
    int u_column, v_column;  // their first columns in the factor's Jacobian
    const RowMajorMatrix* jacobian;
  };
  std::vector<Term> terms;
  upper->Clear();
  int column = 0;
  const auto empty_until = [&](int end) {
    for (; column < end; ++column) upper->EndColumn();
  };
  for (int start = 0; start < used_; ++start) {
    const int v = variable_at_scalar_[start];
    if (v < 0) continue;  // not a variable's first scalar
    const IncrementalVariable& variable = variables_[v];
    empty_until(variable.offset);
    terms.clear();
    for (int slot : variable.factors) {
      const IncrementalFactor& factor = factors_[slot];
      if (!factor.in_system) continue;
      int v_column = 0;
      for (int w : factor.variables) {
        if (w == v) break;
        if (variables_[w].offset >= 0) v_column += variables_[w].tangent;
      }
      int u_column = 0;
      for (int u : factor.variables) {
        const IncrementalVariable& other = variables_[u];
        if (other.offset < 0) continue;
        if (other.offset <= variable.offset) {
          terms.push_back(
              {other.offset, other.tangent, u_column, v_column, &factor.linearization.jacobian});
        }
        u_column += other.tangent;
      }
    }
    std::sort(terms.begin(), terms.end(),
              [](const Term& a, const Term& b) { return a.offset < b.offset; });
    for (int c = 0; c < variable.tangent; ++c) {
      const int k = variable.offset + c;
      for (size_t t = 0; t < terms.size();) {
        size_t same = t;
        while (same < terms.size() && terms[same].offset == terms[t].offset) ++same;
        for (int r = 0; r < terms[t].tangent && terms[t].offset + r <= k; ++r) {
          double value = 0.0;
          for (size_t x = t; x < same; ++x) {
            const RowMajorMatrix& jacobian = *terms[x].jacobian;
            value += jacobian.col(terms[x].u_column + r).dot(jacobian.col(terms[x].v_column + c));
          }
          upper->Add(terms[t].offset + r, value);
        }
        t = same;
      }
      upper->EndColumn();
      ++column;
    }
  }
  empty_until(used_);
  for (; column < capacity_; ++column) {
    upper->Add(column, 1.0);  // a free slot
    upper->EndColumn();
  }
}

}  // namespace cairn::internal
