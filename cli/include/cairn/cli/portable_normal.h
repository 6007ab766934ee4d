#ifndef CAIRN_CLI_PORTABLE_NORMAL_H_
#define CAIRN_CLI_PORTABLE_NORMAL_H_

#include <cmath>
#include <cstdint>
#include <random>

namespace cairn {
namespace cli {

// Standard normal draws that are the same with every standard library, for generators whose
// output is committed (tests/graphs/make_landmarks_se3.cc, examples/range_beacon/
// make_beacon_walk.cc): std::mt19937 is specified to the bit, std::normal_distribution is not, so
// the normals are Box-Muller pairs of uniforms in (0, 1) taken straight from the engine.
// Header-only, so a standalone generator needs only this include directory.
class PortableNormal {
 public:
  explicit PortableNormal(uint32_t seed) : engine_(seed) {}

  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = Uniform(), u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    spare_ = radius * std::sin(2 * M_PI * u2);
    has_spare_ = true;
    return radius * std::cos(2 * M_PI * u2);
  }

  // Uniform in (0, 1), from the same engine.
  double Uniform() { return (engine_() + 0.5) / 4294967296.0; }

 private:
  std::mt19937 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_PORTABLE_NORMAL_H_
