// The localization pipeline (thesis sections 4.2-4.7) as the firmware runs
// it: its speed stage by stage beside the same pipeline composed of OpenCV
// calls on the same frame in the same run, and its accuracy over 200 frames
// of the simulated camera at random poses and lights (issues 4 and 5).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include "bench.hpp"
#include "localization/tape_finder.hpp"
#include "vision/classify.hpp"
#include "sim/camera_render.hpp"
#include "sim/sim_math.hpp"
#include "sim/tape_frame.hpp"
#include "sim/world.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
const char kWorld[] =
    "world v1\nbounds 0 0 6 6\ntape green 0.5 0.5 3.5 0.5\ntape red 0.5 0.5 0.5 3.5\nstart 1.5 1.5 225\n";

app::localization::TapeFinder g_finder;
app::vision::FrameImage g_frame;
sim::World g_world;
sim::TapeFrame g_tape_frame;
sim::CameraRenderer g_renderer;

bool set_up() {
    static bool ready = false;
    if (ready) return true;
    sim::WorldError error{};
    char why[160];
    ready = sim::parse_world_text("bench.world", kWorld, std::strlen(kWorld), ".", &g_world, &error) &&
            sim::tape_frame_of(g_world, &g_tape_frame, why, sizeof why) &&
            g_renderer.init(g_world, sim::CameraRenderConfig{}, why, sizeof why) &&
            g_finder.configure(app::localization::TapeFinderConfig{});
    if (!ready) std::fprintf(stderr, "bench_localization: set-up failed\n");
    return ready;
}

void render_tape_pose(double x_m, double y_m, double heading_rad) {
    g_renderer.render(g_tape_frame.x_m + x_m, g_tape_frame.y_m + y_m, heading_rad, g_frame.view());
}

