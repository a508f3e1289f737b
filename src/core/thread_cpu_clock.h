// The calling thread's CPU time, for the per-phase times of --stats: on a
// loaded machine a phase's wall time includes the time its thread waited
// for a core, and summed over threads it does not add up to anything; CPU
// time does (issue 12). POSIX clock_gettime(CLOCK_THREAD_CPUTIME_ID), a
// system call of a few hundred ns: taken per lobe (hundreds of
// microseconds), not per ray.
#pragma once

#include <ctime>

namespace fsdiff {

/// Seconds of CPU time the calling thread has used since it started.
inline double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace fsdiff
