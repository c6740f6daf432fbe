// Benchmark of the navigation core (thesis chapter 5): one cycle of both VFH
// controllers together -- the sonar grid update with 24 readings, the vision
// grid update with a frame's blue floor points, both polar histograms,
// smoothing, valley selection, the fusion and the law -- in a cluttered room.
// The target (issue 6): under 20 us per cycle.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "bench.hpp"
#include "nav/navigator.hpp"

namespace {

constexpr int kVariants = 64;         // pre-generated inputs, cycled through
constexpr int kSonars = 24;           // the body belt (section 5.3.3)
constexpr int kBluePoints = 1200;     // about 6 % of a 160 x 120 frame
// The firmware's blue points are one static buffer the projection has just
// written, so they are in cache; a few point sets (75 KB, L2-sized) keep the
// work varied without measuring main-memory misses no real cycle has.
constexpr int kPointSets = 4;
constexpr double kPi = 3.14159265358979323846;

// A small deterministic generator (xorshift64*), so every run measures the same work.
struct Rng {
    uint64_t state;
    double uniform() {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        return static_cast<double>((state * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
    }
};

app::nav::SonarSample g_sonar[kVariants][kSonars];
app::nav::FloorPoint g_points[kPointSets][kBluePoints];
app::nav::Pose2 g_poses[kVariants];
app::nav::Navigator g_nav;

void prepare() {
    Rng rng{0x9E3779B97F4A7C15ull};
    g_nav.configure(app::nav::NavigatorConfig{});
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

void bench_nav_vfh() {
    prepare();
    const double with_frame_us = bench::median_ns_per_call(31, 2000, cycle) / 1000.0;
    bench::report("nav/vfh: both VFH updates per cycle (24 sonars + 1200 blue points)", with_frame_us, "us", 20.0);
    const double without_frame_us = bench::median_ns_per_call(31, 2000, cycle_without_frame) / 1000.0;
    bench::report("nav/vfh: both VFH updates per cycle, no new frame", without_frame_us, "us", 20.0);
}

}  // namespace

B21R_BENCHMARK("nav/vfh", bench_nav_vfh);
