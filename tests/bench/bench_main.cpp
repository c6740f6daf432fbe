// b21r-bench: the project's benchmarks (make bench). Each one reports the
// median of repeated runs, since shared machines are noisy; nothing here is a
// pass/fail test. Later issues add their benchmarks here (vision, VFH, the
// simulator).
//
// Timing uses std::chrono's steady clock: this is a host tool. The code under
// test runs on the fake clock (tests/fakes/clock_fake.cpp), so the superloop
// never sleeps and only its own bookkeeping is measured.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "fakes/fake_hal.hpp"
#include "log/log.hpp"
#include "superloop.hpp"

namespace {

constexpr int kRepeats = 15;

double median(double* values, int count) {
    std::sort(values, values + count);
    return count % 2 == 1 ? values[count / 2] : 0.5 * (values[count / 2 - 1] + values[count / 2]);
}

template <typename Body>
double median_ns_per_iteration(int iterations, Body body) {
    double samples[kRepeats];
    for (int r = 0; r < kRepeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < iterations; ++i) {
            body();
        }
        const auto end = std::chrono::steady_clock::now();
        samples[r] = std::chrono::duration<double, std::nano>(end - start).count() / iterations;
    }
    return median(samples, kRepeats);
}

volatile unsigned g_work;
void empty_task(void*) { g_work = g_work + 1; }

double bench_superloop_cycle() {
    fake::clock::reset();
    static fw::Superloop loop(10000);
    for (unsigned i = 0; i < 8; ++i) {
        loop.add_task({"task", i % 2 == 0 ? 1u : 10u, 0, 1000, empty_task, nullptr});
    }
    loop.start();
    return median_ns_per_iteration(100000, [] { loop.run_cycle(); });
}

double bench_log_line() {
    drv::log_reset();
    return median_ns_per_iteration(20000, [] {
        drv::log_printf(drv::LogLevel::info, "health: link=%s load=%d permille", "ok", 42);
        (void)drv::log_flush(drv::kLogRing_bytes);
    });
}

}  // namespace

// The bench links the fake clock but not the other fakes: the log needs a sink.
namespace hal {
IoResult log_sink_write(const char*, size_t bytes) { return {Status::ok, bytes, 0}; }
}  // namespace hal

int main() {
    const double cycle_ns = bench_superloop_cycle();
    const double log_ns = bench_log_line();
    std::printf("%-44s %12s\n", "benchmark (median of 15 runs)", "result");
    std::printf("%-44s %9.1f ns\n", "superloop cycle, 8 tasks (4 due), no work", cycle_ns);
    std::printf("%-44s %9.1f ns\n", "log line formatted, queued and flushed", log_ns);
    std::printf("{\"superloop_cycle_ns\": %.1f, \"log_line_ns\": %.1f}\n", cycle_ns, log_ns);
    return 0;
}
