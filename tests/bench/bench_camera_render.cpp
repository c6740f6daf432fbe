// Benchmarks of the simulated camera (tools/sim/camera_render.hpp): one
// 160x120 frame, 4x4 supersampling at edges, noise and gradient on. The
// target: well under 1 ms a frame, so that 30 frames a virtual second cost
// under 3 % of a real second and b21r-sim stays > 1000x real time... for the
// camera's share: at 30 fps, 1000x real time leaves 33 us of real time per
// frame, so the camera is what bounds the simulator's speed once it is on.
#include <cmath>
#include <cstdio>

#include "sim/camera_render.hpp"
#include "sim/sim_math.hpp"
#include "sim/world.hpp"
#include "vision/image.hpp"
#include "bench.hpp"

namespace {

constexpr int kPoses = 8;

// The lab: a 6 x 6 m room, the tape corner, five obstacles (tools/worlds/lab.world).
sim::World lab() {
    sim::World w;
    w.bounds = sim::Bounds{0.0, 0.0, 6.0, 6.0};
    sim::Tape green;
    green.colour = sim::TapeColour::green;
    green.x1_m = 0.5;
    green.y1_m = 0.5;
    green.x2_m = 3.5;
    green.y2_m = 0.5;
    sim::Tape red = green;
    red.colour = sim::TapeColour::red;
    red.x2_m = 0.5;
    red.y2_m = 3.5;
    w.tapes = {green, red};
    sim::Box desk;
    desk.cx_m = 3.0;
    desk.cy_m = 2.6;
    desk.sx_m = 1.2;
    desk.sy_m = 0.6;
    desk.yaw_rad = 20.0 * sim::kRadiansPerDegree;
    desk.attributes.base = sim::BaseColour::blue;
    w.boxes = {desk};
    sim::Circle bin;
    bin.cx_m = 4.0;
    bin.cy_m = 4.0;
    bin.radius_m = 0.2;
    bin.attributes.base = sim::BaseColour::blue;
    w.circles = {bin};
    return w;
}

// 300 obstacles in a 20 x 20 m room (as bench_sim.cpp's sonar benchmark).
sim::World clutter(uint64_t seed) {
    sim::World w;
    w.bounds = sim::Bounds{0.0, 0.0, 20.0, 20.0};
    sim::Rng rng(seed);
    for (int k = 0; k < 300; ++k) {
        sim::Attributes a;
        a.base = rng.chance(0.5) ? sim::BaseColour::blue : sim::BaseColour::plain;
        a.surface = rng.chance(0.1) ? sim::Surface::glass : sim::Surface::matte;
        if (rng.chance(0.7)) {
            sim::Box b;
            b.cx_m = 0.5 + 19.0 * rng.uniform();
            b.cy_m = 0.5 + 19.0 * rng.uniform();
            b.sx_m = 0.1 + 0.5 * rng.uniform();
            b.sy_m = 0.1 + 0.5 * rng.uniform();
            b.yaw_rad = sim::kPi * rng.uniform();
            b.attributes = a;
            w.boxes.push_back(b);
        } else {
            sim::Circle c;
            c.cx_m = 0.5 + 19.0 * rng.uniform();
            c.cy_m = 0.5 + 19.0 * rng.uniform();
            c.radius_m = 0.05 + 0.25 * rng.uniform();
            c.attributes = a;
            w.circles.push_back(c);
        }
    }
    return w;
}

app::vision::FrameImage g_frame;
volatile int g_sink;

// helper: render() shares each frame's bands with the band helper's thread
// (b21r-sim's default; only frames without noise are shared).
double frame_us(const sim::World& world, const double (&poses)[kPoses][3], bool noise, uint32_t* edge_pixels,
                bool helper = false) {
    sim::CameraRenderConfig config;
    config.light.gradient = 0.15;
    config.light.noise_sigma_levels = noise ? 3.0 : 0.0;
    sim::CameraRenderer renderer;
    char error[128];
    if (!renderer.init(world, config, error, sizeof error)) {
        std::fprintf(stderr, "bench camera: %s\n", error);
        return -1.0;
    }
    if (helper && !renderer.start_band_helper()) {
        return -1.0;  // a single CPU: no row
    }
    int pose = 0;
    uint64_t edges = 0;
    uint64_t frames = 0;
    const double ns = bench::median_ns_per_call(15, 200, [&] {
        const double* p = poses[pose];
        pose = (pose + 1) % kPoses;
        renderer.render(p[0], p[1], p[2], g_frame.view());
        edges += renderer.last_edge_pixels();
        ++frames;
        g_sink = g_frame.pixels[9600].r;
    });
    *edge_pixels = static_cast<uint32_t>(edges / frames);
    return ns / 1000.0;
}

void bench_camera_render() {
    // Poses facing the tape corner, the desk and the walls.
    const double lab_poses[kPoses][3] = {
        {1.5, 1.5, -2.356}, {1.2, 1.2, -2.0}, {1.6, 2.6, 0.0}, {4.0, 2.6, 1.57},
        {2.0, 1.9, -1.57},  {5.0, 3.0, 0.0},  {3.0, 3.0, 0.785}, {1.0, 0.5, 0.0},
    };
    const double clutter_poses[kPoses][3] = {
        {10.0, 10.0, 0.0}, {5.0, 5.0, 1.0}, {15.0, 6.0, 2.0}, {6.0, 15.0, 3.0},
        {12.0, 3.0, -1.0}, {3.0, 12.0, -2.0}, {17.0, 17.0, -3.0}, {9.0, 14.0, 0.5},
    };
    uint32_t edges = 0;
    char note[128];
    double us = frame_us(lab(), lab_poses, true, &edges);
    std::snprintf(note, sizeof note, "(lab, 8 poses; %u edge pixels a frame, 4x4 samples each)", edges);
    bench::report("camera frame 160x120, noise on (us)", us, "us", 1000.0, note);
    us = frame_us(lab(), lab_poses, false, &edges);
    bench::report("camera frame 160x120, no noise (us)", us, "us", 1000.0, "(lab)");
    const double shared_us = frame_us(lab(), lab_poses, false, &edges, true);
    if (shared_us > 0.0) {
        std::snprintf(note, sizeof note, "(lab; the band helper draws beside the caller: %.2fx the one thread's)",
                      us / shared_us);
        bench::report("camera frame 160x120, no noise, two threads (us)", shared_us, "us", 1000.0, note);
    }
    us = frame_us(clutter(42), clutter_poses, true, &edges);
    std::snprintf(note, sizeof note, "(300 obstacles in 400 m2; %u edge pixels a frame)", edges);
    bench::report("camera frame, 300 obstacles, noise on (us)", us, "us", 1000.0, note);
    bench::report("camera: real time per virtual second at 30 fps (us)", 30.0 * us, "us", -1.0,
                  "(the camera's share of b21r-sim's cost)");
}

}  // namespace

B21R_BENCHMARK("sim/camera_render", bench_camera_render);
