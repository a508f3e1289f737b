// The thread CPU clock behind --stats' lobe times (core/thread_cpu_clock.h):
// a thread that waits uses no CPU time, one that computes does, and another
// thread's work is not counted.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/thread_cpu_clock.h"

using namespace fsdiff;

namespace {

// About `iterations` dependent floating-point operations.
double busy(int iterations) {
    double x = 1.0;
    for (int i = 0; i < iterations; ++i)
        x = std::sqrt(x + 1.0);
    return x;
}

}  // namespace

TEST_CASE(
    "thread cpu clock: waiting costs none, computing does, other threads' work is not counted",
    "[unit]") {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    // Waiting: another thread computes for at least 0.2 s of its own CPU
    // time while this one is blocked in join().
    std::thread worker([] {
        const double t0 = thread_cpu_seconds();
        volatile double sink = 0.0;
        while (thread_cpu_seconds() - t0 < 0.2)
            sink = sink + busy(100000);
    });
    worker.join();
    const double waited_cpu = thread_cpu_seconds() - cpu0;
    const double waited_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    INFO("waited: " << waited_wall << " s wall, " << waited_cpu << " s of this thread's CPU");
    CHECK(waited_wall >= 0.2);
    CHECK(waited_cpu < 0.05);
    // Computing: the clock advances, by no more than the wall time.
    const auto wall1 = std::chrono::steady_clock::now();
    const double cpu1 = thread_cpu_seconds();
    volatile double sink = busy(20000000);
    (void)sink;
    const double computed_cpu = thread_cpu_seconds() - cpu1;
    const double computed_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall1).count();
    INFO("computed: " << computed_wall << " s wall, " << computed_cpu << " s CPU");
    CHECK(computed_cpu > 0.0);
    CHECK(computed_cpu <= computed_wall + 1e-3);
}
