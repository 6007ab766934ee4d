// cairn_evaluate: compares an estimated trajectory with a ground truth the way the TUM RGB-D
// benchmark tools do: absolute trajectory error (ATE) after a rigid or similarity alignment,
// and relative pose error (RPE) over a step of --delta poses. Reads g2o vertex files and TUM
// trajectories ("timestamp tx ty tz qx qy qz qw"); can write the aligned estimate as TUM.
//
//   cairn_evaluate --estimate=optimized.g2o --groundtruth=truth.g2o --json=eval.json
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/output_paths.h"
#include "cairn/cli/startup.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"

DEFINE_string(estimate, "", "estimated trajectory (.g2o vertices, or TUM .tum/.txt)");
DEFINE_string(groundtruth, "", "ground-truth trajectory (.g2o vertices, or TUM .tum/.txt)");
DEFINE_string(estimate_format, "auto", "auto (from the extension), tum, g2o");
DEFINE_string(groundtruth_format, "auto", "auto (from the extension), tum, g2o");
DEFINE_string(match, "",
              "how poses are paired: id or timestamp; empty: id when both files are g2o, else "
              "timestamp");
DEFINE_double(max_time_difference, 0.02,
              "timestamp matching: largest |t_estimate - t_groundtruth| paired, seconds");
DEFINE_string(alignment, "se3",
              "se3 (rigid, TUM evaluate_ate.py), sim3 (with scale) or none, fitted on the matched "
              "positions (Umeyama)");
DEFINE_int32(delta, 1, "RPE step, in matched poses (ids or frames when they are consecutive)");
DEFINE_string(json, "", "also write the results as a flat JSON object to this path");
DEFINE_string(write_aligned, "", "write the whole aligned estimate as a TUM trajectory here");

namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

using cairn::cli::Fail;
using cairn::cli::Json;

struct Input {
  cairn::Trajectory trajectory;
  cairn::TrajectoryFormat format = cairn::TrajectoryFormat::kAuto;  // resolved
};

cairn::Status Load(const std::string& flag, const std::string& path, const std::string& format_name,
                   Input* input) {
  if (path.empty()) return cairn::Status::InvalidArgument("--" + flag + " is required");
  cairn::TrajectoryFormat format;
  CAIRN_RETURN_IF_ERROR(
      cairn::ParseTrajectoryFormat(format_name, &format).WithPrefix("--" + flag + "_format"));
  CAIRN_RETURN_IF_ERROR(cairn::ResolveTrajectoryFormat(path, format, &input->format));
  return cairn::ReadTrajectory(path, input->format, &input->trajectory);
}

cairn::Status Associate(const Input& estimate, const Input& groundtruth, std::string* match,
                        std::vector<cairn::PosePair>* pairs) {
  *match = FLAGS_match;
  if (match->empty()) {
    const bool both_g2o = estimate.format == cairn::TrajectoryFormat::kG2o &&
                          groundtruth.format == cairn::TrajectoryFormat::kG2o;
    *match = both_g2o ? "id" : "timestamp";
  }
  // --match was checked before reading (CheckFlags).
  if (*match == "id") {
    return cairn::AssociateById(estimate.trajectory, groundtruth.trajectory, pairs);
  }
  return cairn::AssociateByTimestamp(estimate.trajectory, groundtruth.trajectory,
                                     FLAGS_max_time_difference, pairs);
}

// Before any work: the flags that are only used after reading (--match, the formats,
// --max_time_difference) name something valid.
cairn::Status CheckFlags() {
  if (!FLAGS_match.empty() && FLAGS_match != "id" && FLAGS_match != "timestamp") {
    return cairn::Status::InvalidArgument("unknown --match '" + FLAGS_match + "' (id, timestamp)");
  }
  if (!std::isfinite(FLAGS_max_time_difference) || FLAGS_max_time_difference < 0.0) {
    return cairn::Status::InvalidArgument("--max_time_difference must be finite and >= 0, got " +
                                          std::to_string(FLAGS_max_time_difference));
  }
  cairn::TrajectoryFormat format;
  CAIRN_RETURN_IF_ERROR(
      cairn::ParseTrajectoryFormat(FLAGS_estimate_format, &format).WithPrefix("--estimate_format"));
  return cairn::ParseTrajectoryFormat(FLAGS_groundtruth_format, &format)
      .WithPrefix("--groundtruth_format");
}

void PrintRow(const char* name, const cairn::ErrorStatistics& s, double factor) {
  std::printf("%-16s %7d %11.6g %11.6g %11.6g %11.6g %11.6g %11.6g\n", name, s.count,
              factor * s.rmse, factor * s.mean, factor * s.median, factor * s.std, factor * s.min,
              factor * s.max);
}

void AddStatistics(const std::string& prefix, const cairn::ErrorStatistics& s, Json* json) {
  json->update({{prefix + "_count", s.count},
                {prefix + "_rmse", s.rmse},
                {prefix + "_mean", s.mean},
                {prefix + "_median", s.median},
                {prefix + "_std", s.std},
                {prefix + "_min", s.min},
                {prefix + "_max", s.max}});
}

