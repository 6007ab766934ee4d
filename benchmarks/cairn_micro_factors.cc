// cairn_micro_factors: the cost of one CostFunction::Evaluate() with Jacobians, per edge, for
// cairn's relative-pose factors (one ambient block per pose: SE2 [x y theta], SE3
// [x y z qx qy qz qw]) and for the Ceres-example-style baseline's (SE2: x, y, yaw blocks; SE3:
// position and quaternion blocks), and for cairn's autodiff SE2 and SE3 functors beside their
// analytic costs. All compute g2o's error, so their residuals and their Jacobians in the manifold's
// tangent space (ambient Jacobian times PlusJacobian, what a solve uses) are the same numbers;
// main() checks that before timing. Only Evaluate() is timed, not the PlusJacobian product.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "benchmarks/ceres_baseline.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se2_error.h"
#include "cairn/factors/relative_pose_se3.h"
#include "cairn/factors/relative_pose_se3_error.h"
#include "cairn/version.h"

namespace {

// A fixed, generic edge: poses away from identity, a measurement near their relative pose (so
// the error is small but non-zero) and a dense, well-conditioned information matrix.
template <int kSize>
Eigen::Matrix<double, kSize, kSize> DenseInformation() {
  Eigen::Matrix<double, kSize, kSize> a;
  for (int i = 0; i < kSize; ++i) {
    for (int j = 0; j < kSize; ++j) a(i, j) = std::sin(1.0 + 3 * i + 7 * j);
  }
  return a * a.transpose() + 10.0 * Eigen::Matrix<double, kSize, kSize>::Identity();
}

struct SE2Edge {
  double a[3] = {1.0, -2.0, 0.7};
  double b[3] = {2.5, -1.0, 2.9};
  cairn::SE2 measurement = cairn::SE2(1.4, -0.6, 2.1);
  Eigen::Matrix3d information = DenseInformation<3>();
};

struct SE3Edge {
  double a[7];
  double b[7];
  cairn::SE3 measurement;
  Eigen::Matrix<double, 6, 6> information = DenseInformation<6>();

  SE3Edge() {
    const cairn::SE3 pose_a(
        Eigen::Vector3d(1.0, -2.0, 0.5),
        Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
    const cairn::SE3 pose_b(
        Eigen::Vector3d(2.5, -1.0, 0.9),
        Eigen::Quaterniond(Eigen::AngleAxisd(1.9, Eigen::Vector3d(-1, 0, 2).normalized())));
    pose_a.ToArray(a);
    pose_b.ToArray(b);
    const cairn::SE3 noise(
        Eigen::Vector3d(0.01, -0.02, 0.03),
        Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d(0, 1, 1).normalized())));
    measurement = pose_a.Between(pose_b) * noise;
  }
};

// Storage for one Evaluate() call: parameter pointers and a Jacobian per block.
class Evaluation {
 public:
  Evaluation(const ceres::CostFunction& cost, std::vector<const double*> parameters)
      : cost_(cost), parameters_(std::move(parameters)), residuals_(cost.num_residuals()) {
    for (int size : cost.parameter_block_sizes()) {
      jacobian_storage_.emplace_back(cost.num_residuals() * size);
    }
    for (std::vector<double>& jacobian : jacobian_storage_) jacobians_.push_back(jacobian.data());
  }

  bool Run() { return cost_.Evaluate(parameters_.data(), residuals_.data(), jacobians_.data()); }
  const std::vector<double>& residuals() const { return residuals_; }
  // d residual(r) / d (ambient parameter k), k counting through the blocks in order.
  double Jacobian(int r, int k) const {
    for (size_t block = 0; block < jacobian_storage_.size(); ++block) {
      const int size = cost_.parameter_block_sizes()[block];
      if (k < size) return jacobian_storage_[block][r * size + k];
      k -= size;
    }
    return NAN;
  }
  int ambient_size() const {
    int sum = 0;
    for (int size : cost_.parameter_block_sizes()) sum += size;
    return sum;
  }

