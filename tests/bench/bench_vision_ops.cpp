// Benchmarks of the vision operators (classify, dilate, Xia's thinning, top
// view, Hough with the orthogonal pair, the blue mask) beside the same stages
// composed of OpenCV calls, on the same frames in the same run; at 160x120
// and 640x480, each stage's 640x480 / 160x120 ratio, and the whole
// localization pipeline's (issue 4: a 640x480 frame within 16 times a
// 160x120 one, the pixel ratio).
//
// The frame is generated here with a seeded generator (no files): a grey
// floor with noise, a red and a green tape band meeting at a corner, a few
// blue obstacle-base patches. Thinning is another module's stage: the Hough
// and top-view stages vote with the bands' one-pixel centre lines (what a
// skeleton of them is), so their figures do not depend on the thinner; the
// thinning stage thins this frame's dilated tape mask (6 px bands at
// 160x120, 24 px at 640x480, widened by the dilation), beside OpenCV's
// Zhang-Suen thinning of the same mask.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "bench.hpp"
#include "vision/classify.hpp"
#include "vision/hough.hpp"
#include "vision/morphology.hpp"
#include "vision/thinning.hpp"
#include "vision/topview.hpp"

namespace {

using namespace app::vision;

constexpr int kRepeats = 15;

// A small linear congruential generator (Numerical Recipes' constants), so
// every run sees the same frame.
struct Lcg {
    uint32_t state;
    uint32_t next() {
        state = state * 1664525u + 1013904223u;
        return state >> 8;
    }
    int noise(int amplitude) { return static_cast<int>(next() % static_cast<uint32_t>(2 * amplitude + 1)) - amplitude; }
};

uint8_t clamp8(int v) { return static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); }

// The scene, at any size: coordinates scaled from 160x120.
struct Scene {
    int width;
    int height;
    std::vector<Rgb> frame;
    std::vector<uint8_t> skeleton;  // the bands' centre lines
};

Scene make_scene(int width, int height) {
    Scene s{width, height, std::vector<Rgb>(static_cast<size_t>(width * height)),
            std::vector<uint8_t>(static_cast<size_t>(width * height), 0)};
    Lcg rng{12345u};
    const double k = width / 160.0;
    // The corner at (col 95, row 70) of 160x120; red runs to the upper left,
    // green to the lower left; bands 6 px wide (a 5 cm tape at 1-2 m).
    const double cx = 95.0 * k;
    const double cy = 70.0 * k;
    const double half_band = 3.0 * k;
    const double red_dx = -0.92, red_dy = -0.39;    // unit direction of the red band
    const double green_dx = -0.39, green_dy = 0.92;  // perpendicular: the green band
    for (int row = 0; row < height; ++row) {
        for (int col = 0; col < width; ++col) {
            const double x = col - cx;
            const double y = row - cy;
            const double along_red = x * red_dx + y * red_dy;
            const double across_red = std::fabs(-x * red_dy + y * red_dx);
            const double along_green = x * green_dx + y * green_dy;
            const double across_green = std::fabs(-x * green_dy + y * green_dx);
            int r = 125, g = 120, b = 112;  // grey floor
            if (along_red >= -half_band && across_red <= half_band) {
                r = 190, g = 40, b = 45;
            } else if (along_green >= -half_band && across_green <= half_band) {
                r = 40, g = 150, b = 60;
            }
            // Blue patches: three obstacle bases.
            const int patch_cols[3] = {20, 130, 60};
            const int patch_rows[3] = {100, 20, 10};
            for (int p = 0; p < 3; ++p) {
                if (std::abs(col - static_cast<int>(patch_cols[p] * k)) < static_cast<int>(8 * k) &&
                    std::abs(row - static_cast<int>(patch_rows[p] * k)) < static_cast<int>(3 * k)) {
                    r = 40, g = 60, b = 170;
                }
            }
            const size_t at = static_cast<size_t>(row * width + col);
            s.frame[at] = Rgb{clamp8(r + rng.noise(12)), clamp8(g + rng.noise(12)), clamp8(b + rng.noise(12))};
            const bool on_red_line = along_red >= 0.0 && std::lround(-x * red_dy + y * red_dx) == 0;
            const bool on_green_line = along_green >= 0.0 && std::lround(-x * green_dy + y * green_dx) == 0;
            s.skeleton[at] = on_red_line || on_green_line ? 1 : 0;
        }
    }
    return s;
}

