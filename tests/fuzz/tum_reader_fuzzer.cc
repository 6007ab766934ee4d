// libFuzzer target: the input is a TUM trajectory ("timestamp tx ty tz qx qy qz qw" lines). An
// accepted trajectory must pass CheckTrajectory (what ReadTrajectory promises), and is then
// matched with itself by timestamp and evaluated (ATE, RPE) as cairn_evaluate does.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"
#include "fuzz_graph_input.h"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  cairn::fuzz::QuietLogging();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  cairn::Trajectory trajectory;
  if (!cairn::ReadTrajectoryFromStream(in, "fuzz.tum", cairn::TrajectoryFormat::kTum, &trajectory)
           .ok())
    return 0;
  const cairn::Status valid = cairn::CheckTrajectory(trajectory);
  if (!valid.ok()) cairn::fuzz::Die("an accepted TUM file fails CheckTrajectory", valid.ToString());
  std::vector<cairn::PosePair> pairs;
  if (!cairn::AssociateByTimestamp(trajectory, trajectory, 0.02, &pairs).ok()) return 0;
  for (const cairn::AlignmentType type :
       {cairn::AlignmentType::kSE3, cairn::AlignmentType::kSim3, cairn::AlignmentType::kNone}) {
    cairn::AteResult ate;
    if (!cairn::ComputeAte(pairs, type, &ate).ok()) continue;
    cairn::RpeResult rpe;
    (void)cairn::ComputeRpe(pairs, 1, ate.alignment, &rpe);
  }
  return 0;
}