 private:
  const ceres::CostFunction& cost_;
  std::vector<const double*> parameters_;
  std::vector<double> residuals_;
  std::vector<std::vector<double>> jacobian_storage_;
  std::vector<double*> jacobians_;
};

std::unique_ptr<ceres::CostFunction> CairnSE2(const SE2Edge& e) {
  return cairn::MakeRelativePoseSE2Cost(e.measurement, e.information);
}
std::unique_ptr<ceres::CostFunction> CairnSE2Autodiff(const SE2Edge& e) {
  const Eigen::Matrix3d sqrt_information = e.information.llt().matrixU();
  return std::make_unique<ceres::AutoDiffCostFunction<cairn::RelativePoseSE2Error, 3, 3, 3>>(
      new cairn::RelativePoseSE2Error(
          Eigen::Vector3d(e.measurement.t.x(), e.measurement.t.y(), e.measurement.theta),
          sqrt_information));
}
std::unique_ptr<ceres::CostFunction> BaselineSE2(const SE2Edge& e) {
  return cairn::internal::MakeBaselineSE2Cost(
      Eigen::Vector3d(e.measurement.t.x(), e.measurement.t.y(), e.measurement.theta),
      e.information);
}
std::unique_ptr<ceres::CostFunction> CairnSE3(const SE3Edge& e) {
  return cairn::MakeRelativePoseSE3Cost(e.measurement, e.information);
}
std::unique_ptr<ceres::CostFunction> CairnSE3Autodiff(const SE3Edge& e) {
  const Eigen::Matrix<double, 6, 6> sqrt_information = e.information.llt().matrixU();
  return std::make_unique<ceres::AutoDiffCostFunction<cairn::RelativePoseSE3Error, 6, 7, 7>>(
      new cairn::RelativePoseSE3Error(e.measurement.t, e.measurement.q, sqrt_information));
}
std::unique_ptr<ceres::CostFunction> BaselineSE3(const SE3Edge& e) {
  return cairn::internal::MakeBaselineSE3Cost(e.measurement.t, e.measurement.q, e.information);
}

// cairn: one block per pose; baseline: the same ambient values split into the example's blocks.
template <typename Edge>
std::vector<const double*> CairnBlocks(const Edge& e) {
  return {e.a, e.b};
}
std::vector<const double*> BaselineSE2Blocks(const SE2Edge& e) {
  return {e.a, e.a + 1, e.a + 2, e.b, e.b + 1, e.b + 2};
}
std::vector<const double*> BaselineSE3Blocks(const SE3Edge& e) {
  return {e.a, e.a + 3, e.b, e.b + 3};
}

void TimeEvaluate(benchmark::State& state, const ceres::CostFunction& cost,
                  std::vector<const double*> blocks) {
  Evaluation evaluation(cost, std::move(blocks));
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluation.Run());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());  // items = edges
}

// A timed cost: the benchmark's name, the cost for the fixed edge and the blocks it evaluates.
template <typename Edge>
struct Timed {
  const char* name;
  std::unique_ptr<ceres::CostFunction> (*cost)(const Edge&);
  std::vector<const double*> (*blocks)(const Edge&);
};

template <typename Edge>
void Register(const Timed<Edge>& timed) {
  benchmark::RegisterBenchmark(timed.name, [timed](benchmark::State& state) {
    const Edge edge;
    TimeEvaluate(state, *timed.cost(edge), timed.blocks(edge));
  });
}

void RegisterBenchmarks() {
  for (const Timed<SE2Edge>& timed :
       {Timed<SE2Edge>{"BM_CairnSE2", CairnSE2, CairnBlocks},
        Timed<SE2Edge>{"BM_CairnSE2Autodiff", CairnSE2Autodiff, CairnBlocks},
        Timed<SE2Edge>{"BM_BaselineSE2", BaselineSE2, BaselineSE2Blocks}}) {
    Register(timed);
  }
  for (const Timed<SE3Edge>& timed :
       {Timed<SE3Edge>{"BM_CairnSE3", CairnSE3, CairnBlocks},
        Timed<SE3Edge>{"BM_CairnSE3Autodiff", CairnSE3Autodiff, CairnBlocks},
        Timed<SE3Edge>{"BM_BaselineSE3", BaselineSE3, BaselineSE3Blocks}}) {
    Register(timed);
  }
}

