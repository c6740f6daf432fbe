// The Hough transform (eqs. 3.21-3.22) on synthetic lines, its two views,
// peak extraction, and section 4.6's orthogonal-pair search.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "vision/classify.hpp"
#include "vision/hough.hpp"
#include "vision/topview.hpp"

using namespace app::vision;

namespace {

HoughAccumulator g_hough;
constexpr double kDeg = kHoughPi / 180.0;

// Integer points on the line x cos(t) + y sin(t) = rho, inside the box.
int line_points(double theta_deg, double rho, const HoughConfig& box, HoughPoint* out, int max, int stride = 1) {
    const double c = std::cos(theta_deg * kDeg);
    const double s = std::sin(theta_deg * kDeg);
    int n = 0;
    for (int k = -2000; k <= 2000 && n < max; k += stride) {
        // Foot of the normal plus k along the line.
        const double x = rho * c - k * s;
        const double y = rho * s + k * c;
        const long xi = std::lround(x);
        const long yi = std::lround(y);
        if (xi < box.x_min || xi > box.x_max || yi < box.y_min || yi > box.y_max) {
            continue;
        }
        out[n++] = HoughPoint{static_cast<int16_t>(xi), static_cast<int16_t>(yi)};
    }
    return n;
}

double angle_difference_deg(double a_rad, double b_deg) {
    double d = std::fmod(a_rad / kDeg - b_deg + 540.0, 360.0) - 180.0;
    return std::fabs(d);
}

}  // namespace

TEST_GROUP(Hough){};

TEST(Hough, FindsAVerticalImageLineAtThetaZero) {
    CHECK_TRUE(g_hough.configure(image_hough_config(160, 120)));
    HoughPoint points[120];
    for (int y = 0; y < 120; ++y) {
        points[y] = HoughPoint{40, static_cast<int16_t>(y)};
    }
    LONGS_EQUAL(120, g_hough.vote(points, 120));
    const HoughPeak p = g_hough.strongest();
    LONGS_EQUAL(120, p.votes);
    LONGS_EQUAL(0, p.theta_bin);
    LONGS_EQUAL(40, p.rho_bin);
}

TEST(Hough, FindsAHorizontalImageLineAtNinetyDegrees) {
    CHECK_TRUE(g_hough.configure(image_hough_config(160, 120)));
    HoughPoint points[160];
    for (int x = 0; x < 160; ++x) {
        points[x] = HoughPoint{static_cast<int16_t>(x), 25};
    }
    g_hough.vote(points, 160);
    const HoughPeak p = g_hough.strongest();
    LONGS_EQUAL(90, p.theta_bin);
    LONGS_EQUAL(25, p.rho_bin);
}

TEST(Hough, RecoversObliqueLinesWithinOneBin) {
    const double thetas[] = {17.0, 63.0, 101.0, 149.0, 178.0};
    const double rhos[] = {60.0, 90.0, 30.0, -40.0, -120.0};
    for (int k = 0; k < 5; ++k) {
        CHECK_TRUE(g_hough.configure(image_hough_config(160, 120)));
        static HoughPoint points[400];
        const int n = line_points(thetas[k], rhos[k], g_hough.config(), points, 400);
        CHECK(n > 40);
        g_hough.vote(points, n);
        const HoughPeak p = g_hough.strongest();
        CHECK(std::fabs(p.theta_rad / kDeg - thetas[k]) <= 1.0);
        CHECK(std::fabs(p.rho - rhos[k]) <= 1.0);
    }
}

TEST(Hough, CountsEveryPointOnceInEveryAngleRow) {
    CHECK_TRUE(g_hough.configure(topview_hough_config()));
    const HoughPoint points[3] = {{100, 0}, {300, -200}, {475, 291}};
    g_hough.vote(points, 3);
    for (int t = 0; t < g_hough.theta_bins(); ++t) {
        int total = 0;
        for (int r = g_hough.rho_min_bin(t); r <= g_hough.rho_max_bin(t); ++r) {
            total += g_hough.votes(t, r);
        }
        LONGS_EQUAL(3, total);
    }
}

// The strongest cell is the first in the votes' order (point by point,
// each point's angles in turn) to reach the largest count, however the
// points are split across vote() calls. The reference votes the points one
// at a time into a second accumulator and, after each, looks at every cell
// for the largest count: the first point that brings a cell to it decides,
// and of that point's cells (one per angle row) the lowest angle's.
HoughAccumulator g_reference;

