#ifndef CAIRN_SOLVERS_FILL_REDUCING_ORDERING_H_
#define CAIRN_SOLVERS_FILL_REDUCING_ORDERING_H_

#include <string>
#include <vector>

#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// An elimination order of the nodes of a sparse symmetric structure (one node per vertex, the
// graph of which vertices share a factor) for Cholesky factorization.
struct EliminationOrder {
  std::vector<int> order;  // order[k]: the node eliminated k-th (a permutation of 0..n-1)
  std::string method;      // "amd", "nesdis" or "natural" (fewer than two nodes)
  double flops = 0.0;      // CHOLMOD's flop count of the node-level factor for `order`
  double factor_nonzeros = 0.0;  // nonzeros of the node-level factor
};

// The nested-dissection threshold below which only AMD is tried: on small graphs nested
// dissection's partitioning costs more than it can save.
constexpr int kMinNodesForNestedDissection = 2000;

// Analyzes the structure with CHOLMOD under approximate minimum degree and, from
// kMinNodesForNestedDissection nodes up, under nested dissection (CHOLMOD's NESDIS on METIS),
// and keeps the order with the fewer factor flops. `adjacency[i]` lists the neighbours of node i
// (symmetric; self loops and repeats are ignored). Fails on an out-of-range neighbour or when
// CHOLMOD fails (out of memory).
Status ChooseEliminationOrder(const std::vector<std::vector<int>>& adjacency, EliminationOrder* out);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_FILL_REDUCING_ORDERING_H_
