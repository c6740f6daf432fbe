// Issue 7's figures of the built binaries, measured by running them:
// b21r-sim's speed as a multiple of real time (target over 1000x), with the
// camera and without; b21r-fw's static memory from the link (target under
// 2 MiB); and the heap allocations after initialisation in a short and a
// long run of the same world (target zero, and the same in both: a count
// that grew with the run's length would be an allocation in the loop).
//
// The binaries are found in $B21R_BIN (make bench sets it) or build/bin.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glob.h>
#include <string>
#include <unistd.h>
#include <vector>

#include "bench/bench.hpp"
#include "support/run_command.hpp"

namespace {

// Runs a built binary as a user does, without a shell between (popen's
// /bin/sh -c cost the lab's 15 ms mission 3-9 ms of its wall time): what it
// printed, and the wall time from its spawn to its exit.
bool run(const std::vector<std::string>& argv, std::string* out, double* wall_s, double* cpu_s = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    const support::CommandResult r = support::run_command(argv, 600000);
    *wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (cpu_s != nullptr) {
        *cpu_s = r.cpu_s;
    }
    *out = r.out;
    if (!r.exited || r.exit_code != 0) {
        std::fprintf(stderr, "bench: '%s' failed (exit %d, signal %d%s)\n", argv[0].c_str(), r.exit_code,
                     r.signal_number, r.timed_out ? ", timed out" : "");
        return false;
    }
    return true;
}

// The words of a command line (the benchmark's own, without quoting).
std::vector<std::string> words(const std::string& line) {
    std::vector<std::string> out;
    size_t at = 0;
    while (at < line.size()) {
        const size_t end = line.find(' ', at);
        const size_t stop = end == std::string::npos ? line.size() : end;
        if (stop > at) out.push_back(line.substr(at, stop - at));
        at = stop + 1;
    }
    return out;
}

double json_number(const std::string& text, const std::string& key) {
    const size_t at = text.rfind("\"" + key + "\": ");
    return at == std::string::npos ? std::nan("") : std::atof(text.c_str() + at + key.size() + 4);
}

std::string json_word(const std::string& text, const std::string& key) {
    const size_t at = text.rfind("\"" + key + "\": \"");
    if (at == std::string::npos) return "?";
    const size_t begin = at + key.size() + 5;
    return text.substr(begin, text.find('"', begin) - begin);
}

struct SimRun {
    bool ok = false;
    double wall_s = 0.0;
    double cpu_s = 0.0;
    double virtual_s = 0.0;
    double allocations = 0.0;
    std::string result;
};

SimRun sim(const std::string& arguments) {
    SimRun r;
    std::string out;
    std::vector<std::string> argv = words(arguments);
    argv.insert(argv.begin(), support::bin_path("b21r-sim"));
    r.ok = run(argv, &out, &r.wall_s, &r.cpu_s);
    r.virtual_s = json_number(out, "time_s");
    r.allocations = json_number(out, "heap_allocations_after_init");
    r.result = json_word(out, "result");
    r.ok = r.ok && r.virtual_s > 0.0;
    return r;
}

// The lab with its goal walled in: the robot searches for a way until
// b21r-sim calls it stuck or the time runs out, a long run of navigation
// (the open lab's mission ends at its goal in half a minute).
std::string walled_lab_world() {
    char path[] = "/tmp/b21r-bench-walled-XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) return "";
    close(fd);
    std::string text;
    std::FILE* lab = std::fopen("tools/worlds/lab.world", "r");
    if (lab == nullptr) return "";
    char buffer[4096];
    size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, lab)) > 0) text.append(buffer, n);
    std::fclose(lab);
    text += "# the goal (5, 5) walled in\n"
            "box 5.0 5.4 0.9 0.1 0\nbox 5.0 4.6 0.9 0.1 0\nbox 4.6 5.0 0.1 0.9 0\nbox 5.4 5.0 0.1 0.9 0\n";
    std::FILE* file = std::fopen(path, "w");
    if (file == nullptr) return "";
    std::fputs(text.c_str(), file);
    std::fclose(file);
    return path;
}

constexpr double kSpeedTarget_x = 1000.0;  // a lower bound: bench::report's targets are upper ones