// Residuals and tangent-space Jacobian of one evaluation: each pose's ambient columns (in
// order a, b) times its manifold's PlusJacobian at the pose.
Eigen::MatrixXd TangentResult(Evaluation* evaluation, const double* a, const double* b, bool se3) {
  if (!evaluation->Run()) return Eigen::MatrixXd();
  const int ambient = se3 ? 7 : 3, tangent = se3 ? 6 : 3, rows = se3 ? 6 : 3;
  Eigen::MatrixXd jacobian(rows, 2 * ambient);
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < 2 * ambient; ++k) jacobian(r, k) = evaluation->Jacobian(r, k);
  }
  Eigen::MatrixXd result(rows, 1 + 2 * tangent);
  for (int r = 0; r < rows; ++r) result(r, 0) = evaluation->residuals()[r];
  const cairn::SE3Manifold se3_manifold;
  const cairn::SE2Manifold se2_manifold;
  const ceres::Manifold& manifold =
      se3 ? static_cast<const ceres::Manifold&>(se3_manifold) : se2_manifold;
  const double* poses[2] = {a, b};
  for (int pose = 0; pose < 2; ++pose) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> plus(ambient, tangent);
    manifold.PlusJacobian(poses[pose], plus.data());
    result.middleCols(1 + pose * tangent, tangent) =
        jacobian.middleCols(pose * ambient, ambient) * plus;
  }
  return result;
}

// Largest difference between two costs' residuals and tangent Jacobians; 0 up to rounding.
double MaxDifference(const ceres::CostFunction& first, std::vector<const double*> first_blocks,
                     const ceres::CostFunction& second, std::vector<const double*> second_blocks,
                     const double* a, const double* b, bool se3) {
  Evaluation x(first, std::move(first_blocks));
  Evaluation y(second, std::move(second_blocks));
  const Eigen::MatrixXd rx = TangentResult(&x, a, b, se3), ry = TangentResult(&y, a, b, se3);
  if (rx.size() == 0 || ry.size() == 0) return INFINITY;
  return (rx - ry).cwiseAbs().maxCoeff();
}

}  // namespace

int main(int argc, char** argv) {
  // Google Benchmark owns the other flags (--help lists them); --version is every cairn
  // executable's.
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--version") {
      std::printf("cairn_micro_factors %s\n", cairn::VersionString());
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const SE2Edge se2;
  const SE3Edge se3;
  const double se2_difference = MaxDifference(*CairnSE2(se2), CairnBlocks(se2), *BaselineSE2(se2),
                                              BaselineSE2Blocks(se2), se2.a, se2.b, /*se3=*/false);
  const double se3_difference = MaxDifference(*CairnSE3(se3), CairnBlocks(se3), *BaselineSE3(se3),
                                              BaselineSE3Blocks(se3), se3.a, se3.b, /*se3=*/true);
  const double autodiff_difference =
      MaxDifference(*CairnSE3(se3), CairnBlocks(se3), *CairnSE3Autodiff(se3), CairnBlocks(se3),
                    se3.a, se3.b, /*se3=*/true);
  const double se2_autodiff_difference =
      MaxDifference(*CairnSE2(se2), CairnBlocks(se2), *CairnSE2Autodiff(se2), CairnBlocks(se2),
                    se2.a, se2.b, /*se3=*/false);
  std::printf(
      "max |difference| of residuals and tangent Jacobians: cairn vs baseline SE2 %.2e, "
      "SE3 %.2e; cairn vs its autodiff functor SE2 %.2e, SE3 %.2e\n",
      se2_difference, se3_difference, se2_autodiff_difference, autodiff_difference);
  std::fflush(stdout);
  if (!(se2_difference < 1e-9 && se3_difference < 1e-9 && autodiff_difference < 1e-9 &&
        se2_autodiff_difference < 1e-9)) {
    std::fprintf(stderr, "cairn_micro_factors: cairn and baseline costs differ; not timing\n");
    return 1;
  }
  RegisterBenchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
