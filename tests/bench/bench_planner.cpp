// Benchmark of the global plan (issue 8 item 4) on the robot's own grids:
// clutter (0.2 m clumps on 5 % of the window: sparse enough that the
// inflated clumps leave ways through; at 8 % and more none is left) over
// the whole 12.8 m window, the robot and the goal 8 m apart. Each row's note
// says whether the plan found a way. Reported: the
// plan in its region (what the navigator does every re-plan), the plan over
// the whole window (its second try), a failing plan (a closed wall of camera
// cells: the search runs out of cells, the worst case) and a relaxed plan
// through a closed wall of sonar cells (the walled lab's plan: the wall's
// crossable cells cost 200 each, so the search settles most of the window
// before it reaches the robot), median and worst of many.
// Issue 8's budget: the VFH update, planner included, within the control
// task's budget (2 ms) and the superloop's (issue 7: under 1 ms a cycle).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>

#include "bench.hpp"
#include "support/rng.hpp"
#include "nav/planner.hpp"

namespace {

constexpr int kRuns = 200;
constexpr double kFill = 0.05;  // the share of 2 x 2 cell clumps

// A deterministic generator, so every run measures the same work.
using Rng = support::Xorshift64Star;

app::nav::HistogramGrid g_sonar;
app::nav::HistogramGrid g_vision;
app::nav::Planner g_planner;

enum class Wall { none, camera, sonar };

void clutter(Wall wall) {
    g_sonar.clear();
    g_vision.clear();
    g_sonar.recenter(6.4, 6.4);
    g_vision.recenter(6.4, 6.4);
    Rng rng{0x2545F4914F6CDD1Dull};
    const int x0 = g_sonar.origin_ix(), y0 = g_sonar.origin_iy();
    // 2 x 2 cell clumps on kFill of the window, both sensors' kinds.
    for (int y = 0; y < app::nav::kGridCells; y += 2) {
        for (int x = 0; x < app::nav::kGridCells; x += 2) {
            if (rng.uniform() >= kFill || (x > 16 && x < 28) || (x > 96 && x < 112)) {
                continue;  // keep the start and goal areas clear
            }
            app::nav::HistogramGrid& grid = rng.uniform() < 0.5 ? g_sonar : g_vision;
            for (int k = 0; k < 4; ++k) {
                grid.set(x0 + x + (k & 1), y0 + y + (k >> 1), 10);
            }
        }
    }
    if (wall != Wall::none) {
        app::nav::HistogramGrid& grid = wall == Wall::camera ? g_vision : g_sonar;
        for (int y = 0; y < app::nav::kGridCells; ++y) {
            grid.set(x0 + 64, y0 + y, 10);
        }
    }
}

struct Timing {
    double median_us;
    double worst_us;
    int settled;
    bool found;  // the plan reached the robot
};

Timing time_plans(bool whole_window, bool relaxed = false) {
    static double samples[kRuns];
    int settled = 0;
    bool found = false;
    for (int r = 0; r < kRuns; ++r) {
        const auto start = std::chrono::steady_clock::now();
        const bool planned = g_planner.plan(g_sonar, true, g_vision, true, 2.25, 6.45, 10.25, 6.45, relaxed, nullptr,
                                            whole_window);
        const auto end = std::chrono::steady_clock::now();
        samples[r] = std::chrono::duration<double, std::micro>(end - start).count();
        settled = g_planner.settled_cells();
        found = planned;
    }
    std::sort(samples, samples + kRuns);
    return Timing{samples[kRuns / 2], samples[kRuns - 1], settled, found};
}

void bench_planner() {
    g_planner.configure(app::nav::PlannerConfig{});
    // Every plan searches: on the same grids each plan but the first would
    // repeat the last search exactly and skip it (Planner::search_repeats()),
    // and the rows would time the cost map alone.
    g_planner.skip_repeated_searches(false);
    clutter(Wall::none);
    const Timing region = time_plans(false);
    const Timing window = time_plans(true);
    clutter(Wall::camera);
    const Timing failing = time_plans(true);
    clutter(Wall::sonar);
    const Timing relaxed = time_plans(false, true);  // in its region, as the navigator's third try
    char note[112];
    (void)std::snprintf(note, sizeof note, "worst %.0f us, %d cells settled, %s", region.worst_us, region.settled,
                        region.found ? "a way found" : "no way");
    bench::report("nav/planner: a plan in its region, 8 m through 5 % clutter", region.median_us, "us", -1.0, note);
    (void)std::snprintf(note, sizeof note, "worst %.0f us, %d cells settled, %s", window.worst_us, window.settled,
                        window.found ? "a way found" : "no way");
    bench::report("nav/planner: a plan over the whole window", window.median_us, "us", -1.0, note);
    (void)std::snprintf(note, sizeof note, "worst %.0f us, %d cells settled, %s", failing.worst_us, failing.settled,
                        failing.found ? "a way found" : "no way");
    bench::report("nav/planner: a plan that finds no way (whole window)", failing.median_us, "us", 2000.0, note);
    (void)std::snprintf(note, sizeof note, "worst %.0f us, %d cells settled, %s", relaxed.worst_us, relaxed.settled,
                        relaxed.found ? "a way found" : "no way");
    bench::report("nav/planner: a relaxed plan through a wall of sonar cells (its region)", relaxed.median_us, "us",
                  -1.0, note);
}

}  // namespace

B21R_BENCHMARK("nav/planner", bench_planner);
