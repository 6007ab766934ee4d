#ifndef CAIRN_CLI_PEAK_MEMORY_H_
#define CAIRN_CLI_PEAK_MEMORY_H_

namespace cairn {
namespace cli {

// Peak resident set size of the process so far, in MB (getrusage's ru_maxrss).
double PeakRssMegabytes();

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_PEAK_MEMORY_H_
