// WriteCovariancesJson (covariance_io.h).
#include <string>

#include "cairn/core/atomic_file.h"
#include "cairn/core/text_fields.h"
#include "cairn/solvers/covariance_io.h"
#include "cairn/version.h"

namespace cairn {

namespace {

// [[row], [row], ...] with shortest round-trip numbers.
std::string MatrixJson(const Eigen::MatrixXd& matrix) {
  std::string out = "[";
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    out += r == 0 ? "[" : ", [";
    for (Eigen::Index c = 0; c < matrix.cols(); ++c)
      out += (c == 0 ? "" : ", ") + FormatDouble(matrix(r, c));
    out += "]";
  }
  return out + "]";
}

}  // namespace

Status WriteCovariancesJson(const std::vector<VertexCovariance>& covariances,
                            const std::vector<JointCovariance>& pairs, bool converged,
                            const std::string& path, AtomicFileSet* outputs) {
  // The strings written (the convention, the kinds' names) need no JSON escaping.
  std::string out =
      "{\n  \"schema_version\": " + std::to_string(CAIRN_JSON_SCHEMA_VERSION) +
      ",\n  \"converged\": " + (converged ? "true" : "false") +
      ",\n  \"convention\": \"world-frame pose perturbation: SE2 [dx dy dtheta], SE3 [dx dy dz "
      "dphi_x dphi_y dphi_z] with R_true = Exp(dphi) R; metres, radians; relative to the "
      "gauge\",\n  \"vertices\": [\n";
  for (size_t v = 0; v < covariances.size(); ++v) {
    const VertexCovariance& entry = covariances[v];
    out += "    {\"id\": " + std::to_string(entry.id) + ", \"kind\": \"" +
           VertexKindName(entry.kind) + "\", \"gauge\": " + (entry.gauge ? "true" : "false") +
           ", \"covariance\": " + MatrixJson(entry.covariance) +
           (v + 1 < covariances.size() ? "},\n" : "}\n");
  }
  out += "  ]";
  if (!pairs.empty()) {
    out += ",\n  \"pairs\": [\n";
    for (size_t p = 0; p < pairs.size(); ++p) {
      out += "    {\"first\": " + std::to_string(pairs[p].first) +
             ", \"second\": " + std::to_string(pairs[p].second) +
             ", \"covariance\": " + MatrixJson(pairs[p].covariance) +
             (p + 1 < pairs.size() ? "},\n" : "}\n");
    }
    out += "  ]";
  }
  out += "\n}\n";
  return WriteOrStage(outputs, path, out);
}

}  // namespace cairn
