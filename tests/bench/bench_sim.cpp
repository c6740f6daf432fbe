// Benchmarks of the simulated B21r (tools/sim). The target (issue 3): a sweep
// of both sonar rings (48 sonars) in a world of 300 obstacles in under 50 us,
// so the virtual-time simulator runs well over 1000x real time.
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/robot_sim.hpp"
#include "sim/sim_math.hpp"
#include "bench.hpp"

namespace {

constexpr int kObstacles = 300;
constexpr double kRoom_m = 20.0;     // 300 obstacles in 400 m^2: a cluttered warehouse
constexpr double kKeepClear_m = 0.8; // around each start pose, so the robot fits
constexpr int kPoses = 4;

// A seeded random world: boxes (random yaw, some smooth, some low) and circles.
sim::World clutter_world(uint64_t seed, const double (&starts)[kPoses][2]) {
    sim::World w;
    w.bounds = sim::Bounds{0.0, 0.0, kRoom_m, kRoom_m};
    w.start = sim::WorldPose{starts[0][0], starts[0][1], 0.0};
    sim::Rng rng(seed);
    int placed = 0;
    while (placed < kObstacles) {
        const double x = 0.5 + rng.uniform() * (kRoom_m - 1.0);
        const double y = 0.5 + rng.uniform() * (kRoom_m - 1.0);
        bool clear = true;
        for (const auto& s : starts) {
            if (std::hypot(x - s[0], y - s[1]) < kKeepClear_m + 0.3) clear = false;
        }
        if (!clear) continue;
        sim::Attributes a;
        a.height_m = rng.chance(0.2) ? 0.4 : 1.0;  // a fifth below the body ring
        a.surface = rng.chance(0.2) ? sim::Surface::smooth : sim::Surface::matte;
        if (rng.chance(0.7)) {
            sim::Box b;
            b.cx_m = x;
            b.cy_m = y;
            b.sx_m = 0.1 + 0.5 * rng.uniform();
            b.sy_m = 0.1 + 0.5 * rng.uniform();
            b.yaw_rad = rng.uniform() * sim::kPi;
            b.attributes = a;
            w.boxes.push_back(b);
        } else {
            sim::Circle c;
            c.cx_m = x;
            c.cy_m = y;
            c.radius_m = 0.05 + 0.25 * rng.uniform();
            c.attributes = a;
            w.circles.push_back(c);
        }
        ++placed;
    }
    return w;
}

volatile double g_sink;

void bench_sonar_sweep() {
    const double starts[kPoses][2] = {{10.0, 10.0}, {5.0, 5.0}, {15.0, 6.0}, {6.0, 15.0}};
    double median_us[kPoses];
    size_t candidates = 0;
    for (int p = 0; p < kPoses; ++p) {
        sim::World w = clutter_world(42, starts);
        w.start = sim::WorldPose{starts[p][0], starts[p][1], 0.3 * p};
        static sim::RobotSim robot;  // 16 KiB of link rings: keep it off the stack
        sim::SimConfig config;
        char error[160];
        if (!robot.init(w, config, error, sizeof error)) {
            std::fprintf(stderr, "bench sim: %s\n", error);
            return;
        }
        double ranges[sim::kSonars];
        median_us[p] = bench::median_ns_per_call(15, 2000, [&] {
                           robot.sweep(ranges);
                           g_sink = ranges[7];
                       }) / 1000.0;
        candidates += robot.geometry().candidate_count();
    }
    std::sort(median_us, median_us + kPoses);
    const double us = 0.5 * (median_us[1] + median_us[2]);
    char note[96];
    std::snprintf(note, sizeof note, "(median of %d poses; %zu obstacles in reach on average)", kPoses,
                  candidates / kPoses);
    bench::report("sonar sweep, both rings, 300 obstacles (us)", us, "us", 50.0, note);
}

void bench_sim_second() {
    // One simulated second of a driving robot with odometry, sonar and DIO
    // streams on: what b21r-sim pays per second of virtual time.
    const double starts[kPoses][2] = {{10.0, 10.0}, {5.0, 5.0}, {15.0, 6.0}, {6.0, 15.0}};
    const sim::World w = clutter_world(42, starts);
    static sim::RobotSim robot;
    sim::SimConfig config;
    char error[160];
    if (!robot.init(w, config, error, sizeof error)) {
        std::fprintf(stderr, "bench sim: %s\n", error);
        return;
    }
    uint64_t now_us = 0;
    robot.advance_to(now_us);
    const uint8_t setup[] = {
        0x1B, 0x02, 0x02, 0x00, 0x22, 0x08, 0x00, 0x01, 0x86, 0xA0, 0x00, 0x00, 0x00, 0x03, 0x0C, 0x1B, 0x03,  // odometry
        0x1B, 0x02, 0x05, 0x00, 0x00, 0x04, 0x00, 0x01, 0x86, 0xA0, 0x26, 0x1B, 0x03,                          // DIO
        0x1B, 0x02, 0x04, 0x04, 0x00, 0x0D, 0x00, 0x00, 0x75, 0x30, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x02, 0x4A, 0x1B, 0x03,                                                              // sonar on
        0x1B, 0x02, 0x02, 0x00, 0x0C, 0x00, 0x0E, 0x1B, 0x03,                                            // brake off
    };
    robot.host_to_robot(setup, sizeof setup);
    // v = 0.1 m/s (fact sheet 6(a), frame 1) and a slow turn, every 100 ms.
    const uint8_t drive[] = {0x1B, 0x02, 0x02, 0x00, 0x07, 0x0E, 0x00, 0x00, 0x00, 0x28, 0x3C, 0x00,
                             0x01, 0x19, 0xA4, 0x00, 0x00, 0x75, 0x30, 0x01, 0xE7, 0x1B, 0x03};
    uint8_t sink[4096];
    const double ns = bench::median_ns_per_call(9, 3, [&] {
        for (int cycle = 0; cycle < 100; ++cycle) {  // 100 cycles of 10 ms = 1 s
            if (cycle % 10 == 0) robot.host_to_robot(drive, sizeof drive);
            now_us += 10000;
            robot.advance_to(now_us);
            g_sink = static_cast<double>(robot.robot_to_host(sink, sizeof sink));
        }
    });
    bench::report("simulated second, streams on (us per virtual s)", ns / 1000.0, "us", 1000.0,
                  "(target: > 1000x real time)");
}

}  // namespace

B21R_BENCHMARK("sim/sonar_sweep", bench_sonar_sweep);
B21R_BENCHMARK("sim/virtual_second", bench_sim_second);
