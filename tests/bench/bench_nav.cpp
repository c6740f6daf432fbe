// Benchmark of the navigation core (thesis chapter 5): one cycle of both VFH
// controllers together -- the sonar grid update with 24 readings, the vision
// grid update with a frame's blue floor points, both polar histograms,
// smoothing, valley selection, the fusion and the law -- in a cluttered room.
// The target (issue 6): under 20 us per cycle. Then (issue 8) the whole
// navigation cycle, planner included, of the best method beside the seed's on
// the same inputs, each cycle timed alone (thread CPU time): its median and its worst case.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <time.h>
#include <vector>

#include "bench.hpp"
#include "support/rng.hpp"
#include "nav/methods.hpp"
#include "nav/navigator.hpp"
#include "unit/app/nav_scenes.hpp"
#include "vision/camera_model.hpp"

namespace {

constexpr int kVariants = 64;         // pre-generated inputs, cycled through
constexpr int kSonars = 24;           // the body belt (section 5.3.3)
constexpr int kBluePoints = 1200;     // about 6 % of a 160 x 120 frame
// The firmware's blue points are one static buffer the projection has just
// written, so they are in cache; a few point sets (75 KB, L2-sized) keep the
// work varied without measuring main-memory misses no real cycle has.
constexpr int kPointSets = 4;
constexpr double kPi = 3.14159265358979323846;

// A deterministic generator, so every run measures the same work.
using Rng = support::Xorshift64Star;

app::nav::SonarSample g_sonar[kVariants][kSonars];
app::nav::FloorPoint g_points[kPointSets][kBluePoints];
app::nav::Pose2 g_poses[kVariants];
app::nav::Navigator g_nav;

void prepare(const app::nav::NavigatorConfig& config) {
    Rng rng{0x9E3779B97F4A7C15ull};
    g_nav.configure(config);
    // The robot circles 0.5 m around (5, 5) so the grids scroll now and then.
    for (int v = 0; v < kVariants; ++v) {
        const double a = 2.0 * kPi * v / kVariants;
        g_poses[v] = app::nav::Pose2{5.0 + 0.5 * std::cos(a), 5.0 + 0.5 * std::sin(a), a + kPi / 2};
    }
    // Clutter: a quarter of the cells of a 6 x 6 m area around the robot
    // hold certainty 1..50 in both grids.
    g_nav.sonar_grid().recenter(5.0, 5.0);
    g_nav.vision_grid().recenter(5.0, 5.0);
    for (int ix = 20; ix < 80; ++ix) {
        for (int iy = 20; iy < 80; ++iy) {
            if (rng.uniform() < 0.25) {
                g_nav.sonar_grid().set(ix, iy, static_cast<uint8_t>(1 + 49 * rng.uniform()));
            }
            if (rng.uniform() < 0.25) {
                g_nav.vision_grid().set(ix, iy, static_cast<uint8_t>(1 + 49 * rng.uniform()));
            }
        }
    }
    for (int v = 0; v < kVariants; ++v) {
        const app::nav::Pose2& p = g_poses[v];
        for (int s = 0; s < kSonars; ++s) {
            const double axis = p.theta_rad + 2.0 * kPi * s / kSonars;
            g_sonar[v][s] = app::nav::SonarSample{0.3 + 3.5 * rng.uniform(), p.x_m + 0.26 * std::cos(axis),
                                                  p.y_m + 0.26 * std::sin(axis), axis, true};
        }
        // Blue bases ahead: points 0.5-2.5 m in front of the robot.
        for (int i = 0; i < kBluePoints && v < kPointSets; ++i) {
            const double range = 0.5 + 2.0 * rng.uniform();
            const double bearing = p.theta_rad + 0.6 * (rng.uniform() - 0.5);
            g_points[v][i] = app::nav::FloorPoint{p.x_m + range * std::cos(bearing), p.y_m + range * std::sin(bearing)};
        }
    }
}

int g_cycle;
volatile double g_sink;

void cycle() {
    const int v = g_cycle++ % kVariants;
    const app::nav::NavInput input{g_poses[v], {9.0, 9.0}, g_sonar[v], kSonars, g_points[v % kPointSets], kBluePoints, true};
    const app::nav::NavOutput out = g_nav.step(input);
    g_sink = out.omega_radps;
}

void cycle_without_frame() {
    const int v = g_cycle++ % kVariants;
    const app::nav::NavInput input{g_poses[v], {9.0, 9.0}, g_sonar[v], kSonars, nullptr, 0, false};
    g_sink = g_nav.step(input).omega_radps;
}

// The best method as the firmware sets it up: apply_best_method, the
// camera doubts' defaults (beside and behind a base: firmware/parameters.hpp)
// and the thesis camera's footprint on the floor.
app::nav::NavigatorConfig best_config() {
    app::nav::NavigatorConfig config;
    app::nav::apply_best_method(&config);
    config.camera_doubt_m = 0.3;
    config.camera_doubt_depth_m = 0.25;
    config.camera_doubt_short_m = 0.3;
    const app::vision::ThesisCameraParams params;
    const app::vision::ThesisCamera camera(params);
    const double rows = static_cast<double>(params.rows), cols = static_cast<double>(params.cols);
    const app::vision::FloorPoint corners[4] = {camera.pixel_to_floor(rows, 1.0), camera.pixel_to_floor(rows, cols),
                                                camera.pixel_to_floor(1.0, cols), camera.pixel_to_floor(1.0, 1.0)};
    for (int k = 0; k < 4; ++k) {
        config.camera_footprint.corners[k] = app::nav::FloorPoint{corners[k].x_m, corners[k].y_m};
    }
    return config;
}

struct CycleTimes {
    double median_us;
    double p999_us;  // the 99.9th percentile
    double worst_us;
};

// Each cycle timed alone, each with a new frame (the camera's 30 fps against
// the 10 Hz control task: the navigator takes the newest of three): the
// median and the worst of `cycles`.
// The thread's CPU time, not the wall's: on a shared machine a cycle the
// scheduler interrupts would measure another process.
double thread_cpu_us() {
    timespec ts{};
    (void)clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

CycleTimes time_each_cycle(int cycles) {
    std::vector<double> us;
    us.reserve(static_cast<size_t>(cycles));
    for (int k = 0; k < cycles; ++k) {
        const double start_us = thread_cpu_us();
        cycle();
        us.push_back(thread_cpu_us() - start_us);
    }
    std::sort(us.begin(), us.end());
    return CycleTimes{us[static_cast<size_t>(cycles / 2)], us[static_cast<size_t>(cycles * 999 / 1000)], us.back()};
}

void report_method(const char* method, const CycleTimes& t) {
    char name[96];
    std::snprintf(name, sizeof name, "nav/cycle: %s method, median of 3000 cycles", method);
    bench::report(name, t.median_us, "us");
    std::snprintf(name, sizeof name, "nav/cycle: %s method, 99.9th percentile", method);
    bench::report(name, t.p999_us, "us");
    std::snprintf(name, sizeof name, "nav/cycle: %s method, worst of 3000 cycles", method);
    // The control task's share of the 10 ms tick: 2 ms.
    bench::report(name, t.worst_us, "us", 2000.0);
}

// VFH* alone: one sonar controller's update, look-ahead included, in the
// unit tests' scene of two gaps, one opening into a dead end
// (tests/unit/app/nav_scenes.hpp), three steps of 0.5 m deep.
app::nav::HistogramGrid g_star_grid;
app::nav::Vfh g_star_vfh;

void star_update() {
    g_sink = g_star_vfh.update(g_star_grid, 5.05, 5.05, 0.0, 0.0).theta_star_rad;
}

void bench_vfh_star() {
    app::nav::VfhConfig config;
    config.cost_selection = true;
    config.lookahead = true;
    g_star_vfh.configure(config);
    g_star_grid.configure(app::nav::GridConfig{});
    g_star_grid.clear();
    g_star_grid.recenter(5.05, 5.05);
    scenes::two_gaps_one_a_dead_end(g_star_grid, 50, 50, 15);
    g_star_vfh.set_lookahead_goal(8.05, 5.05, 8.05, 5.05);
    star_update();
    char name[128];
    std::snprintf(name, sizeof name, "nav/vfh: one VFH* update, two gaps and a dead end (%d nodes)",
                  g_star_vfh.lookahead_nodes());
    bench::report(name, bench::median_ns_per_call(31, 200, star_update) / 1000.0, "us");
    config.lookahead = false;
    g_star_vfh.configure(config);
    bench::report("nav/vfh: the same update, VFH+ cost alone", bench::median_ns_per_call(31, 200, star_update) / 1000.0,
                  "us");
}

void bench_nav_vfh() {
    bench_vfh_star();
    prepare(app::nav::NavigatorConfig{});
    const double with_frame_us = bench::median_ns_per_call(31, 2000, cycle) / 1000.0;
    bench::report("nav/vfh: both VFH updates per cycle (24 sonars + 1200 blue points)", with_frame_us, "us", 20.0);
    const double without_frame_us = bench::median_ns_per_call(31, 2000, cycle_without_frame) / 1000.0;
    bench::report("nav/vfh: both VFH updates per cycle, no new frame", without_frame_us, "us", 20.0);

    // The whole cycle, seed against best, on the same clutter (a quarter of
    // the 6 x 6 m round the robot occupied: the plan to (9, 9) finds no way,
    // so best tries the region, the window and the relaxed plan: its worst case).
    prepare(app::nav::NavigatorConfig{});
    const CycleTimes seed = time_each_cycle(3000);
    prepare(best_config());
    const CycleTimes best = time_each_cycle(3000);
    // VFH* (nav.opt.lookahead) on both controllers of the seed method: up to
    // kMaxLookaheadNodes polar histograms per controller and cycle.
    app::nav::NavigatorConfig lookahead;
    for (app::nav::VfhConfig* vfh : {&lookahead.sonar_vfh, &lookahead.vision_vfh}) {
        vfh->cost_selection = true;
        vfh->lookahead = true;
    }
    prepare(lookahead);
    const CycleTimes with_lookahead = time_each_cycle(3000);
    report_method("seed", seed);
    report_method("best", best);
    report_method("seed + VFH* look-ahead", with_lookahead);
}

}  // namespace

B21R_BENCHMARK("nav/vfh", bench_nav_vfh);
