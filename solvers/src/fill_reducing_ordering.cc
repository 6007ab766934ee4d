#include "cairn/solvers/fill_reducing_ordering.h"

#include <algorithm>
#include <numeric>
#include <string>

#include <cholmod.h>

#include "cholmod_view.h"

namespace cairn {
namespace internal {
namespace {

// A cholmod_common started and finished with its scope.
class CholmodCommon {
 public:
  CholmodCommon() { cholmod_start(&common_); }
  ~CholmodCommon() { cholmod_finish(&common_); }
  CholmodCommon(const CholmodCommon&) = delete;
  CholmodCommon& operator=(const CholmodCommon&) = delete;
  cholmod_common* get() { return &common_; }

 private:
  cholmod_common common_;
};

// The lower triangle's pattern of a structure, column by column (CHOLMOD's stype -1), diagonal
// included, as CHOLMOD reads it.
class LowerPattern {
 public:
  Status Build(const std::vector<std::vector<int>>& adjacency) {
    const int n = static_cast<int>(adjacency.size());
    column_starts_.assign(n + 1, 0);
    std::vector<int> column;
    for (int j = 0; j < n; ++j) {
      column.assign(1, j);
      for (int i : adjacency[j]) {
        if (i < 0 || i >= n) {
          return Status::InvalidArgument("elimination order: node " + std::to_string(j) +
                                         " has neighbour " + std::to_string(i) + " outside 0.." +
                                         std::to_string(n - 1));
        }
        if (i > j) column.push_back(i);
      }
      std::sort(column.begin(), column.end());
      column.erase(std::unique(column.begin(), column.end()), column.end());
      rows_.insert(rows_.end(), column.begin(), column.end());
      column_starts_[j + 1] = static_cast<int>(rows_.size());
    }
    view_ = LowerTriangleView(n, rows_.size(), column_starts_.data(), rows_.data(), nullptr);
    return Status::Ok();
  }
  cholmod_sparse* view() { return &view_; }

 private:
  std::vector<int> column_starts_;
  std::vector<int> rows_;
  cholmod_sparse view_;
};

// One CHOLMOD analysis of `pattern` under `ordering` (CHOLMOD_AMD or CHOLMOD_METIS).
Status Analyze(cholmod_sparse* pattern, int ordering, const char* name, EliminationOrder* out) {
  CholmodCommon common;
  cholmod_common* c = common.get();
  c->nmethods = 1;
  c->method[0].ordering = ordering;
  c->postorder = 1;
  c->supernodal = CHOLMOD_SIMPLICIAL;
  c->print = 0;
  cholmod_factor* factor = cholmod_analyze(pattern, c);
  if (factor == nullptr || c->status < CHOLMOD_OK) {
    if (factor != nullptr) cholmod_free_factor(&factor, c);
    return Status::Internal("elimination order: CHOLMOD's analysis failed (status " +
                            std::to_string(c->status) + ")");
  }
  const int n = static_cast<int>(pattern->nrow);
  const int* permutation = static_cast<const int*>(factor->Perm);
  out->order.assign(permutation, permutation + n);
  out->method = name;
  out->flops = c->fl;
  out->factor_nonzeros = c->lnz;
  cholmod_free_factor(&factor, c);
  return Status::Ok();
}

}  // namespace

bool NestedDissectionPays(double amd_node_flops, int nodes, double block_size) {
  const double amd_seconds =
      amd_node_flops * block_size * block_size * block_size / kFlopsPerSecond;
  return amd_seconds > 2.0 * kPartitionSecondsPerNode * nodes;
}

Status ChooseEliminationOrder(const std::vector<std::vector<int>>& adjacency, double block_size,
                              OrderingMethod method, EliminationOrder* out) {
  const int n = static_cast<int>(adjacency.size());
  LowerPattern pattern;
  CAIRN_RETURN_IF_ERROR(pattern.Build(adjacency));
  if (n < 2) {
    EliminationOrder natural;
    natural.order.resize(n);
    std::iota(natural.order.begin(), natural.order.end(), 0);
    natural.method = "natural";
    *out = std::move(natural);
    return Status::Ok();
  }
  if (method == OrderingMethod::kNestedDissection)
    return Analyze(pattern.view(), CHOLMOD_METIS, "metis", out);
  EliminationOrder amd;
  CAIRN_RETURN_IF_ERROR(Analyze(pattern.view(), CHOLMOD_AMD, "amd", &amd));
  if (method == OrderingMethod::kAuto && NestedDissectionPays(amd.flops, n, block_size)) {
    // A failed partitioning (CHOLMOD without METIS, out of memory) leaves AMD's order.
    EliminationOrder dissection;
    const Status partitioned = Analyze(pattern.view(), CHOLMOD_METIS, "metis", &dissection);
    if (partitioned.ok() && dissection.flops < amd.flops) {
      *out = std::move(dissection);
      return Status::Ok();
    }
  }
  *out = std::move(amd);
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
