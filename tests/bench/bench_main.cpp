// b21r-bench: runs every registered benchmark (tests/bench/*.cpp), prints a
// table and ends with one JSON object of all results. Nothing here passes or
// fails: the figures are for the closing notes and the README.
#include <cstdio>
#include <cstring>

#include "bench.hpp"

namespace bench {
namespace {

constexpr int kMaxBenchmarks = 64;
constexpr int kMaxResults = 128;

struct Entry {
    const char* name;
    BenchFunction function;
};

struct Result {
    char name[96];
    double value;
    char unit[16];
};

Entry g_benchmarks[kMaxBenchmarks];
int g_benchmark_count = 0;
Result g_results[kMaxResults];
int g_result_count = 0;

}  // namespace

bool register_benchmark(const char* name, BenchFunction function) {
    if (g_benchmark_count >= kMaxBenchmarks) {
        std::fprintf(stderr, "b21r-bench: too many benchmarks (raise kMaxBenchmarks)\n");
        return false;
    }
    g_benchmarks[g_benchmark_count++] = Entry{name, function};
    return true;
}

void report(const char* name, double value, const char* unit, double target, const char* note) {
    char target_text[48] = "";
    if (target >= 0.0) {
        std::snprintf(target_text, sizeof target_text, "target %g %s: %s", target, unit,
                      value <= target ? "met" : "NOT met");
    }
    std::printf("  %-52s %12.2f %-6s %s %s\n", name, value, unit, target_text, note);
    if (g_result_count < kMaxResults) {
        Result& r = g_results[g_result_count++];
        std::snprintf(r.name, sizeof r.name, "%s", name);
        r.value = value;
        std::snprintf(r.unit, sizeof r.unit, "%s", unit);
    }
}

}  // namespace bench

int main(int argc, char** argv) {
    const char* only = argc > 1 ? argv[1] : nullptr;  // a name prefix, to run one group
    // Registration order depends on link order; sort by name for a stable table.
    std::sort(bench::g_benchmarks, bench::g_benchmarks + bench::g_benchmark_count,
              [](const bench::Entry& a, const bench::Entry& b) { return std::strcmp(a.name, b.name) < 0; });
    for (int i = 0; i < bench::g_benchmark_count; ++i) {
        const bench::Entry& entry = bench::g_benchmarks[i];
        if (only != nullptr && std::strncmp(entry.name, only, std::strlen(only)) != 0) {
            continue;
        }
        std::printf("%s\n", entry.name);
        std::fflush(stdout);
        entry.function();
    }
    std::printf("{");
    for (int i = 0; i < bench::g_result_count; ++i) {
        std::printf("%s\"%s\": %.3f", i == 0 ? "" : ", ", bench::g_results[i].name, bench::g_results[i].value);
    }
    std::printf("}\n");
    return 0;
}
