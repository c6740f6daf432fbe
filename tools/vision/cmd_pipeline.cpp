// b21r-vision's pipeline commands (../shared/CONTRACTS.md section 2): thin,
// hough, topview, localize, bench. All run the firmware's own code.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "commands.hpp"
#include "localization/tape_finder.hpp"
#include "vision/hough.hpp"
#include "vision/thinning.hpp"
#include "vision/topview.hpp"
#include "vision_io.hpp"

namespace vision_tool {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kCellToCm = app::vision::kTopViewCell_cm;

RgbBuffer g_rgb;
MaskBuffer g_mask;
app::vision::XiaWorkspace g_xia;  // up to 640x480 (13 MB: a host tool's static)
app::vision::HoughAccumulator g_hough;
app::localization::TapeFinder g_finder;
app::vision::FrameTopViewTable g_table;
app::vision::TopViewGrid g_grid;
MaskBuffer g_topview;

bool is_frame_size(int width, int height) {
    return width == app::vision::kFrameWidth && height == app::vision::kFrameHeight;
}

// JSON strings here are fixed reason texts; escape what could break the line.
void print_json_string(const char* text) {
    std::putchar('"');
    for (const char* c = text; *c != '\0'; ++c) {
        if (*c == '"' || *c == '\\') std::putchar('\\');
        std::putchar(*c);
    }
    std::putchar('"');
}

bool configure_finder() {
    if (!g_finder.configure(app::localization::TapeFinderConfig{})) {
        std::fprintf(stderr, "b21r-vision: the camera model does not fit the top view\n");
        return false;
    }
    return true;
}

}  // namespace

int cmd_thin(int argc, char** argv) {
    const char* kUsage = "usage: b21r-vision thin IN.pbm OUT.pbm\nThe skeleton by Xia's method (thesis section 3.2).\n";
    if (wants_help(argc, argv, kUsage)) return kExitOk;
    const char* files[2] = {};
    if (!parse_args(argc, argv, kUsage, 2, files, nullptr, 0)) return kExitUsageError;
    if (!load_mask(files[0], &g_mask)) return kExitUsageError;
    const app::vision::ThinStats stats = app::vision::xia_thin(g_mask.view(), g_xia);
    if (!save_mask(files[1], g_mask.view())) return kExitUsageError;
    std::printf("{\"passes\": %d, \"pixels_removed\": %d, \"converged\": %s}\n", stats.passes, stats.pixels_removed,
                stats.converged ? "true" : "false");
    return kExitOk;
}

int cmd_hough(int argc, char** argv) {
    const char* kUsage =
        "usage: b21r-vision hough IN.pbm [--peaks N]\n"
        "The (rho, theta) Hough transform of the black pixels (thesis section 3.4): one JSON object\n"
        "per line, strongest first; origin at the top-left pixel, rho in pixels, theta in [0, 180).\n";
    if (wants_help(argc, argv, kUsage)) return kExitOk;
    const char* files[1] = {};
    const char* peaks_text = nullptr;
    const Flag flags[] = {{"--peaks", &peaks_text, nullptr}};
    if (!parse_args(argc, argv, kUsage, 1, files, flags, 1)) return kExitUsageError;
    long peaks_wanted = 5;
    if (peaks_text != nullptr && !parse_count("--peaks", peaks_text, 1, 100, &peaks_wanted)) return kExitUsageError;
    if (!load_mask(files[0], &g_mask)) return kExitUsageError;
    if (!g_hough.configure(app::vision::image_hough_config(g_mask.width, g_mask.height))) {
        std::fprintf(stderr, "b21r-vision: %s: too large for the accumulator\n", files[0]);
        return kExitUsageError;
    }
    g_hough.clear();
    (void)g_hough.vote_mask(g_mask.view());
    app::vision::HoughPeak peaks[100];
    // Peaks closer than 5 degrees and 5 pixels are one line seen twice.
    const int found = g_hough.find_peaks(peaks, static_cast<int>(peaks_wanted), 1, 5, 5);
    for (int k = 0; k < found; ++k) {
        std::printf("{\"theta_deg\": %.1f, \"rho\": %.1f, \"votes\": %d}\n", peaks[k].theta_rad * kRadToDeg,
                    peaks[k].rho, peaks[k].votes);
    }
    return kExitOk;
}

int cmd_topview(int argc, char** argv) {
    const char* kUsage =
        "usage: b21r-vision topview IN.pbm OUT.pbm\n"
        "Projects the black pixels of a 160x120 mask onto the floor through the camera model\n"
        "(eqs. 3.18-3.20): 0.5 cm cells, C_P at the bottom centre, forward up (thesis section 4.5).\n";
    if (wants_help(argc, argv, kUsage)) return kExitOk;
    const char* files[2] = {};
    if (!parse_args(argc, argv, kUsage, 2, files, nullptr, 0)) return kExitUsageError;
    if (!load_mask(files[0], &g_mask)) return kExitUsageError;
    if (!is_frame_size(g_mask.width, g_mask.height)) {
        std::fprintf(stderr, "b21r-vision: %s: %dx%d, but the camera model is 160x120\n", files[0], g_mask.width,
                     g_mask.height);
        return kExitUsageError;
    }
    (void)app::vision::build_topview_table(app::vision::ThesisCamera{}, &g_table);
    g_grid.clear();
    (void)app::vision::project_to_grid(g_mask.view(), app::vision::view_of(g_table), &g_grid);
    // The image: rows from far (top) to near, columns from left to right.
    g_topview.set_size(app::vision::kTopViewCols, app::vision::kTopViewRows);
    for (int r = 0; r < app::vision::kTopViewRows; ++r) {
        for (int c = 0; c < app::vision::kTopViewCols; ++c) {
            const app::vision::HoughPoint cell{static_cast<int16_t>(app::vision::kTopViewXMax_cells - r),
                                               static_cast<int16_t>(app::vision::kTopViewYMax_cells - c)};
            g_topview.pixels[r * app::vision::kTopViewCols + c] = g_grid.is_marked(cell) ? 1 : 0;
        }
    }
    if (!save_mask(files[1], g_topview.view())) return kExitUsageError;
    std::printf("{\"cells\": %d, \"width\": %d, \"height\": %d, \"cell_cm\": %.1f}\n", g_grid.count(),
                app::vision::kTopViewCols, app::vision::kTopViewRows, kCellToCm);
    return kExitOk;
}

