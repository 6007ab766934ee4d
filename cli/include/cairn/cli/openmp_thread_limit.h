#ifndef CAIRN_CLI_OPENMP_THREAD_LIMIT_H_
#define CAIRN_CLI_OPENMP_THREAD_LIMIT_H_

namespace cairn {
namespace cli {

// Debian 12's CHOLMOD (SuiteSparse 5.12) runs parts of its supernodal factorization with a
// compile-time team of 4 OpenMP threads, whatever OMP_NUM_THREADS says; on a 2-core machine
// that costs more than it gains (sphere2500: CPU time -43% with the cap, see
// docs/benchmarks.md). Only OMP_THREAD_LIMIT caps it, and libgomp reads it once, when it is
// loaded, so a process cannot set it for itself afterwards.
//
// For executables: first thing in main(), as Start (startup.h) does. When OMP_THREAD_LIMIT is
// unset, sets it to 1 and re-executes the program (same argv); when it is set (to anything),
// does nothing, so a user can choose another value. Returns only when no re-execution happened
// or it failed.
void ReexecWithOpenMpThreadLimit(char** argv);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_OPENMP_THREAD_LIMIT_H_