// The speeds of `repeats` runs, sorted, the process's start included (what
// a user of b21r-sim waits for), and beside them over the CPU time the
// process used, which another process's load on a shared machine moves less
// (it still counts the time the CPU itself is slowed or stolen). False when
// a run failed.
bool run_speeds(const std::string& arguments, int repeats, std::vector<double>* speeds,
                std::vector<double>* cpu_speeds, SimRun* last) {
    for (int i = 0; i < repeats; ++i) {
        *last = sim(arguments);
        if (!last->ok) return false;
        speeds->push_back(last->virtual_s / last->wall_s);
        cpu_speeds->push_back(last->cpu_s > 0.0 ? last->virtual_s / last->cpu_s : 0.0);
    }
    std::sort(speeds->begin(), speeds->end());
    std::sort(cpu_speeds->begin(), cpu_speeds->end());
    return true;
}

// The median speed of `repeats` runs (run_speeds()).
void report_speed(const char* name, const std::string& arguments, int repeats) {
    std::vector<double> speeds;
    std::vector<double> cpu_speeds;
    SimRun last;
    if (!run_speeds(arguments, repeats, &speeds, &cpu_speeds, &last)) return;
    const double median = speeds[speeds.size() / 2];
    char note[224];
    std::snprintf(note, sizeof note,
                  "target > %g x: %s (median of %d, fastest %.0f x, %.0f x in CPU time; %.1f s virtual in %.3f s, "
                  "result %s)",
                  kSpeedTarget_x, median > kSpeedTarget_x ? "met" : "NOT met", repeats, speeds.back(),
                  cpu_speeds[cpu_speeds.size() / 2], last.virtual_s, last.wall_s, last.result.c_str());
    bench::report(name, median, "x", -1.0, note);
}

// The scenario suite (tools/worlds/scenarios, the navigation benchmark's)
// with the camera on, from each world's start: the ordinary worlds a
// developer runs, most of them 10-35 virtual seconds, where the process's
// start (some 3 ms with the camera's tables and helper) weighs more. The
// row is the slowest world's median; the note names the three slowest and
// gives the worlds' median.
void report_suite_speed(int repeats) {
    glob_t found{};
    if (glob("tools/worlds/scenarios/*.world", 0, nullptr, &found) != 0) {
        std::fprintf(stderr, "bench: no scenario worlds under tools/worlds/scenarios\n");
        return;
    }
    struct WorldSpeed {
        double speed;
        std::string name;
    };
    std::vector<WorldSpeed> worlds;
    for (size_t k = 0; k < found.gl_pathc; ++k) {
        const std::string path = found.gl_pathv[k];
        std::vector<double> speeds;
        std::vector<double> cpu_speeds;
        SimRun last;
        if (!run_speeds(path + " --known-start --max-time 300", repeats, &speeds, &cpu_speeds, &last)) {
            globfree(&found);
            return;
        }
        const size_t slash = path.rfind('/');
        worlds.push_back(WorldSpeed{speeds[speeds.size() / 2], path.substr(slash + 1, path.size() - slash - 7)});
    }
    globfree(&found);
    if (worlds.size() < 3) {
        std::fprintf(stderr, "bench: the scenario suite has fewer than three worlds\n");
        return;
    }
    std::sort(worlds.begin(), worlds.end(), [](const WorldSpeed& a, const WorldSpeed& b) { return a.speed < b.speed; });
    const size_t below = static_cast<size_t>(std::count_if(
        worlds.begin(), worlds.end(), [](const WorldSpeed& w) { return w.speed <= kSpeedTarget_x; }));
    char note[320];
    std::snprintf(note, sizeof note,
                  "target > %g x: %s (%zu of %zu worlds below; slowest %s, then %s %.0f x, %s %.0f x; the worlds' "
                  "median %.0f x; medians of %d runs each)",
                  kSpeedTarget_x, below == 0 ? "met" : "NOT met", below, worlds.size(), worlds[0].name.c_str(),
                  worlds[1].name.c_str(), worlds[1].speed, worlds[2].name.c_str(), worlds[2].speed,
                  worlds[worlds.size() / 2].speed, repeats);
    bench::report("b21r-sim, camera, the scenario suite (--known-start): its slowest world", worlds[0].speed, "x",
                  -1.0, note);
}

