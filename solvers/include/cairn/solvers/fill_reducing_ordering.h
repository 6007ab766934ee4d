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
  std::string method;      // "amd", "metis" (nested dissection) or "natural" (fewer than two nodes)
  double flops = 0.0;      // CHOLMOD's flop count of the node-level factor for `order`
  double factor_nonzeros = 0.0;  // nonzeros of the node-level factor
};

enum class OrderingMethod {
  // AMD, and nested dissection too when AMD's factor is costly enough that a better order can
  // repay the partitioning (kNestedDissectionPays); the one with fewer flops is kept.
  kAuto,
  kAmd,               // approximate minimum degree alone
  kNestedDissection,  // METIS' nested dissection alone (CHOLMOD_METIS)
};

// kAuto's rule: nested dissection is tried when AMD's factorization, estimated at its block
// flops (node flops times block_size^3) over kFlopsPerSecond, exceeds twice the partitioning's
// estimated time, kPartitionSecondsPerNode per node. Measured here (one core): METIS orders a
// 100,000-vertex Manhattan graph in 0.49 s with 4x fewer flops than AMD; on city10000 it takes
// 35 ms to save 16% of a 50 ms factorization, so it is skipped there.
constexpr double kFlopsPerSecond = 2e9;
constexpr double kPartitionSecondsPerNode = 5e-6;
bool NestedDissectionPays(double amd_node_flops, int nodes, double block_size);

// Analyzes the structure with CHOLMOD and returns the order `method` asks for. `adjacency[i]`
// lists the neighbours of node i (symmetric; self loops and repeats are ignored); block_size is
// the typical number of scalars per node. Fails on an out-of-range neighbour or when CHOLMOD
// fails (out of memory).
Status ChooseEliminationOrder(const std::vector<std::vector<int>>& adjacency, double block_size,
                              OrderingMethod method, EliminationOrder* out);
inline Status ChooseEliminationOrder(const std::vector<std::vector<int>>& adjacency,
                                     double block_size, EliminationOrder* out) {
  return ChooseEliminationOrder(adjacency, block_size, OrderingMethod::kAuto, out);
}

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_FILL_REDUCING_ORDERING_H_
