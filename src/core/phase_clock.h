// The clock of the per-phase times of --stats (footprint queries, lobe
// constructions, a lobe's evaluation): the steady clock, read through the
// vDSO in tens of nanoseconds. Wall time: on a loaded machine a phase's
// time includes the time its thread waited for a core. The thread CPU
// clock (clock_gettime(CLOCK_THREAD_CPUTIME_ID)) is a system call on
// Linux; read at every footprint query it cost 14 s of system time in a
// 31 CPU s camera render of the grey street canyon (docs/BENCHMARKS.md,
// "The procedural city: first measures").
#pragma once

#include <chrono>

namespace fsdiff {

/// Seconds on a monotonic clock, for differences.
inline double phase_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace fsdiff
