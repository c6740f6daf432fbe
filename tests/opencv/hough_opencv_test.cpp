// The Hough transform against cv::HoughLines on the same masks: the same
// strongest line within one rho and one theta step. OpenCV's conventions
// are ours in the half-circle view: x = column, y = row, origin at the
// top-left pixel, theta in [0, pi), rho signed; a line near theta = 0 may
// come out as theta ~ pi with rho negated, so angles are compared modulo pi
// with rho's sign following.
#include "opencv_test_support.hpp"

#include <CppUTest/TestHarness.h>

#include <cmath>
#include <vector>

#include "vision/hough.hpp"

using namespace app::vision;

namespace {
HoughAccumulator g_hough;
constexpr double kDeg = kHoughPi / 180.0;

// |difference| of two (theta, rho) lines, folding theta's pi ambiguity.
void line_difference(double t1, double r1, double t2, double r2, double* dt_deg, double* dr) {
    double dt = (t1 - t2) / kDeg;
    double rr = r2;
    if (dt > 90.0) {
        dt -= 180.0;
        rr = -r2;
    } else if (dt < -90.0) {
        dt += 180.0;
        rr = -r2;
    }
    *dt_deg = std::fabs(dt);
    *dr = std::fabs(r1 - rr);
}
}  // namespace

TEST_GROUP(HoughOpenCv) {
    void setup() override {
        cv::setNumThreads(1);
    }
};

TEST(HoughOpenCv, StrongestLineAgreesWithCvHoughLinesOnDrawnLines) {
    struct Case {
        cv::Point a, b;
    };
    const Case cases[] = {{{10, 5}, {150, 100}}, {{80, 0}, {80, 119}},   {{0, 60}, {159, 60}},
                          {{159, 0}, {0, 119}},  {{20, 119}, {60, 0}},   {{5, 100}, {150, 90}}};
    for (const Case& c : cases) {
        cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
        cv::line(mask, c.a, c.b, cv::Scalar(1), 1, cv::LINE_8);
        std::vector<cv::Vec3f> lines;
        cv::HoughLines(mask, lines, 1.0, kHoughPi / 180.0, 20);
        CHECK(!lines.empty());
        CHECK_TRUE(g_hough.configure(image_hough_config(160, 120)));
        g_hough.vote_mask(ConstGrayView{mask.ptr<uint8_t>(0), 160, 120, 160});
        const HoughPeak mine = g_hough.strongest();
        double dt = 0.0;
        double dr = 0.0;
        line_difference(mine.theta_rad, mine.rho, lines[0][1], lines[0][0], &dt, &dr);
        CHECK(dt <= 1.0 + 1e-9);
        CHECK(dr <= 1.0 + 1e-9);
        CHECK(std::abs(mine.votes - static_cast<int>(lines[0][2])) <= 2);
    }
}

TEST(HoughOpenCv, PeakListAgreesWithCvHoughLinesOnTwoCrossingLines) {
    cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
    cv::line(mask, {10, 20}, {150, 60}, cv::Scalar(1));
    cv::line(mask, {40, 110}, {70, 5}, cv::Scalar(1));
    std::vector<cv::Vec3f> lines;
    cv::HoughLines(mask, lines, 1.0, kHoughPi / 180.0, 40);
    CHECK(lines.size() >= 2);
    CHECK_TRUE(g_hough.configure(image_hough_config(160, 120)));
    g_hough.vote_mask(ConstGrayView{mask.ptr<uint8_t>(0), 160, 120, 160});
    HoughPeak peaks[2];
    LONGS_EQUAL(2, g_hough.find_peaks(peaks, 2, 40, 5, 5));
    // Each of our two peaks matches one of OpenCV's strongest lines.
    for (const HoughPeak& p : peaks) {
        bool matched = false;
        for (const cv::Vec3f& l : lines) {
            double dt = 0.0;
            double dr = 0.0;
            line_difference(p.theta_rad, p.rho, l[1], l[0], &dt, &dr);
            matched = matched || (dt <= 1.0 + 1e-9 && dr <= 1.0 + 1e-9);
        }
        CHECK(matched);
    }
}

TEST(HoughOpenCv, PointSetVotesAgreeWithCvHoughLinesPointSet) {
    // Top-view style points (negative y allowed) through HoughLinesPointSet.
    std::vector<cv::Point2f> cv_points;
    HoughPoint points[300];
    int n = 0;
    for (int k = 0; k < 150; ++k) {
        const int x = 150 + k;
        const int y = -100 + (k * 7) / 10;  // a line of slope 0.7
        points[n++] = HoughPoint{static_cast<int16_t>(x), static_cast<int16_t>(y)};
        cv_points.emplace_back(static_cast<float>(x), static_cast<float>(y));
    }
    HoughConfig config;
    config.x_min = 96;
    config.x_max = 475;
    config.y_min = -292;
    config.y_max = 291;
    CHECK_TRUE(g_hough.configure(config));
    g_hough.vote(points, n);
    std::vector<cv::Vec3d> lines;
    cv::HoughLinesPointSet(cv_points, lines, 4, 20, -600.0, 600.0, 1.0, 0.0, kHoughPi, kHoughPi / 180.0);
    CHECK(!lines.empty());
    const HoughPeak mine = g_hough.strongest();
    double dt = 0.0;
    double dr = 0.0;
    line_difference(mine.theta_rad, mine.rho, lines[0][2], lines[0][1], &dt, &dr);
    CHECK(dt <= 1.0 + 1e-9);
    CHECK(dr <= 1.0 + 1e-9);
}
