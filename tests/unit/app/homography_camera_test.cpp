// The homography camera: a synthetic pinhole round trip, the DLT recovering
// it from correspondences, and how close a fitted homography comes to the
// thesis' (non-pinhole) model.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>

#include "vision/homography_camera.hpp"

using namespace app::vision;

namespace {

PinholeMount b21r_like_mount() {
    PinholeMount m;
    m.fx_px = 190.0;
    m.fy_px = 185.0;
    m.x_m = 0.27;
    m.height_m = 1.05;
    m.tilt_rad = 40.0 * M_PI / 180.0;
    m.pan_rad = 3.0 * M_PI / 180.0;
    return m;
}

}  // namespace

TEST_GROUP(HomographyCamera){};

TEST(HomographyCamera, PutsThePrincipalPointOnTheOpticalAxisOnTheFloor) {
    PinholeMount m = b21r_like_mount();
    m.pan_rad = 0.0;
    const HomographyCamera camera = HomographyCamera::from_pinhole(m);
    FloorPoint p{};
    CHECK_TRUE(camera.pixel_to_floor(m.ci_px, m.cj_px, &p));
    DOUBLES_EQUAL(m.x_m + m.height_m * std::tan(m.tilt_rad), p.x_m, 1e-9);
    DOUBLES_EQUAL(0.0, p.y_m, 1e-12);
}

TEST(HomographyCamera, PutsImageRightOnTheRobotsRight) {
    PinholeMount m = b21r_like_mount();
    m.pan_rad = 0.0;
    const HomographyCamera camera = HomographyCamera::from_pinhole(m);
    FloorPoint right{};
    FloorPoint bottom{};
    CHECK_TRUE(camera.pixel_to_floor(m.ci_px, 150.0, &right));
    CHECK_TRUE(camera.pixel_to_floor(115.0, m.cj_px, &bottom));
    CHECK(right.y_m < 0.0);
    CHECK(bottom.x_m < m.x_m + m.height_m * std::tan(m.tilt_rad));  // lower rows are nearer
}

TEST(HomographyCamera, RoundTripsPixelsThroughTheFloor) {
    const HomographyCamera camera = HomographyCamera::from_pinhole(b21r_like_mount());
    for (double i = 1.0; i <= 120.0; i += 7.0) {
        for (double j = 1.0; j <= 160.0; j += 9.0) {
            FloorPoint p{};
            CHECK_TRUE(camera.pixel_to_floor(i, j, &p));
            double bi = 0.0;
            double bj = 0.0;
            CHECK_TRUE(camera.floor_to_pixel(p, &bi, &bj));
            DOUBLES_EQUAL(i, bi, 1e-9);
            DOUBLES_EQUAL(j, bj, 1e-9);
        }
    }
}

TEST(HomographyCamera, RefusesPixelsAboveTheHorizon) {
    PinholeMount m = b21r_like_mount();
    m.tilt_rad = 80.0 * M_PI / 180.0;  // the horizon is inside the image
    const HomographyCamera camera = HomographyCamera::from_pinhole(m);
    FloorPoint p{};
    CHECK_FALSE(camera.pixel_to_floor(1.0, 80.0, &p));
    CHECK_TRUE(camera.pixel_to_floor(120.0, 80.0, &p));
}

TEST(HomographyCamera, EstimatesThePinholeFromFourCorrespondences) {
    const HomographyCamera truth = HomographyCamera::from_pinhole(b21r_like_mount());
    const double is[4] = {10.0, 10.0, 110.0, 110.0};
    const double js[4] = {15.0, 150.0, 15.0, 150.0};
    FloorPoint floor[4];
    for (int k = 0; k < 4; ++k) {
        CHECK_TRUE(truth.pixel_to_floor(is[k], js[k], &floor[k]));
    }
    HomographyCamera fitted;
    CHECK_TRUE(fitted.estimate(floor, is, js, 4));
    FloorPoint a{};
    FloorPoint b{};
    CHECK_TRUE(truth.pixel_to_floor(60.0, 70.0, &a));
    CHECK_TRUE(fitted.pixel_to_floor(60.0, 70.0, &b));
    DOUBLES_EQUAL(a.x_m, b.x_m, 1e-9);
    DOUBLES_EQUAL(a.y_m, b.y_m, 1e-9);
}

TEST(HomographyCamera, RefusesCollinearCorrespondences) {
    const FloorPoint floor[4] = {{1.0, 0.0}, {1.5, 0.0}, {2.0, 0.0}, {2.5, 0.0}};
    const double is[4] = {100.0, 80.0, 60.0, 40.0};
    const double js[4] = {80.0, 80.0, 80.0, 80.0};
    HomographyCamera fitted;
    CHECK_FALSE(fitted.estimate(floor, is, js, 4));
}

TEST(HomographyCamera, ApproximatesTheThesisModelWithinFiveCentimetres) {
    // The thesis' model is not a pinhole; the best homography through a grid
    // of its correspondences is an approximation. Measured: worst error over
    // the 160x120 pixels 3.9 cm (at the far corners), RMS 1.7 cm, over a view
    // 50..237 cm deep; a real mount needs a real pinhole calibration.
    const ThesisCamera thesis;
    FloorPoint floor[117];
    double is[117];
    double js[117];
    int n = 0;
    for (int i = 1; i <= 120; i += 14) {
        for (int j = 1; j <= 160; j += 13) {
            floor[n] = thesis.pixel_to_floor(i, j);
            is[n] = i;
            js[n] = j;
            ++n;
        }
    }
    HomographyCamera fitted;
    CHECK_TRUE(fitted.estimate(floor, is, js, n));
    double worst_cm = 0.0;
    double sum_sq = 0.0;
    int count = 0;
    for (int i = 1; i <= 120; ++i) {
        for (int j = 1; j <= 160; ++j) {
            const FloorPoint t = thesis.pixel_to_floor(i, j);
            FloorPoint h{};
            CHECK_TRUE(fitted.pixel_to_floor(i, j, &h));
            const double e = 100.0 * std::hypot(t.x_m - h.x_m, t.y_m - h.y_m);
            worst_cm = e > worst_cm ? e : worst_cm;
            sum_sq += e * e;
            ++count;
        }
    }
    std::printf("\n  homography vs thesis model: worst %.2f cm, rms %.2f cm\n", worst_cm, std::sqrt(sum_sq / count));
    CHECK(worst_cm < 5.0);
}