int Main(int argc, char** argv) {
  cairn::cli::Start("ATE/RPE of a trajectory: cairn_evaluate --estimate=FILE --groundtruth=FILE",
                    &argc, &argv, cairn::cli::OpenMp::kAsIs);

  cairn::AlignmentType alignment_type;
  cairn::Status status = cairn::ParseAlignmentType(FLAGS_alignment, &alignment_type);
  if (status.ok()) status = CheckFlags();
  if (status.ok() && FLAGS_delta < 1) {
    status =
        cairn::Status::InvalidArgument("--delta must be >= 1, got " + std::to_string(FLAGS_delta));
  }
  if (status.ok()) {
    status =
        cairn::cli::CheckOutputs({{"json", FLAGS_json}, {"write_aligned", FLAGS_write_aligned}});
  }
  if (status.ok()) {
    status = cairn::cli::CheckOutputsAreNotInputs(
        {{"json", FLAGS_json}, {"write_aligned", FLAGS_write_aligned}},
        {{"estimate", FLAGS_estimate}, {"groundtruth", FLAGS_groundtruth}});
  }
  if (!status.ok()) return Fail(status);

  Input estimate, groundtruth;
  status = Load("estimate", FLAGS_estimate, FLAGS_estimate_format, &estimate);
  if (status.ok()) {
    status = Load("groundtruth", FLAGS_groundtruth, FLAGS_groundtruth_format, &groundtruth);
  }
  if (!status.ok()) return Fail(status);
  std::string match;
  std::vector<cairn::PosePair> pairs;
  status = Associate(estimate, groundtruth, &match, &pairs);
  if (!status.ok()) return Fail(status);

  cairn::AteResult ate;
  status = cairn::ComputeAte(pairs, alignment_type, &ate);
  if (!status.ok()) {
    return Fail(status.WithPrefix("ATE (--alignment=" + FLAGS_alignment + ")"));
  }
  cairn::RpeResult rpe;
  status = cairn::ComputeRpe(pairs, FLAGS_delta, ate.alignment, &rpe);
  if (!status.ok()) return Fail(status);

  // Both outputs or neither (cairn/core/atomic_file.h).
  cairn::AtomicFileSet outputs;
  if (!FLAGS_write_aligned.empty()) {
    cairn::Trajectory aligned = estimate.trajectory;
    for (cairn::StampedPose& stamped : aligned.poses) {
      stamped.pose = ate.alignment.Apply(stamped.pose);
    }
    status = cairn::WriteTum(FLAGS_write_aligned, aligned, &outputs);
    if (!status.ok()) return Fail(status);
  }

  const cairn::Alignment& a = ate.alignment;
  std::printf("estimate         %s (%s, %zu poses)\n", FLAGS_estimate.c_str(),
              cairn::TrajectoryFormatName(estimate.format), estimate.trajectory.poses.size());
  std::printf("ground truth     %s (%s, %zu poses)\n", FLAGS_groundtruth.c_str(),
              cairn::TrajectoryFormatName(groundtruth.format), groundtruth.trajectory.poses.size());
  if (match == "id") {
    std::printf("matched          %zu poses by id\n", pairs.size());
  } else {
    std::printf("matched          %zu poses by timestamp (|dt| <= %g s)\n", pairs.size(),
                FLAGS_max_time_difference);
  }
  std::printf(
      "alignment        %s: scale %.9g, rotation %.6g deg, translation [%.6g %.6g %.6g] m\n",
      cairn::AlignmentTypeName(alignment_type), a.scale, kDegreesPerRadian * a.RotationAngle(),
      a.translation.x(), a.translation.y(), a.translation.z());
  std::printf("RPE delta        %d\n\n", rpe.delta);
  std::printf("%-16s %7s %11s %11s %11s %11s %11s %11s\n", "error", "count", "rmse", "mean",
              "median", "std", "min", "max");
  PrintRow("ATE (m)", ate.statistics, 1.0);
  PrintRow("RPE trans (m)", rpe.translation, 1.0);
  PrintRow("RPE rot (rad)", rpe.rotation, 1.0);
  PrintRow("RPE rot (deg)", rpe.rotation, kDegreesPerRadian);
  if (!FLAGS_write_aligned.empty()) {
    std::printf("\naligned estimate %s\n", FLAGS_write_aligned.c_str());
  }

  Json json = {{"estimate", FLAGS_estimate},
               {"groundtruth", FLAGS_groundtruth},
               {"estimate_format", cairn::TrajectoryFormatName(estimate.format)},
               {"groundtruth_format", cairn::TrajectoryFormatName(groundtruth.format)},
               {"match", match},
               {"max_time_difference", FLAGS_max_time_difference},
               {"matched", pairs.size()},
               {"alignment", cairn::AlignmentTypeName(alignment_type)},
               {"alignment_scale", a.scale},
               {"alignment_rotation_deg", kDegreesPerRadian * a.RotationAngle()},
               {"alignment_translation_x", a.translation.x()},
               {"alignment_translation_y", a.translation.y()},
               {"alignment_translation_z", a.translation.z()},
               {"delta", rpe.delta},
               {"converged", true}};  // no iterative solve (cli/json_output.h)
  AddStatistics("ate", ate.statistics, &json);
  AddStatistics("rpe_trans", rpe.translation, &json);
  AddStatistics("rpe_rot_rad", rpe.rotation, &json);
  status = cairn::cli::WriteJson(FLAGS_json, json, &outputs);
  if (status.ok()) status = outputs.Commit();
  if (!status.ok()) return Fail(status);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cairn::cli::RunGuarded(Main, argc, argv); }
