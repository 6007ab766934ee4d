#ifndef CAIRN_BENCHMARKS_ONLINE_REPLAY_H_
#define CAIRN_BENCHMARKS_ONLINE_REPLAY_H_

#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <ceres/problem.h>

#include "cairn/core/factor.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {
namespace internal {

// Replaying a finished pose graph as a front-end would have produced it, the way the HOG-Man
// paper (Grisetti et al., ICRA 2010) evaluates online mapping: vertices in ascending id order,
// each arriving with the factors that join it to vertices already there.

// One step of the replay: a new vertex and its factors to earlier vertices (and its own unary
// factors, e.g. priors).
struct ReplayStep {
  Vertex vertex;  // the file's estimate; the online initial guess comes from InitialGuess
  std::vector<Factor> factors;
  std::vector<size_t> factor_indices;  // each factor's index in the replayed graph
  // The factor (index into `factors`) whose measurement composed onto its other vertex gives
  // the new vertex's initial guess: the odometry edge to the previous id when there is one,
  // else the first binary factor with a predictor; -1: none (the first vertex, or only unary
  // factors), the file's estimate is used.
  int guess_factor = -1;
};

// Splits `graph` into steps in ascending vertex id order: a factor belongs to the step of its
// highest-id vertex. Fails on a factor of more than two vertices (no online order for it).
Status MakeReplaySteps(const PoseGraph& graph, std::vector<ReplayStep>* steps);

// The new vertex's initial guess (AmbientSize values into `guess`): the guess factor's
// prediction from the current estimate of its other vertex (`current`, the mapper's own
// estimate, returns null for an unknown id), or the file's estimate without a guess factor.
Status InitialGuess(const ReplayStep& step, const FactorRegistry& registry,
                    const std::function<const double*(VertexId)>& current, double* guess);

// Running statistics of per-step wall times, milliseconds.
class StepTimes {
 public:
  void Add(double milliseconds);
  int count() const { return static_cast<int>(times_.size()); }
  double Average() const;
  double StandardDeviation() const;  // population
  double Max() const;
  // The p-quantile (p in [0, 1], nearest rank) of the times: p = 0.99 is the step time 99% of
  // the steps stay within, which a rare stall of the machine does not move (unlike Max).
  double Percentile(double p) const;
  double Total() const;  // milliseconds
  const std::vector<double>& times() const { return times_; }

 private:
  std::vector<double> times_;
};

// A one-line progress bar on stderr, drawn only when stderr is a terminal (so logs and CI
// output stay clean). Redrawn at most every 1% of the steps.
class ProgressBar {
 public:
  ProgressBar(const std::string& label, int total);
  ~ProgressBar();  // ends the line
  void Update(int done);

 private:
  std::string label_;
  int total_;
  int last_permille_ = -1;
  bool enabled_;
};

// Something that consumes replay steps and keeps a map: the hierarchy, or the baseline. The
// steps' vertex and factor types are `registry`'s.
class OnlineMapper {
 public:
  explicit OnlineMapper(const FactorRegistry* registry) : registry_(registry) {}
  virtual ~OnlineMapper() = default;
  virtual Status AddStep(const ReplayStep& step) = 0;
  // The current estimate of a vertex added so far, or null.
  virtual const double* Estimate(VertexId id) const = 0;
  // The graph so far (the input's level 0) with the current estimates.
  virtual Status Graph(PoseGraph* graph) const = 0;

 protected:
  const FactorRegistry& registry() const { return *registry_; }
  // The new vertex's initial guess (InitialGuess, AmbientSize values into `guess`) from this
  // mapper's own current estimates; AddStep computes it, so it is part of the step's time.
  Status GuessOf(const ReplayStep& step, double* guess) const;

 private:
  const FactorRegistry* registry_;
};

// Feeds `steps` (at most max_steps of them; <= 0: all) to `mapper`, one AddStep per step, each
// timed with a steady clock (`times`) and, if `cpu_times` is not null, with the calling thread's
// CPU clock (CLOCK_THREAD_CPUTIME_ID: time the machine's other jobs preempt the replay does not
// count, so it is the steadier number on a shared machine). The mapper's AddStep computes the
// initial guess itself (through InitialGuess and its own estimates), so that cost is part of the
// step.
// `after_step` (may be empty) runs after step i, outside the timing: a check of the map so far.
Status RunReplay(const std::vector<ReplayStep>& steps, int max_steps, const std::string& label,
                 OnlineMapper* mapper, StepTimes* times, StepTimes* cpu_times = nullptr,
                 const std::function<Status(int)>& after_step = {});

// The baseline: after every step, the whole level-0 graph is re-optimized to convergence,
// warm-started from the previous solution. A persistent ceres::Problem grows in place (one
// residual block per factor, one parameter block per vertex, SE2/SE3 manifolds as in
// cairn::Optimize), so nothing is rebuilt between steps except what Ceres itself re-analyses
// inside Solve (the program and the sparse Cholesky's symbolic factorization): this is the
// fairest warm-started full re-optimization Ceres offers. Gauge: the first vertex is held
// constant until an absolute factor arrives (then nothing is held), or a FIX'd vertex is.
struct BaselineOptions {
  int max_iterations = 100;
  // Ceres' default tolerances (not cairn's tighter batch ones): each step stops where a
  // front-end would stop polishing a map.
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
};

class BaselineMapper final : public OnlineMapper {
 public:
  BaselineMapper(const FactorRegistry* registry, const BaselineOptions& options);
  ~BaselineMapper() override;
  Status AddStep(const ReplayStep& step) override;
  const double* Estimate(VertexId id) const override;
  Status Graph(PoseGraph* graph) const override;
  int total_iterations() const { return total_iterations_; }

 private:
  BaselineOptions options_;
  SE2Manifold se2_manifold_;
  SE3Manifold se3_manifold_;
  // Parameter blocks, one per vertex, never moved (Ceres keeps their addresses).
  std::vector<std::unique_ptr<double[]>> blocks_;
  std::vector<Vertex> vertices_;
  std::vector<Factor> factors_;
  std::unordered_map<VertexId, double*> block_of_id_;
  double* gauge_block_ = nullptr;
  bool anchored_ = false;  // an absolute factor or a FIX'd vertex holds the gauge
  int total_iterations_ = 0;
  std::unique_ptr<ceres::Problem> problem_;  // last: destroyed first
};

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_ONLINE_REPLAY_H_