int cmd_localize(int argc, char** argv) {
    const char* kUsage =
        "usage: b21r-vision localize IN.ppm\n"
        "The robot's pose in the tape frame from one 160x120 frame (thesis chapter 4), as one JSON\n"
        "object: found, x_cm, y_cm, theta_deg and both lines, or found false with the reason.\n";
    if (wants_help(argc, argv, kUsage)) return kExitOk;
    const char* files[1] = {};
    if (!parse_args(argc, argv, kUsage, 1, files, nullptr, 0)) return kExitUsageError;
    if (!load_rgb(files[0], &g_rgb)) return kExitUsageError;
    if (!is_frame_size(g_rgb.width, g_rgb.height)) {
        std::printf("{\"found\": false, \"reason\": \"the frame is %dx%d; the camera model is 160x120\"}\n",
                    g_rgb.width, g_rgb.height);
        return kExitOk;
    }
    if (!configure_finder()) return kExitUsageError;
    const app::localization::TapeFinderResult r = g_finder.find(g_rgb.view());
    if (!r.found) {
        std::printf("{\"found\": false, \"reason\": ");
        print_json_string(r.reason);
        std::printf("}\n");
        return kExitOk;
    }
    std::printf("{\"found\": true, \"x_cm\": %.2f, \"y_cm\": %.2f, \"theta_deg\": %.2f, "
                "\"red\": {\"theta_deg\": %.2f, \"rho_cm\": %.2f}, \"green\": {\"theta_deg\": %.2f, \"rho_cm\": %.2f}}\n",
                r.pose.x_m * 100.0, r.pose.y_m * 100.0, r.pose.theta_rad * kRadToDeg, r.red.theta_rad * kRadToDeg,
                r.red.rho_m * 100.0, r.green.theta_rad * kRadToDeg, r.green.rho_m * 100.0);
    return kExitOk;
}

int cmd_bench(int argc, char** argv) {
    const char* kUsage =
        "usage: b21r-vision bench IN.ppm [--iterations N]\n"
        "Runs the localization pipeline N times (default 1000) on the frame and prints the median\n"
        "time per frame and per stage, in microseconds, as one JSON object.\n";
    if (wants_help(argc, argv, kUsage)) return kExitOk;
    const char* files[1] = {};
    const char* iterations_text = nullptr;
    const Flag flags[] = {{"--iterations", &iterations_text, nullptr}};
    if (!parse_args(argc, argv, kUsage, 1, files, flags, 1)) return kExitUsageError;
    long iterations = 1000;
    if (iterations_text != nullptr && !parse_count("--iterations", iterations_text, 1, 1000000, &iterations)) {
        return kExitUsageError;
    }
    if (!load_rgb(files[0], &g_rgb)) return kExitUsageError;
    if (!is_frame_size(g_rgb.width, g_rgb.height)) {
        std::fprintf(stderr, "b21r-vision: %s: %dx%d, but the pipeline takes 160x120 frames\n", files[0], g_rgb.width,
                     g_rgb.height);
        return kExitUsageError;
    }
    if (!configure_finder()) return kExitUsageError;
    constexpr int kStages = 7;
    const char* const kNames[kStages] = {"classify", "dilate", "thin", "topview", "hough", "fit", "pipeline"};
    // One sample per iteration and stage; medians at the end (a host tool: the heap is fine).
    static double samples[kStages][1000];
    const long kept = std::min(iterations, 1000L);
    using Clock = std::chrono::steady_clock;
    auto us = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); };
    for (long k = 0; k < iterations; ++k) {
        const Clock::time_point t0 = Clock::now();
        const app::vision::ClassCounts counts = g_finder.stage_classify(g_rgb.view());
        const Clock::time_point t1 = Clock::now();
        g_finder.stage_dilate();
        const Clock::time_point t2 = Clock::now();
        (void)g_finder.stage_thin();
        const Clock::time_point t3 = Clock::now();
        (void)g_finder.stage_project();
        const Clock::time_point t4 = Clock::now();
        const app::vision::OrthogonalPair pair = g_finder.stage_hough();
        const Clock::time_point t5 = Clock::now();
        (void)g_finder.stage_solve(counts, pair);
        const Clock::time_point t6 = Clock::now();
        const long slot = k % kept;
        const double stage_us[kStages] = {us(t0, t1), us(t1, t2), us(t2, t3), us(t3, t4), us(t4, t5), us(t5, t6), us(t0, t6)};
        for (int s = 0; s < kStages; ++s) samples[s][slot] = stage_us[s];
    }
    double median[kStages];
    for (int s = 0; s < kStages; ++s) {
        std::sort(samples[s], samples[s] + kept);
        median[s] = samples[s][kept / 2];
    }
    std::printf("{\"iterations\": %ld, \"pipeline_us\": %.2f, \"stage_us\": {", iterations, median[kStages - 1]);
    for (int s = 0; s < kStages - 1; ++s) {
        std::printf("%s\"%s\": %.2f", s == 0 ? "" : ", ", kNames[s], median[s]);
    }
    std::printf("}}\n");
    return kExitOk;
}

}  // namespace vision_tool
