#ifndef CAIRN_BENCHMARKS_PEAK_MEMORY_H_
#define CAIRN_BENCHMARKS_PEAK_MEMORY_H_

namespace cairn {
namespace internal {

// Peak resident set size of the process so far, in MB (getrusage's ru_maxrss).
double PeakRssMegabytes();

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_PEAK_MEMORY_H_