// Static storage, as the firmware would have it (the 640x480 table is host-only).
TopViewTable<kMaxWidth, kMaxHeight> g_table;
HoughAccumulator g_hough;
TopViewGrid g_grid;
uint8_t g_tape[kMaxWidth * kMaxHeight];
uint8_t g_blue[kMaxWidth * kMaxHeight];
uint8_t g_classes[kMaxWidth * kMaxHeight];
uint8_t g_dilated[kMaxWidth * kMaxHeight];
uint8_t g_thinned[kMaxWidth * kMaxHeight];
XiaFrameWorkspace g_xia_frame;  // the firmware's, for 160x120
XiaWorkspace g_xia_vga;         // up to 640x480
HoughPoint g_points[kMaxWidth * kMaxHeight];
volatile int g_sink;

struct StageTimes {
    double ours_us;
    double opencv_us;
};

// Ours per stage at one frame size, for the 640x480 / 160x120 ratios.
struct SizeTimes {
    double classify_us;
    double dilate_us;
    double thin_us;
    double topview_us;
    double grid_us;
    double hough_us;
    double blue_us;
    double pipeline_us;  // without thinning
    double whole_us;     // the five stages of the localization pipeline
};

void report_pair(const char* size, const char* stage, StageTimes t, double target_us) {
    char name[96];
    std::snprintf(name, sizeof name, "%s %s, ours (us)", size, stage);
    bench::report(name, t.ours_us, "us", target_us);
    std::snprintf(name, sizeof name, "%s %s, OpenCV (us)", size, stage);
    bench::report(name, t.opencv_us, "us");
    std::snprintf(name, sizeof name, "%s %s, OpenCV / ours", size, stage);
    bench::report(name, t.opencv_us / t.ours_us, "x");
}

// OpenCV's composition of eqs. 4.1-4.2 (+ the brightness guard) and 5.12.
struct OpenCvClassify {
    cv::Mat r, g, b, r10, g10, b10, tape, blue;
    void run(const cv::Mat& rgb, bool tape_wanted, bool blue_wanted) {
        cv::Mat channels[3];
        cv::split(rgb, channels);
        channels[0].convertTo(r10, CV_16S, 10);
        channels[1].convertTo(g10, CV_16S, 10);
        channels[2].convertTo(b10, CV_16S, 10);
        if (tape_wanted) {
            cv::Mat red = (r10 > g10 * 1.8) & (r10 > b10 * 1.7) & (channels[0] > kMinTapeLevel);
            cv::Mat green = (g10 > r10 * 1.3) & (g10 > b10 * 1.3) & (channels[1] > kMinTapeLevel);
            tape = red | green;
        }
        if (blue_wanted) {
            blue = (channels[2] > kMinBlueLevel) & (b10 > r10 * 1.28) & (b10 > g10 * 1.10);
        }
    }
};

// The orthogonal pair from OpenCV's sorted line list: the first line and the
// first after it within 90 +/- 5 degrees.
int opencv_pair(const std::vector<cv::Vec3d>& lines) {
    if (lines.empty()) {
        return 0;
    }
    for (size_t k = 1; k < lines.size(); ++k) {
        double d = std::fabs(lines[k][2] - lines[0][2]) * 180.0 / kHoughPi;
        d = std::fmod(d, 180.0);
        if (std::fabs(d - 90.0) <= 5.0) {
            return static_cast<int>(lines[k][0]);
        }
    }
    return 0;
}

