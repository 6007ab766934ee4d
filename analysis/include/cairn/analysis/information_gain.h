#ifndef CAIRN_ANALYSIS_INFORMATION_GAIN_H_
#define CAIRN_ANALYSIS_INFORMATION_GAIN_H_

#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "cairn/analysis/edge_weights.h"
#include "cairn/core/factor.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Information gain of candidate new edges (a candidate trajectory's loop closures between poses
// already in the graph), without refactorizing the graph: for edges with incidence columns
// A = [e_i - e_j] (reduced: removed vertices' entries dropped) and weights W,
//   delta tau = log det(L + A W A^T) - log det L = log det(I + W^1/2 A^T L^-1 A W^1/2)
// (matrix determinant lemma), with A^T L^-1 A = Z^T Z, Z = L_c^-1 P A: one half solve per
// edge on the existing factor (nested dissection, whose shallow elimination tree keeps half
// solves short), then a |set| x |set| dense determinant. A set of more than
// InformationGainOptions::max_lemma_edges edges whose |set|^2 also exceeds the nonzeros of L's
// factor is instead measured as log det(L + A W A^T) - log det L, factorizing L + A W A^T afresh
// (sparse, CHOLMOD in a fill-reducing order), so memory and time follow the factor's size; its
// gain is a difference of two log-determinants, so its absolute error grows with the number of
// pivots (a weak set's gain of 1e-10 can come out as 0), and it is never below 0. A set whose
// factor would exceed max_factor_nonzeros is refused with a Status naming both numbers. Per part;
// the D-optimality approximation's gain is d_t dtau_t + d_r dtau_r. T-optimality's gain is exact
// and needs no factor: sum over edges of (d_t w_t + d_r w_r) times the number of non-removed
// endpoints.

struct CandidateSet {
  std::string name;
  std::vector<Factor> factors;  // binary relative-pose factors between vertices of the graph
};

struct InformationGain {
  std::string name;
  int edges = 0;
  double translation_tau_gain = 0.0;  // dtau_t
  double rotation_tau_gain = 0.0;     // dtau_r
  double d_opt_gain = 0.0;            // d_t dtau_t + d_r dtau_r
  double t_opt_gain = 0.0;
};

struct InformationGainOptions {
  // Sets of at most this many edges use the lemma (a dense |set| x |set| matrix, 32 KB at 64),
  // and so do larger ones while |set|^2 is at most the nonzeros of the graph's factor (unless
  // lemma_within_factor_size is false: then every larger set is refactorized).
  int max_lemma_edges = 64;
  bool lemma_within_factor_size = true;
  // Larger sets: the most nonzeros their factor of L + A W A^T may hold (12 bytes each in
  // memory: 5e7 is 600 MB); more is refused (InvalidArgument).
  double max_factor_nonzeros = 5e7;
  Status Validate() const;
};

// Evaluates candidate sets against one factorization of the base graph's reduced Laplacians.
// Evaluate is const but reuses internal buffers: one evaluator per thread.
class InformationGainEvaluator {
 public:
  InformationGainEvaluator();
  ~InformationGainEvaluator();
  InformationGainEvaluator(const InformationGainEvaluator&) = delete;
  InformationGainEvaluator& operator=(const InformationGainEvaluator&) = delete;

  // Factorizes the reduced Laplacians of `base` (kept by reference: must outlive this).
  Status Init(const GraphStructure& base,
              const InformationGainOptions& options = InformationGainOptions());
  // Gain of adding `edges` (analysis indices of the base, positive finite weights).
  Status Evaluate(const std::vector<WeightedEdge>& edges, InformationGain* gain) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The weighted edges of `set` in `structure`'s numbering with weights by `rule`; fails on a
// factor that is not a relative-pose factor of the structure's kind or names an unknown vertex.
Status CandidateEdges(const PoseGraph& graph, const GraphStructure& structure,
                      const CandidateSet& set, WeightRule rule, std::vector<WeightedEdge>* edges);

// Gains of every set, sorted by d_opt_gain, largest first (ties by name). A set's failure is
// prefixed "candidate set '<name>'".
Status RankCandidateSets(const PoseGraph& graph, const std::vector<CandidateSet>& sets,
                         WeightRule rule, std::vector<InformationGain>* ranked,
                         const InformationGainOptions& options = InformationGainOptions());

// Candidate file: g2o edge lines of the graph's relative-pose tags ("EDGE_SE2 i j x y theta
// info...", "EDGE_SE3:QUAT i j x y z qx qy qz qw info...", the measurement is not used by the
// gain but must parse), '#' comments and blank lines ignored, and "CANDIDATE name" lines: each
// starts a new set holding the edges up to the next CANDIDATE line. Edges before the first
// CANDIDATE line, or all edges of a file without one, form one set each, named "line N".
Status ReadCandidateSets(const std::string& path, const PoseGraph& graph,
                         std::vector<CandidateSet>* sets);
Status ReadCandidateSetsFromStream(std::istream& in, const std::string& name,
                                   const PoseGraph& graph, std::vector<CandidateSet>* sets);

}  // namespace cairn

#endif  // CAIRN_ANALYSIS_INFORMATION_GAIN_H_
