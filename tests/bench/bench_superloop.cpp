// Benchmarks of the foundation: the superloop's own bookkeeping and the log.
// The code under test runs on the fake clock, so nothing sleeps and only the
// loop's work is measured (timing itself uses the host's steady clock).
#include "bench.hpp"
#include "fakes/fake_hal.hpp"
#include "log/log.hpp"
#include "superloop.hpp"

namespace {

volatile unsigned g_work;
void empty_task(void*) { g_work = g_work + 1; }

void bench_superloop() {
    fake::clock::reset();
    static fw::Superloop loop(10000);
    for (unsigned i = 0; i < 8; ++i) {
        loop.add_task({"task", i % 2 == 0 ? 1u : 10u, 0, 1000, empty_task, nullptr});
    }
    loop.start();
    bench::report("superloop cycle, 8 tasks, no work (ns)", bench::median_ns_per_call(15, 100000, [] { loop.run_cycle(); }),
                  "ns");
}

void bench_log() {
    drv::log_reset();
    const double ns = bench::median_ns_per_call(15, 20000, [] {
        drv::log_printf(drv::LogLevel::info, "health: link=%s load=%d permille", "ok", 42);
        (void)drv::log_flush(drv::kLogRing_bytes);
    });
    bench::report("log line formatted, queued, flushed (ns)", ns, "ns");
}

}  // namespace

// The benchmarks link the fake clock but no other fake: the log needs a sink.
namespace hal {
IoResult log_sink_write(const char*, size_t bytes) { return {Status::ok, bytes, 0}; }
}  // namespace hal

B21R_BENCHMARK("foundation/superloop", bench_superloop);
B21R_BENCHMARK("foundation/log", bench_log);