void bench_sim_speed() {
    // The walled lab: long runs, so the process's start-up (world, renderer
    // tables) weighs little; the open lab's mission is over in 15 virtual
    // seconds. The walled lab is the planner's worst world (a goal no plan
    // reaches: ten seconds of failed plans before `stuck`); the lab's own
    // mission, a goal reached, is the ordinary one, measured beside it, and
    // with the camera it is what `b21r-sim tools/worlds/lab.world` runs.
    const std::string walled = walled_lab_world();
    if (walled.empty()) return;
    // (More runs for the short rows: their medians move most with the
    // machine's other load.)
    report_speed("b21r-sim, no camera, walled lab (--known-start --sensors sonar)",
                 walled + " --known-start --sensors sonar --max-time 300", 15);
    report_speed("b21r-sim, no camera, the lab's mission (goal reached)",
                 "tools/worlds/lab.world --known-start --sensors sonar --max-time 300", 15);
    report_speed("b21r-sim, camera, the lab's mission (the default run: localize, then navigate)",
                 "tools/worlds/lab.world --max-time 300", 9);
    // The same with the camera's frames drawn by one thread (the default
    // draws each frame's bands on two: CameraRenderer::start_band_helper()).
    report_speed("b21r-sim, camera, the lab's mission, one render thread (--render-threads 1)",
                 "tools/worlds/lab.world --max-time 300 --render-threads 1", 9);
    report_speed("b21r-sim, camera, walled lab (localize, then navigate)", walled + " --max-time 300", 5);
    report_speed("b21r-sim, camera, walled lab (--known-start, sensors both)", walled + " --known-start --max-time 300",
                 5);
    unlink(walled.c_str());
    report_suite_speed(5);
}

// A section's size from `size -A`: "name size address" rows.
double section_bytes(const std::string& table, const std::string& name) {
    size_t at = 0;
    while ((at = table.find("\n" + name + " ", at)) != std::string::npos) {
        return std::atof(table.c_str() + at + name.size() + 2);
    }
    return 0.0;
}

void bench_static_memory() {
    std::string table;
    double wall_s = 0.0;
    if (!run({"/usr/bin/size", "-A", support::bin_path("b21r-fw")}, &table, &wall_s)) return;
    table = "\n" + table;
    const double data_bss = section_bytes(table, ".data") + section_bytes(table, ".bss");
    const double pools = section_bytes(table, ".fw_static");
    constexpr double kMiB = 1024.0 * 1024.0;
    bench::report("b21r-fw .data + .bss (KiB)", data_bss / 1024.0, "KiB");
    bench::report("b21r-fw .fw_static pools (KiB)", pools / 1024.0, "KiB");
    bench::report("b21r-fw static memory, total (MiB)", (data_bss + pools) / kMiB, "MiB", 2.0,
                  "(.data + .bss + .fw_static, from the linked binary)");
}

void report_allocations(const char* name, const SimRun& r) {
    char note[96];
    std::snprintf(note, sizeof note, "(%.0f s virtual, %s)", r.virtual_s, r.result.c_str());
    bench::report(name, r.allocations, "allocs", 0.0, note);
}

void bench_heap_after_init() {
    const std::string walled = walled_lab_world();
    if (walled.empty()) return;
    const SimRun short_run = sim(walled + " --max-time 10");
    const SimRun long_run = sim(walled + " --max-time 600");
    const SimRun mission = sim("tools/worlds/lab.world --max-time 600");
    unlink(walled.c_str());
    if (!short_run.ok || !long_run.ok || !mission.ok) return;
    report_allocations("heap allocs after init, walled lab, short run", short_run);
    report_allocations("heap allocs after init, walled lab, long run", long_run);
    bench::report("heap allocs, |long run - short run|", std::fabs(long_run.allocations - short_run.allocations),
                  "allocs", 0.0);
    report_allocations("heap allocs after init, lab mission", mission);
}

}  // namespace

B21R_BENCHMARK("mission/sim_speed", bench_sim_speed);
B21R_BENCHMARK("mission/static_memory", bench_static_memory);
B21R_BENCHMARK("mission/heap_after_init", bench_heap_after_init);