double median_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}
double percentile_of(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

// The same pipeline as OpenCV calls: classes by channel arithmetic
// (eqs. 4.1-4.2), cv::dilate, Zhang-Suen thinning, the top view through the
// project's own table (OpenCV has no such camera model), cv::HoughLinesPointSet.
double opencv_pipeline_us(const app::vision::FrameTopViewTable& table) {
    cv::Mat rgb(app::vision::kFrameHeight, app::vision::kFrameWidth, CV_8UC3, g_frame.pixels);
    cv::Mat channels[3];
    cv::Mat r16, g16, b16, red, green, tapes, dilated, skeleton;
    std::vector<cv::Point> nonzero;
    std::vector<cv::Point2f> floor_points;
    cv::Mat lines;
    return bench::median_ns_per_call(9, 50, [&] {
        cv::split(rgb, channels);
        channels[0].convertTo(r16, CV_16S, 10);
        channels[1].convertTo(g16, CV_16S, 1);
        channels[2].convertTo(b16, CV_16S, 1);
        cv::Mat red_a = r16 > g16 * 18, red_b = r16 > b16 * 17;
        cv::Mat green_a = g16 * 10 > r16 * 1.3, green_b = g16 * 10 > b16 * 13;
        cv::bitwise_and(red_a, red_b, red);
        cv::bitwise_and(green_a, green_b, green);
        cv::bitwise_or(red, green, tapes);
        cv::dilate(tapes, dilated, cv::Mat());
        cv::ximgproc::thinning(dilated, skeleton, cv::ximgproc::THINNING_ZHANGSUEN);
        cv::findNonZero(skeleton, nonzero);
        floor_points.clear();
        for (const cv::Point& p : nonzero) {
            const app::vision::HoughPoint c = table.cells[p.y * app::vision::kFrameWidth + p.x];
            floor_points.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
        }
        if (!floor_points.empty()) {
            cv::HoughLinesPointSet(floor_points, lines, 2, 1, -600, 600, 1, 0, kPi, kPi / 180);
        }
    }) / 1000.0;
}

void bench_pipeline() {
    if (!set_up()) return;
    render_tape_pose(0.9, 0.8, -135 * kPi / 180);
    app::vision::ClassCounts counts{};
    app::vision::OrthogonalPair pair{};
    const int kRepeats = 15;
    const int kCalls = 200;
    // Each stage is timed on its own, repeated on the same input. Thinning
    // works in place, so it is timed together with the dilation that
    // refills its input, and the dilation's own time is subtracted.
    const double classify_us = bench::median_ns_per_call(kRepeats, kCalls, [&] { counts = g_finder.stage_classify(g_frame.view()); }) / 1000.0;
    // The same stage with each kernel the CPU has (the table's runs on every CPU).
    const app::vision::ClassifyKernel fastest = app::vision::selected_classify_kernel();
    constexpr int kKernels = 3;  // table, ssse3, avx2 (ClassifyKernel's order)
    double kernel_us[kKernels] = {-1.0, -1.0, -1.0};
    for (int k = 0; k < kKernels; ++k) {
        if (app::vision::select_classify_kernel(static_cast<app::vision::ClassifyKernel>(k))) {
            kernel_us[k] = bench::median_ns_per_call(kRepeats, kCalls, [&] { counts = g_finder.stage_classify(g_frame.view()); }) / 1000.0;
        }
    }
    (void)app::vision::select_classify_kernel(fastest);
    const double dilate_us = bench::median_ns_per_call(kRepeats, kCalls, [&] { g_finder.stage_dilate(); }) / 1000.0;
    const double dilate_thin_us = bench::median_ns_per_call(kRepeats, kCalls, [&] {
        g_finder.stage_dilate();
        (void)g_finder.stage_thin();
    }) / 1000.0;
    const double project_us = bench::median_ns_per_call(kRepeats, kCalls, [&] { (void)g_finder.stage_project(); }) / 1000.0;
    const double hough_us = bench::median_ns_per_call(kRepeats, kCalls, [&] { pair = g_finder.stage_hough(); }) / 1000.0;
    const double solve_us = bench::median_ns_per_call(kRepeats, kCalls, [&] { (void)g_finder.stage_solve(counts, pair); }) / 1000.0;
    app::localization::TapeFinderResult result{};
    const double total_us = bench::median_ns_per_call(kRepeats, kCalls, [&] { result = g_finder.find(g_frame.view()); }) / 1000.0;
    static app::vision::FrameTopViewTable table;
    (void)app::vision::build_topview_table(app::vision::ThesisCamera{}, &table);
    const double opencv_us = opencv_pipeline_us(table);
    static const char* const kKernelNotes[kKernels] = {"(the table's kernel)", "(the SSSE3 kernel)",
                                                       "(the AVX2 kernel)"};
    bench::report("localization pipeline: classify (us)", classify_us, "us", -1.0,
                  kKernelNotes[static_cast<int>(fastest)]);
    static const char* const kKernelRows[kKernels] = {"localization pipeline: classify, the table's kernel (us)",
                                                      "localization pipeline: classify, the SSSE3 kernel (us)",
                                                      "localization pipeline: classify, the AVX2 kernel (us)"};
    for (int k = 0; k < kKernels; ++k) {
        if (kernel_us[k] >= 0.0) bench::report(kKernelRows[k], kernel_us[k], "us");
    }
    bench::report("localization pipeline: dilate (us)", dilate_us, "us");
    bench::report("localization pipeline: thin (us)", dilate_thin_us - dilate_us, "us");
    bench::report("localization pipeline: top view (us)", project_us, "us");
    bench::report("localization pipeline: hough + pair (us)", hough_us, "us");
    bench::report("localization pipeline: fit + pose (us)", solve_us, "us");
    bench::report("localization pipeline: whole frame (us)", total_us, "us", 150.0, result.found ? "(pose found)" : "(NO POSE)");
    bench::report("localization pipeline: OpenCV composition (us)", opencv_us, "us");
    bench::report("localization pipeline: OpenCV / ours (x, target >= 5)", opencv_us / total_us, "x");
}

void bench_accuracy() {
    if (!set_up()) return;
    sim::Rng rng(20261213);
    std::vector<double> position_cm;
    std::vector<double> heading_deg;
    int missed = 0;
    int false_fixes = 0;
    int refused_correctly = 0;
    constexpr int kFrames = 200;
    constexpr int kNegatives = 50;
    for (int k = 0; k < kFrames + kNegatives; ++k) {
        const bool positive = k < kFrames;
        // Inside the square, facing the corner (within 25 degrees); the
        // negatives face away from it, or along one tape only.
        const double x = 0.45 + rng.uniform() * 1.05;
        const double y = 0.45 + rng.uniform() * 1.05;
        const double to_corner = std::atan2(-y, -x);
        const double heading = positive ? to_corner + (rng.uniform() - 0.5) * 50.0 * kPi / 180.0
                                        : to_corner + kPi + (rng.uniform() - 0.5) * 120.0 * kPi / 180.0;
        g_renderer.set_illumination(sim::random_illumination(&rng));
        render_tape_pose(x, y, heading);
        const app::localization::TapeFinderResult r = g_finder.find(g_frame.view());
        if (!r.found) {
            if (positive) ++missed; else ++refused_correctly;
            continue;
        }
        const double dp_cm = 100.0 * std::hypot(r.pose.x_m - x, r.pose.y_m - y);
        const double dh_deg = std::fabs(std::remainder(r.pose.theta_rad - heading, 2 * kPi)) * 180.0 / kPi;
        if (!positive || dp_cm > 5.0 || dh_deg > 2.0) {
            ++false_fixes;  // a pose where there should be none, or one far off
            if (!positive) continue;
        }
        position_cm.push_back(dp_cm);
        heading_deg.push_back(dh_deg);
    }
    g_renderer.set_illumination(sim::Illumination{});
    bench::report("localization: position error median (cm)", median_of(position_cm), "cm", 0.5);
    bench::report("localization: position error 95th pct (cm)", percentile_of(position_cm, 0.95), "cm", 1.5);
    bench::report("localization: heading error median (deg)", median_of(heading_deg), "deg", 0.2);
    bench::report("localization: heading error 95th pct (deg)", percentile_of(heading_deg, 0.95), "deg", 0.5);
    bench::report("localization: missed fixes (% of 200 that should localize)", 100.0 * missed / kFrames, "%");
    bench::report("localization: false fixes (count, target 0)", false_fixes, "", 0.0);
    bench::report("localization: correct refusals (of 50 that should not)", refused_correctly, "");
}

}  // namespace

B21R_BENCHMARK("localization/pipeline", bench_pipeline);
B21R_BENCHMARK("localization/accuracy", bench_accuracy);