TEST(Hough, TheStrongestCellIsTheFirstToReachTheLargestCountOnRandomPoints) {
    const HoughConfig config = image_hough_config(kFrameWidth, kFrameHeight);
    CHECK_TRUE(g_hough.configure(config));
    CHECK_TRUE(g_reference.configure(config));
    uint32_t state = 12345u;
    auto next = [&state](uint32_t n) {
        state = state * 1664525u + 1013904223u;
        return (state >> 8) % n;
    };
    constexpr int kMaxPoints = 90;
    HoughPoint points[kMaxPoints];
    for (int trial = 0; trial < 40; ++trial) {
        // A few lines' points among scattered ones: counts that tie often.
        const int count = 10 + static_cast<int>(next(kMaxPoints - 10));
        int n = 0;
        while (n < count) {
            if (next(3) == 0) {
                points[n++] = HoughPoint{static_cast<int16_t>(next(kFrameWidth)), static_cast<int16_t>(next(kFrameHeight))};
                continue;
            }
            n += line_points(static_cast<double>(next(180)), static_cast<double>(next(100)), config, points + n,
                             count - n, 3 + static_cast<int>(next(8)));
        }
        g_hough.clear();
        for (int first = 0; first < n;) {  // in calls of 1 to 16 points
            const int wanted = 1 + static_cast<int>(next(16));
            const int take = wanted < n - first ? wanted : n - first;
            g_hough.vote(points + first, take);
            first += take;
            // After every call the strongest holds the accumulator's largest
            // count (no point's votes left out of the tracking).
            int largest = 0;
            for (int t = 0; t < g_hough.theta_bins(); ++t) {
                for (int r = g_hough.rho_min_bin(t); r <= g_hough.rho_max_bin(t); ++r) {
                    largest = g_hough.votes(t, r) > largest ? g_hough.votes(t, r) : largest;
                }
            }
            LONGS_EQUAL(largest, g_hough.strongest().votes);
        }
        const HoughPeak got = g_hough.strongest();
        g_reference.clear();
        int want_theta = -1, want_rho = 0;
        for (int k = 0; k < n && want_theta < 0; ++k) {
            g_reference.vote(points + k, 1);
            for (int t = 0; t < g_reference.theta_bins() && want_theta < 0; ++t) {
                for (int r = g_reference.rho_min_bin(t); r <= g_reference.rho_max_bin(t); ++r) {
                    if (g_reference.votes(t, r) == got.votes) {
                        want_theta = t;
                        want_rho = r;
                        break;
                    }
                }
            }
        }
        // ... and the strongest is the first cell to have reached it.
        LONGS_EQUAL(want_theta, got.theta_bin);
        LONGS_EQUAL(want_rho, got.rho_bin);
    }
}

// A point on two lines of four points each brings both lines' cells to five
// votes at once: the lower angle's cell reached the count first.
TEST(Hough, OfTwoCellsOnePointBringsToTheLargestCountTheLowerAnglesIsTheStrongest) {
    CHECK_TRUE(g_hough.configure(image_hough_config(kFrameWidth, kFrameHeight)));
    const HoughPoint points[9] = {{40, 10}, {40, 30}, {40, 50}, {40, 70},  // x = 40: theta 0, rho 40
                                  {10, 60}, {70, 60}, {100, 60}, {130, 60},  // y = 60: theta 90 deg, rho 60
                                  {40, 60}};                                 // on both, voted last
    g_hough.vote(points, 9);
    const HoughPeak p = g_hough.strongest();
    LONGS_EQUAL(5, p.votes);
    LONGS_EQUAL(0, p.theta_bin);
    LONGS_EQUAL(40, p.rho_bin);
    LONGS_EQUAL(5, g_hough.votes(90, 60));
}

TEST(Hough, FullCircleViewShowsNegativeRhoHalfATurnLater) {
    CHECK_TRUE(g_hough.configure(topview_hough_config()));
    HoughPoint points[600];
    const int n = line_points(120.0, -50.0, g_hough.config(), points, 600);
    g_hough.vote(points, n);
    const HoughPeak half = g_hough.strongest();
    CHECK(half.rho_bin < 0);
    const HoughPeak full = to_full_circle(g_hough, half);
    LONGS_EQUAL(half.theta_bin + 180, full.theta_bin);
    LONGS_EQUAL(-half.rho_bin, full.rho_bin);
    LONGS_EQUAL(half.votes, g_hough.votes_full_circle(full.theta_bin, full.rho_bin));
    CHECK(angle_difference_deg(full.theta_rad, 300.0) <= 1.0);
}

TEST(Hough, ExtractsTheStrongestPeaksWithSuppression) {
    CHECK_TRUE(g_hough.configure(image_hough_config(160, 120)));
    static HoughPoint points[800];
    int n = line_points(30.0, 50.0, g_hough.config(), points, 400);
    n += line_points(120.0, -20.0, g_hough.config(), points + n, 60, 2);
    g_hough.vote(points, n);
    HoughPeak peaks[2];
    LONGS_EQUAL(2, g_hough.find_peaks(peaks, 2, 10, 3, 3));
    CHECK(peaks[0].votes >= peaks[1].votes);
    CHECK(std::fabs(peaks[0].theta_rad / kDeg - 30.0) <= 1.0);
    CHECK(std::fabs(peaks[1].theta_rad / kDeg - 120.0) <= 1.0);
    CHECK(std::fabs(peaks[1].rho + 20.0) <= 1.0);
}

