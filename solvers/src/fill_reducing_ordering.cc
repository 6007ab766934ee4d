#include "cairn/solvers/fill_reducing_ordering.h"

#include <algorithm>
#include <numeric>
#include <string>

#include <cholmod.h>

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

}  // namespace

Status ChooseEliminationOrder(const std::vector<std::vector<int>>& adjacency, EliminationOrder* out) {
  const int n = static_cast<int>(adjacency.size());
  EliminationOrder result;
  result.order.resize(n);
  std::iota(result.order.begin(), result.order.end(), 0);
  if (n < 2) {
    result.method = "natural";
    *out = std::move(result);
    return Status::Ok();
  }

  // The lower triangle's pattern, column by column (CHOLMOD's stype -1), diagonal included.
  std::vector<int> column_starts(n + 1, 0);
  std::vector<int> rows;
  std::vector<int> column;
  for (int j = 0; j < n; ++j) {
    column.assign(1, j);
    for (int i : adjacency[j]) {
      if (i < 0 || i >= n) {
        return Status::InvalidArgument("elimination order: node " + std::to_string(j) + " has neighbour " +
                                       std::to_string(i) + " outside 0.." + std::to_string(n - 1));
      }
      if (i > j) column.push_back(i);
    }
    std::sort(column.begin(), column.end());
    column.erase(std::unique(column.begin(), column.end()), column.end());
    rows.insert(rows.end(), column.begin(), column.end());
    column_starts[j + 1] = static_cast<int>(rows.size());
  }

  CholmodCommon common;
  cholmod_common* c = common.get();
  c->nmethods = n >= kMinNodesForNestedDissection ? 2 : 1;
  c->method[0].ordering = CHOLMOD_AMD;
  c->method[1].ordering = CHOLMOD_NESDIS;
  c->postorder = 1;
  c->supernodal = CHOLMOD_SIMPLICIAL;
  c->print = 0;

  cholmod_sparse pattern;
  std::fill(reinterpret_cast<char*>(&pattern), reinterpret_cast<char*>(&pattern) + sizeof(pattern), 0);
  pattern.nrow = static_cast<size_t>(n);
  pattern.ncol = static_cast<size_t>(n);
  pattern.nzmax = rows.size();
  pattern.p = column_starts.data();
  pattern.i = rows.data();
  pattern.stype = -1;
  pattern.itype = CHOLMOD_INT;
  pattern.xtype = CHOLMOD_PATTERN;
  pattern.dtype = CHOLMOD_DOUBLE;
  pattern.sorted = 1;
  pattern.packed = 1;

  cholmod_factor* factor = cholmod_analyze(&pattern, c);
  if (factor == nullptr || c->status < CHOLMOD_OK) {
    if (factor != nullptr) cholmod_free_factor(&factor, c);
    return Status::Internal("elimination order: CHOLMOD's analysis failed (status " +
                                     std::to_string(c->status) + ")");
  }
  const int* permutation = static_cast<const int*>(factor->Perm);
  std::copy(permutation, permutation + n, result.order.begin());
  result.method = c->method[c->selected].ordering == CHOLMOD_NESDIS ? "nesdis" : "amd";
  result.flops = c->method[c->selected].fl;
  result.factor_nonzeros = c->method[c->selected].lnz;
  cholmod_free_factor(&factor, c);
  *out = std::move(result);
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
