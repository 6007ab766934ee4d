#ifndef CAIRN_CLI_OPENMP_SERIAL_H_
#define CAIRN_CLI_OPENMP_SERIAL_H_

namespace cairn {
namespace cli {

// Debian 12's CHOLMOD (SuiteSparse 5.12) runs parts of its supernodal factorization with a
// compile-time team of 4 OpenMP threads, whatever OMP_NUM_THREADS says; on a 2-core machine
// that costs more than it gains (sphere2500: CPU time -43% serial, see docs/benchmarks.md).
//
// For executables, first thing in main() (Start in startup.h does it): when OMP_THREAD_LIMIT is
// unset, makes every OpenMP parallel region of this thread serial (max-active-levels 0, which a
// num_threads clause cannot override); when it is set (to anything), leaves OpenMP alone, so a
// user can choose another team size with OMP_THREAD_LIMIT. The library itself never changes
// OpenMP's settings: an embedding program decides.
void MakeOpenMpSerialUnlessLimited();

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_OPENMP_SERIAL_H_