SizeTimes bench_size(int width, int height, const char* label, double scale) {
    const Scene scene = make_scene(width, height);
    ThesisCameraParams params;
    params.rows = height;
    params.cols = width;
    const ThesisCamera camera(params);
    build_topview_table(camera, &g_table);
    const TopViewTableView table = view_of(g_table);
    const ConstRgbView frame{scene.frame.data(), width, height, width};
    const ConstGrayView skeleton{scene.skeleton.data(), width, height, width};
    const GrayView tape{g_tape, width, height, width};
    const GrayView dilated{g_dilated, width, height, width};
    if (!g_hough.configure(topview_hough_config())) {
        std::printf("hough: configure failed\n");
        return SizeTimes{};
    }

    cv::Mat rgb(height, width, CV_8UC3, const_cast<Rgb*>(scene.frame.data()));
    cv::Mat cv_skeleton(height, width, CV_8UC1, const_cast<uint8_t*>(scene.skeleton.data()));
    OpenCvClassify cv_classify;
    cv::Mat cv_dilated;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
    // OpenCV's top view: the pixels' floor points through the homography
    // that best fits the table (cv::findHomography on the table itself).
    std::vector<cv::Point2f> image_points;
    std::vector<cv::Point2f> floor_points;
    for (int row = 0; row < height; row += 4) {
        for (int col = 0; col < width; col += 4) {
            const HoughPoint c = g_table.cells[row * width + col];
            image_points.emplace_back(static_cast<float>(col), static_cast<float>(row));
            floor_points.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
        }
    }
    cv::Mat h(3, 3, CV_64F);
    {
        // Least squares by hand (calib3d is not linked): DLT via cv::SVD.
        cv::Mat a(static_cast<int>(2 * image_points.size()), 9, CV_64F, cv::Scalar(0));
        for (size_t k = 0; k < image_points.size(); ++k) {
            const double u = image_points[k].x, v = image_points[k].y, x = floor_points[k].x, y = floor_points[k].y;
            double* r0 = a.ptr<double>(static_cast<int>(2 * k));
            double* r1 = a.ptr<double>(static_cast<int>(2 * k + 1));
            const double row0[9] = {u, v, 1, 0, 0, 0, -x * u, -x * v, -x};
            const double row1[9] = {0, 0, 0, u, v, 1, -y * u, -y * v, -y};
            for (int i = 0; i < 9; ++i) {
                r0[i] = row0[i];
                r1[i] = row1[i];
            }
        }
        // Only the 9x9 V^T is needed (its last row is the null vector): the
        // thin decomposition, not FULL_UV, whose square U is 2n x 2n doubles
        // for n points, 11.8 GB at 640x480 (it took the machine's memory).
        cv::Mat w, uu, vt;
        cv::SVD::compute(a, w, uu, vt);
        h = vt.row(8).reshape(1, 3).clone();
    }
    std::vector<cv::Point> nonzero;
    std::vector<cv::Point2f> nonzero_f;
    std::vector<cv::Point2f> projected;
    std::vector<cv::Vec3d> lines;

    StageTimes classify_t{};
    classify_t.ours_us = bench::median_ns_per_call(kRepeats, 200, [&] {
        ClassifyOutputs out;
        out.tape_mask = tape;
        out.class_image = GrayView{g_classes, width, height, width};
        g_sink = classify(frame, out).red;
    }) / 1000.0;
    classify_t.opencv_us = bench::median_ns_per_call(kRepeats, 50, [&] { cv_classify.run(rgb, true, false); }) / 1000.0;
    report_pair(label, "classify (tape mask + class image)", classify_t, 15.0 * scale);

    StageTimes dilate_t{};
    dilate_t.ours_us = bench::median_ns_per_call(kRepeats, 500, [&] { dilate3x3(as_const(tape), dilated); }) / 1000.0;
    cv::Mat cv_tape(height, width, CV_8UC1, g_tape);
    dilate_t.opencv_us = bench::median_ns_per_call(kRepeats, 200, [&] { cv::dilate(cv_tape, cv_dilated, kernel); }) / 1000.0;
    report_pair(label, "dilate 3x3", dilate_t, 10.0 * scale);

    // Xia's thinning works in place: each call copies the dilated mask in
    // first (0.1 us at 160x120), and so does OpenCV's (into its output).
    const size_t mask_bytes = static_cast<size_t>(width) * static_cast<size_t>(height);
    const GrayView thinned{g_thinned, width, height, width};
    const bool frame_size = width <= kFrameWidth && height <= kFrameHeight;
    StageTimes thin_t{};
    thin_t.ours_us = bench::median_ns_per_call(kRepeats, frame_size ? 200 : 20, [&] {
        std::memcpy(g_thinned, g_dilated, mask_bytes);
        g_sink = frame_size ? xia_thin(thinned, g_xia_frame).passes : xia_thin(thinned, g_xia_vga).passes;
    }) / 1000.0;
    const cv::Mat cv_mask = cv_dilated * 255;  // OpenCV's thinning wants 0/255
    cv::Mat cv_thinned;
    thin_t.opencv_us = bench::median_ns_per_call(kRepeats, frame_size ? 5 : 1, [&] {
        cv::ximgproc::thinning(cv_mask, cv_thinned, cv::ximgproc::THINNING_ZHANGSUEN);
    }) / 1000.0;
    report_pair(label, "Xia thinning of the dilated tape mask", thin_t, -1.0);

    int point_count = 0;
    StageTimes topview_t{};
    topview_t.ours_us = bench::median_ns_per_call(kRepeats, 500, [&] {
        point_count = project_to_points(skeleton, table, g_points, kMaxWidth * kMaxHeight);
    }) / 1000.0;
    topview_t.opencv_us = bench::median_ns_per_call(kRepeats, 200, [&] {
        cv::findNonZero(cv_skeleton, nonzero);
        cv::Mat(nonzero).convertTo(nonzero_f, CV_32F);
        cv::perspectiveTransform(nonzero_f, projected, h);
    }) / 1000.0;
    report_pair(label, "top view, point list", topview_t, 10.0 * scale);
    const double grid_us = bench::median_ns_per_call(kRepeats, 200, [&] {
        g_grid.clear();
        project_to_grid(skeleton, table, &g_grid);
        g_sink = g_grid.to_points(g_points, kMaxWidth * kMaxHeight);
    }) / 1000.0;
    char name[96];
    std::snprintf(name, sizeof name, "%s top view, grid image + its points, ours (us)", label);
    bench::report(name, grid_us, "us");
    point_count = project_to_points(skeleton, table, g_points, kMaxWidth * kMaxHeight);
    std::snprintf(name, sizeof name, "%s skeleton points voting", label);
    bench::report(name, point_count, "pts");

    StageTimes hough_t{};
    OrthogonalPair pair{};
    hough_t.ours_us = bench::median_ns_per_call(kRepeats, 20, [&] {
        g_hough.clear();
        g_hough.vote(g_points, point_count);
        pair = find_orthogonal_pair(g_hough);
    }) / 1000.0;
    std::vector<cv::Point2f> cv_points;
    for (int k = 0; k < point_count; ++k) {
        cv_points.emplace_back(static_cast<float>(g_points[k].x), static_cast<float>(g_points[k].y));
    }
    const HoughConfig hc = topview_hough_config();
    const double rho_limit = std::hypot(hc.x_max, hc.y_min);
    hough_t.opencv_us = bench::median_ns_per_call(kRepeats, 5, [&] {
        cv::HoughLinesPointSet(cv_points, lines, 64, 10, -rho_limit, rho_limit, 1.0, 0.0, kHoughPi, kHoughPi / 180.0);
        g_sink = opencv_pair(lines);
    }) / 1000.0;
    report_pair(label, "Hough + orthogonal pair", hough_t, 40.0 * scale);
    std::printf("    (ours: strongest %d votes at %.0f deg, second %d at %.0f deg)\n", pair.strongest.votes,
                pair.strongest.theta_rad * 180.0 / kHoughPi, pair.second.votes, pair.second.theta_rad * 180.0 / kHoughPi);

    StageTimes blue_t{};
    const GrayView blue{g_blue, width, height, width};
    blue_t.ours_us = bench::median_ns_per_call(kRepeats, 200, [&] {
        (void)classify_blue(frame, blue);  // the navigation's pass: the blue mask alone
        g_sink = project_to_points(as_const(blue), table, g_points, kMaxWidth * kMaxHeight);
    }) / 1000.0;
    blue_t.opencv_us = bench::median_ns_per_call(kRepeats, 50, [&] {
        cv_classify.run(rgb, false, true);
        cv::findNonZero(cv_classify.blue, nonzero);
        cv::Mat(nonzero).convertTo(nonzero_f, CV_32F);
        if (!nonzero_f.empty()) {
            cv::perspectiveTransform(nonzero_f, projected, h);
        }
    }) / 1000.0;
    report_pair(label, "blue mask + its floor points", blue_t, -1.0);

    StageTimes pipeline{classify_t.ours_us + dilate_t.ours_us + topview_t.ours_us + hough_t.ours_us,
                        classify_t.opencv_us + dilate_t.opencv_us + topview_t.opencv_us + hough_t.opencv_us};
    report_pair(label, "localization without thinning (sum)", pipeline, -1.0);
    const StageTimes whole{pipeline.ours_us + thin_t.ours_us, pipeline.opencv_us + thin_t.opencv_us};
    report_pair(label, "localization pipeline, all five stages (sum)", whole, -1.0);
    return SizeTimes{classify_t.ours_us, dilate_t.ours_us, thin_t.ours_us, topview_t.ours_us, grid_us,
                     hough_t.ours_us, blue_t.ours_us, pipeline.ours_us, whole.ours_us};
}

