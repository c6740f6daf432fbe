//! \file bench.hpp
//! The benchmark registry of b21r-bench (make bench). Each benchmark file
//! registers its functions with B21R_BENCHMARK; main runs them in name order.
//! A benchmark prints its own rows (a human line each) through bench::report,
//! which also collects one JSON object per row for the final summary.
//! Report medians: shared machines are noisy.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>

namespace bench {

using BenchFunction = void (*)();

//! Adds a benchmark; called from static initialisers by B21R_BENCHMARK.
bool register_benchmark(const char* name, BenchFunction function);

//! One result row: "name  value unit  (note)". `target` is the target
//! in the same unit, or a negative number when there is none.
void report(const char* name, double value, const char* unit, double target = -1.0, const char* note = "");

//! Median of `repeats` timings of `iterations` calls of body, in nanoseconds
//! per call.
template <typename Body>
double median_ns_per_call(int repeats, int iterations, Body body) {
    constexpr int kMaxRepeats = 64;
    double samples[kMaxRepeats];
    repeats = std::min(repeats, kMaxRepeats);
    for (int r = 0; r < repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < iterations; ++i) {
            body();
        }
        const auto end = std::chrono::steady_clock::now();
        samples[r] = std::chrono::duration<double, std::nano>(end - start).count() / iterations;
    }
    std::sort(samples, samples + repeats);
    return repeats % 2 == 1 ? samples[repeats / 2] : 0.5 * (samples[repeats / 2 - 1] + samples[repeats / 2]);
}

}  // namespace bench

#define B21R_BENCH_CONCAT2(a, b) a##b
#define B21R_BENCH_CONCAT(a, b) B21R_BENCH_CONCAT2(a, b)
#define B21R_BENCHMARK(name, function) \
    static const bool B21R_BENCH_CONCAT(b21r_bench_registered_, __LINE__) = ::bench::register_benchmark(name, function)
