// The total-least-squares refinement of a Hough line.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <random>
#include <vector>

#include "localization/line_fit.hpp"

using app::localization::Line;
using app::localization::LineFit;
using app::localization::Point2;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Points on the line (theta, rho) from t0 to t1 along it, with optional
// perpendicular noise.
std::vector<Point2> points_on(const Line& line, double t0, double t1, int n, double noise_m = 0.0, int seed = 1) {
    std::mt19937_64 random(static_cast<uint64_t>(seed));
    std::normal_distribution<double> jitter(0.0, noise_m > 0 ? noise_m : 1e-300);
    std::vector<Point2> points;
    const double c = std::cos(line.theta_rad);
    const double s = std::sin(line.theta_rad);
    for (int k = 0; k < n; ++k) {
        const double t = t0 + (t1 - t0) * k / (n - 1);
        const double off = noise_m > 0 ? jitter(random) : 0.0;
        points.push_back(Point2{(line.rho_m + off) * c - t * s, (line.rho_m + off) * s + t * c});
    }
    return points;
}

}  // namespace

TEST_GROUP(LineFit){};

TEST(LineFit, RecoversAnExactLineFromAnOffByOneBinGuess) {
    const Line truth{0.7, 0.45};
    const auto points = points_on(truth, -0.5, 0.5, 50);
    const Line guess{0.7 + 0.5 * kPi / 180.0, 0.45 + 0.005};  // half a degree and half a centimetre off
    const LineFit fit = app::localization::refine_line(points.data(), points.size(), guess, 0.03, 10);
    CHECK_TRUE(fit.ok);
    LONGS_EQUAL(50, fit.used_points);
    DOUBLES_EQUAL(truth.theta_rad, fit.line.theta_rad, 1e-9);
    DOUBLES_EQUAL(truth.rho_m, fit.line.rho_m, 1e-9);
    DOUBLES_EQUAL(0.0, fit.rms_m, 1e-9);
}

TEST(LineFit, IgnoresPointsOutsideTheBand) {
    const Line truth{2.0, 0.3};
    auto points = points_on(truth, -0.4, 0.4, 40);
    // A parallel line 10 cm away (the tape's other edge, a second tape): the
    // pipeline fits each colour's own pixels, so a crossing line never mixes in.
    const auto other = points_on(Line{2.0, 0.4}, -0.4, 0.4, 40);
    points.insert(points.end(), other.begin(), other.end());
    const LineFit fit = app::localization::refine_line(points.data(), points.size(), truth, 0.02, 10);
    CHECK_TRUE(fit.ok);
    DOUBLES_EQUAL(truth.theta_rad, fit.line.theta_rad, 1e-9);
    DOUBLES_EQUAL(truth.rho_m, fit.line.rho_m, 1e-9);
}

TEST(LineFit, AveragesOutNoiseBeyondTheBinResolution) {
    const Line truth{4.0, 0.8};
    const auto points = points_on(truth, -0.6, 0.6, 400, 0.003, 5);  // 3 mm of jitter
    const LineFit fit = app::localization::refine_line(points.data(), points.size(), Line{4.0 + 0.01, 0.805}, 0.02, 10);
    CHECK_TRUE(fit.ok);
    // Expected spread: 3 mm sqrt(12 / 400) / 1.2 m = 0.025 deg; allow four of
    // them, a tenth of a 1-degree Hough bin.
    DOUBLES_EQUAL(truth.theta_rad, fit.line.theta_rad, 0.1 * kPi / 180.0);
    DOUBLES_EQUAL(truth.rho_m, fit.line.rho_m, 0.0005);
    DOUBLES_EQUAL(0.003, fit.rms_m, 0.0005);
}

TEST(LineFit, KeepsTheNormalPointingAtTheLineForEveryDirection) {
    for (int degrees = 0; degrees < 360; degrees += 15) {
        const Line truth{degrees * kPi / 180.0, 0.5};
        const auto points = points_on(truth, -0.3, 0.3, 20);
        const LineFit fit = app::localization::refine_line(points.data(), points.size(), truth, 0.02, 5);
        CHECK_TRUE(fit.ok);
        CHECK(fit.line.rho_m > 0.0);
        DOUBLES_EQUAL(0.0, std::remainder(fit.line.theta_rad - truth.theta_rad, 2 * kPi), 1e-9);
    }
}

TEST(LineFit, FailsWithTooFewPoints) {
    const auto points = points_on(Line{1.0, 0.4}, -0.1, 0.1, 4);
    const LineFit fit = app::localization::refine_line(points.data(), points.size(), Line{1.0, 0.4}, 0.02, 10);
    CHECK_FALSE(fit.ok);
    LONGS_EQUAL(4, fit.used_points);
}

TEST(LineFit, FitsTwoOrthogonalLinesTogether) {
    // Green: normal 40 deg, rho 0.6; red: normal -50 deg (= 310), rho 0.9.
    const Line green{40 * kPi / 180, 0.6};
    const Line red{310 * kPi / 180, 0.9};
    app::localization::LineFitAccumulator green_sums;
    app::localization::LineFitAccumulator red_sums;
    for (const Point2& p : points_on(green, -0.5, 0.5, 200, 0.004, 3)) green_sums.add(p.x_m, p.y_m);
    for (const Point2& p : points_on(red, -0.05, 0.05, 20, 0.004, 4)) red_sums.add(p.x_m, p.y_m);  // a short stub
    Line green_fit{};
    Line red_fit{};
    CHECK_TRUE(app::localization::fit_orthogonal_pair(green_sums, red_sums, Line{0.7, 0.6}, 10, &green_fit, &red_fit));
    DOUBLES_EQUAL(green.theta_rad, green_fit.theta_rad, 0.2 * kPi / 180);
    DOUBLES_EQUAL(red.theta_rad, red_fit.theta_rad, 0.2 * kPi / 180);  // the long line carries the stub's direction
    DOUBLES_EQUAL(0.6, green_fit.rho_m, 0.002);
    DOUBLES_EQUAL(0.9, red_fit.rho_m, 0.002);
    DOUBLES_EQUAL(-kPi / 2, std::remainder(red_fit.theta_rad - green_fit.theta_rad, 2 * kPi), 1e-12);
}

TEST(LineFit, RefusesAJointFitWithTooFewPointsOnALine) {
    app::localization::LineFitAccumulator green_sums;
    app::localization::LineFitAccumulator red_sums;
    green_sums.add(0.1, 0.2);
    Line a{};
    Line b{};
    CHECK_FALSE(app::localization::fit_orthogonal_pair(green_sums, red_sums, Line{0, 0}, 10, &a, &b));
}