TEST(Hough, PeakSuppressionWrapsFromPiBackToZero) {
    // A vertical line at x = 0 votes (0, 0) and (179, ~0) alike: one peak.
    CHECK_TRUE(g_hough.configure(image_hough_config(160, 120)));
    HoughPoint points[120];
    for (int y = 0; y < 120; ++y) {
        points[y] = HoughPoint{0, static_cast<int16_t>(y)};
    }
    g_hough.vote(points, 120);
    HoughPeak peaks[4];
    const int n = g_hough.find_peaks(peaks, 4, 100, 2, 2);
    LONGS_EQUAL(1, n);
}

TEST(Hough, RefusesAGeometryBeyondItsStaticCapacity) {
    HoughConfig fine = image_hough_config(640, 480);
    fine.theta_step_rad = 0.25 * kDeg;
    CHECK_FALSE(g_hough.configure(fine));
    CHECK_TRUE(g_hough.configure(image_hough_config(640, 480)));
}

TEST_GROUP(OrthogonalPair) {
    HoughPoint points[2000];
    int n = 0;
    void cross(double strong_deg, double strong_rho, double weak_deg, double weak_rho) {
        CHECK_TRUE(g_hough.configure(topview_hough_config()));
        n = line_points(strong_deg, strong_rho, g_hough.config(), points, 1000);
        n += line_points(weak_deg, weak_rho, g_hough.config(), points + n, 150, 2);
        g_hough.vote(points, n);
    }
};

TEST(OrthogonalPair, FindsTheStrongLineAndThePerpendicularOne) {
    cross(10.0, 300.0, 100.0, 50.0);
    const OrthogonalPair pair = find_orthogonal_pair(g_hough);
    CHECK_TRUE(pair.found);
    CHECK(angle_difference_deg(pair.strongest.theta_rad, 10.0) <= 1.0);
    CHECK(angle_difference_deg(pair.second.theta_rad, 100.0) <= 1.0);
    CHECK(std::fabs(pair.second.rho - 50.0) <= 1.0);
}

TEST(OrthogonalPair, CallsTheSecondLineGreenWhenItIsNinetyDegreesBelow) {
    cross(100.0, 60.0, 10.0, 300.0);  // second at theta_max - 90
    const OrthogonalPair pair = find_orthogonal_pair(g_hough);
    CHECK_TRUE(pair.second_in_minus_window);
    CHECK(angle_difference_deg(pair.green.theta_rad, 10.0) <= 1.0);
    CHECK(angle_difference_deg(pair.red.theta_rad, 100.0) <= 1.0);
}

TEST(OrthogonalPair, CallsTheStrongestGreenWhenTheSecondIsNinetyDegreesAbove) {
    cross(10.0, 300.0, 100.0, 60.0);
    const OrthogonalPair pair = find_orthogonal_pair(g_hough);
    CHECK_FALSE(pair.second_in_minus_window);
    CHECK(angle_difference_deg(pair.green.theta_rad, 10.0) <= 1.0);
    CHECK(angle_difference_deg(pair.red.theta_rad, 100.0) <= 1.0);
}

TEST(OrthogonalPair, WrapsItsWindowAroundZeroDegrees) {
    // Strongest at 272 degrees (rho >= 0 view): the plus window is 2 degrees
    // past 360, i.e. around 2 degrees.
    cross(272.0, 100.0, 2.0, 250.0);
    const OrthogonalPair pair = find_orthogonal_pair(g_hough);
    CHECK_TRUE(pair.found);
    CHECK(angle_difference_deg(pair.strongest.theta_rad, 272.0) <= 1.0);
    CHECK(angle_difference_deg(pair.second.theta_rad, 2.0) <= 1.0);
    CHECK_FALSE(pair.second_in_minus_window);
}

TEST(OrthogonalPair, IgnoresALineOutsideTheFiveDegreeWindows) {
    cross(10.0, 300.0, 110.0, 60.0);  // 100 degrees apart: outside +/- 5
    const OrthogonalPair pair = find_orthogonal_pair(g_hough, 5.0 * kDeg, 40);
    CHECK_FALSE(pair.found);
}

TEST(OrthogonalPair, ColourAssignmentNamesRedTheLineOfTheRedPoints) {
    cross(10.0, 300.0, 100.0, 60.0);
    static uint8_t classes[2000];
    const int strong_count = line_points(10.0, 300.0, g_hough.config(), points, 1000);
    for (int k = 0; k < n; ++k) {
        classes[k] = k < strong_count ? kClassRed : kClassGreen;  // the strong line is red
    }
    const OrthogonalPair thesis = find_orthogonal_pair(g_hough);
    CHECK(angle_difference_deg(thesis.green.theta_rad, 10.0) <= 1.0);  // the thesis' rule says green
    const OrthogonalPair coloured = assign_pair_by_colour(thesis, points, classes, n, 1.5);
    CHECK(angle_difference_deg(coloured.red.theta_rad, 10.0) <= 1.0);
    CHECK(angle_difference_deg(coloured.green.theta_rad, 100.0) <= 1.0);
}
