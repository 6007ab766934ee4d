// WriteCovariancesJson (covariance.h).
#include <string>

#include "cairn/core/atomic_file.h"
#include "cairn/toolkit/covariance_io.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/core/text_fields.h"

namespace cairn {

Status WriteCovariancesJson(const std::vector<VertexCovariance>& covariances, const std::string& path) {
  std::string out = "{\n  \"convention\": " +
                    JsonQuote("world-frame pose perturbation: SE2 [dx dy dtheta], SE3 [dx dy dz dphi_x dphi_y "
                              "dphi_z] with R_true = Exp(dphi) R; metres, radians; relative to the gauge") +
                    ",\n  \"vertices\": [\n";
  for (size_t v = 0; v < covariances.size(); ++v) {
    const VertexCovariance& entry = covariances[v];
    out += "    {\"id\": " + std::to_string(entry.id) + ", \"kind\": " + JsonQuote(VertexKindName(entry.kind)) +
           ", \"gauge\": " + (entry.gauge ? "true" : "false") + ", \"covariance\": [";
    for (Eigen::Index r = 0; r < entry.covariance.rows(); ++r) {
      out += r == 0 ? "[" : ", [";
      for (Eigen::Index c = 0; c < entry.covariance.cols(); ++c) {
        out += (c == 0 ? "" : ", ") + FormatDouble(entry.covariance(r, c));
      }
      out += "]";
    }
    out += v + 1 < covariances.size() ? "]},\n" : "]}\n";
  }
  out += "  ]\n}\n";
  return WriteFileAtomically(path, out);
}

}  // namespace cairn