// Issue 4: a 640x480 frame within 16 times (the pixel ratio) a 160x120 one.
void report_ratio(const char* stage, double small_us, double large_us) {
    char name[96];
    std::snprintf(name, sizeof name, "640x480 / 160x120 %s", stage);
    bench::report(name, large_us / small_us, "x", 16.0);
}

void bench_vision_ops() {
    cv::setNumThreads(1);  // the superloop is single-threaded
    const SizeTimes small = bench_size(kFrameWidth, kFrameHeight, "160x120", 1.0);
    const SizeTimes large = bench_size(kMaxWidth, kMaxHeight, "640x480", 16.0);
    report_ratio("classify", small.classify_us, large.classify_us);
    report_ratio("dilate 3x3", small.dilate_us, large.dilate_us);
    report_ratio("top view, point list", small.topview_us, large.topview_us);
    report_ratio("top view, grid", small.grid_us, large.grid_us);
    report_ratio("Hough + orthogonal pair", small.hough_us, large.hough_us);
    report_ratio("blue mask + floor points", small.blue_us, large.blue_us);
    report_ratio("Xia thinning, dilated tape mask", small.thin_us, large.thin_us);
    report_ratio("localization without thinning", small.pipeline_us, large.pipeline_us);
    report_ratio("localization pipeline, all five stages", small.whole_us, large.whole_us);
}

}  // namespace

B21R_BENCHMARK("vision/ops", bench_vision_ops);
