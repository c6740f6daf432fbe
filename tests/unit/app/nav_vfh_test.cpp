// The Vector Field Histogram (thesis section 5.3.2, eqs. 5.5-5.11) against
// hand-computed polar histograms, smoothing and steering.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "nav/angles.hpp"
#include "nav/vfh.hpp"
#include "nav_scenes.hpp"

using app::nav::HistogramGrid;
using app::nav::kSectors;
using app::nav::Steering;
using app::nav::SteerKind;
using app::nav::Valley;
using app::nav::Vfh;
using app::nav::VfhConfig;

namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double degrees) { return degrees * kPi / 180.0; }

// a = b d_max = 100 x 16 sqrt(2) x 0.1 = 226.27417 (d in cm, see vfh.hpp).
constexpr double kA = 226.274169979695;

HistogramGrid g_grid;
Vfh g_vfh;

// The robot at the centre of cell (50, 50).
constexpr double kRobot_m = 5.05;
void put(int i, int j, uint8_t c) { g_grid.set(50 + i, 50 + j, c); }

// A mask with sectors [first, last] (inclusive, counterclockwise, may wrap) blocked.
void block(bool* mask, int first, int last) {
    for (int k = first;; k = (k + 1) % kSectors) {
        mask[k] = true;
        if (k == last) {
            break;
        }
    }
}

}  // namespace

TEST_GROUP(NavVfh) {
    bool mask[kSectors];
    double h[kSectors];
    double smoothed[kSectors];
    void setup() override {
        g_grid.configure(app::nav::GridConfig{});
        g_grid.clear();
        g_grid.recenter(kRobot_m, kRobot_m);
        g_vfh.configure(VfhConfig{});
        for (int k = 0; k < kSectors; ++k) {
            mask[k] = false;
            h[k] = 0.0;
        }
    }
};

TEST(NavVfh, ChoosesAAndBSoTheFarthestWindowCellWeighsZero) {
    // Corner (16, 16): d = d_max, a - b d_max = 0; the neighbour (1, 0): a - 10.
    DOUBLES_EQUAL(0.0, g_vfh.table_weight(16, 16), 1e-9);
    DOUBLES_EQUAL(kA - 10.0, g_vfh.table_weight(1, 0), 1e-9);
    DOUBLES_EQUAL(0.0, g_vfh.table_weight(0, 0), 0.0);  // the robot's own cell
}

TEST(NavVfh, TabulatesTheSectorOfEveryWindowCell) {
    // Eq. 5.7: (1, 0) 0 deg -> 0; (0, 1) 90 deg -> 18 exactly; (-1, 0) -> 36;
    // (0, -1) -> 54; (10, 1) 5.71 deg -> 1; (10, -1) 354.29 deg -> 70.
    LONGS_EQUAL(0, g_vfh.table_sector(1, 0));
    LONGS_EQUAL(18, g_vfh.table_sector(0, 1));
    LONGS_EQUAL(36, g_vfh.table_sector(-1, 0));
    LONGS_EQUAL(54, g_vfh.table_sector(0, -1));
    LONGS_EQUAL(1, g_vfh.table_sector(10, 1));
    LONGS_EQUAL(70, g_vfh.table_sector(10, -1));
    LONGS_EQUAL(9, g_vfh.table_sector(1, 1));  // 45 deg
}

TEST(NavVfh, TabulatesEveryWindowCellFromItsOwnDistanceAndDirectionHoweverOftenConfigured) {
    // The window's distances and directions are worked out once for all
    // controllers: tables after configurations with other b and another
    // controller's in between are what eqs. 5.5-5.7 give each cell.
    static app::nav::Vfh other;
    app::nav::VfhConfig steep;
    steep.b_per_m = 2.5;
    other.configure(steep);
    for (int round = 0; round < 3; ++round) {
        app::nav::VfhConfig config;
        config.b_per_m = round == 1 ? 2.5 : 1.0;
        static app::nav::Vfh vfh;
        vfh.configure(config);
        const double a = config.b_per_m * app::nav::kWindowMaxDistance_m;
        for (int j = -app::nav::kHalfWindow; j <= app::nav::kHalfWindow; ++j) {
            for (int i = -app::nav::kHalfWindow; i <= app::nav::kHalfWindow; ++i) {
                if (i == 0 && j == 0) continue;
                const double d_m = 0.1 * std::hypot(static_cast<double>(i), static_cast<double>(j));
                DOUBLES_EQUAL(std::fmax(0.0, a - config.b_per_m * d_m), vfh.table_weight(i, j), 0.0);
                LONGS_EQUAL(app::nav::sector_of(std::atan2(static_cast<double>(j), static_cast<double>(i))),
                            vfh.table_sector(i, j));
            }
        }
    }
}

TEST(NavVfh, MapsASingleCellToOneSector) {
    // c = 10 at (5, 0): d = 50 cm, m = 100 x (226.27417 - 50) = 17627.417 in sector 0.
    put(5, 0, 10);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    const double* polar = g_vfh.polar_histogram();
    DOUBLES_EQUAL(17627.417, polar[0], 1e-3);
    for (int k = 1; k < kSectors; ++k) {
        DOUBLES_EQUAL(0.0, polar[k], 0.0);
    }
}

TEST(NavVfh, SmoothsASingleCellIntoATriangle) {
    // Eq. 5.9, l = 5: (6 - |j|) / 11 of 17627.417 at k = j.
    put(5, 0, 10);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    const double* s = g_vfh.smoothed_histogram();
    DOUBLES_EQUAL(9614.955, s[0], 1e-3);  // 6/11
    DOUBLES_EQUAL(8012.462, s[1], 1e-3);  // 5/11
    DOUBLES_EQUAL(8012.462, s[71], 1e-3);
    DOUBLES_EQUAL(1602.492, s[5], 1e-3);  // 1/11
    DOUBLES_EQUAL(1602.492, s[67], 1e-3);
    DOUBLES_EQUAL(0.0, s[6], 0.0);
    DOUBLES_EQUAL(0.0, s[66], 0.0);
}

TEST(NavVfh, MapsAWallAheadToHandComputedSectors) {
    // c = 50 at (10, -2..2): m = 2500 (a - d_cm).
    // (10, 0): d = 100 cm, 2500 x 126.27417 = 315685.42, sector 0;
    // (10, +-1): d = 100.49876 cm, 2500 x 125.77541 = 314438.53, sectors 1 / 70;
    // (10, +-2): d = 101.98039 cm, 2500 x 124.29378 = 310734.45, sectors 2 / 69.
    for (int j = -2; j <= 2; ++j) {
        put(10, j, 50);
    }
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    const double* polar = g_vfh.polar_histogram();
    DOUBLES_EQUAL(315685.42, polar[0], 0.01);
    DOUBLES_EQUAL(314438.53, polar[1], 0.01);
    DOUBLES_EQUAL(314438.53, polar[70], 0.01);
    DOUBLES_EQUAL(310734.45, polar[2], 0.01);
    DOUBLES_EQUAL(310734.45, polar[69], 0.01);
    DOUBLES_EQUAL(0.0, polar[3], 0.0);
    DOUBLES_EQUAL(0.0, polar[68], 0.0);
}

TEST(NavVfh, SumsCellsOfOneSector) {
    // Eq. 5.8: (5, 0) c = 10 and (8, 0) c = 2 are both in sector 0:
    // 17627.417 + 4 x (226.27417 - 80) = 17627.417 + 585.097 = 18212.514.
    put(5, 0, 10);
    put(8, 0, 2);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    DOUBLES_EQUAL(18212.514, g_vfh.polar_histogram()[0], 1e-3);
}

TEST(NavVfh, SmoothsCircularlyAcrossTheSeam) {
    // h_70 = 11, h_1 = 22: h^_0 = (4 x 11 + 5 x 22) / 11 = 14; h^_71 =
    // (5 x 11 + 4 x 22) / 11 = 13; h^_66 = 1 x 11 / 11 = 1.
    h[70] = 11.0;
    h[1] = 22.0;
    app::nav::smooth_polar_histogram(h, smoothed, 5);
    DOUBLES_EQUAL(14.0, smoothed[0], 1e-12);
    DOUBLES_EQUAL(13.0, smoothed[71], 1e-12);
    DOUBLES_EQUAL(1.0, smoothed[65], 1e-12);
    DOUBLES_EQUAL(0.0, smoothed[64], 0.0);
    DOUBLES_EQUAL(2.0, smoothed[6], 1e-12);  // 1 x 22 / 11
    DOUBLES_EQUAL(0.0, smoothed[7], 0.0);
}

TEST(NavVfh, SmoothingWithLZeroIsTheIdentity) {
    h[3] = 5.0;
    app::nav::smooth_polar_histogram(h, smoothed, 0);
    DOUBLES_EQUAL(5.0, smoothed[3], 0.0);
    DOUBLES_EQUAL(0.0, smoothed[2], 0.0);
}

TEST(NavVfh, FindsAValleyThatWrapsAroundSectorZero) {
    // Free: 68..71 and 0..3; blocked: 4..67.
    block(mask, 4, 67);
    Valley valleys[app::nav::kMaxValleys];
    LONGS_EQUAL(1, app::nav::find_valleys(mask, valleys, app::nav::kMaxValleys));
    LONGS_EQUAL(68, valleys[0].start);
    LONGS_EQUAL(8, valleys[0].width);
}

TEST(NavVfh, FindsEveryValleyInCounterclockwiseOrder) {
    // Blocked 0, 10..19, 40..69: valleys 1..9, 20..39, 70..71.
    block(mask, 0, 0);
    block(mask, 10, 19);
    block(mask, 40, 69);
    Valley valleys[app::nav::kMaxValleys];
    LONGS_EQUAL(3, app::nav::find_valleys(mask, valleys, app::nav::kMaxValleys));
    LONGS_EQUAL(1, valleys[0].start);
    LONGS_EQUAL(9, valleys[0].width);
    LONGS_EQUAL(20, valleys[1].start);
    LONGS_EQUAL(20, valleys[1].width);
    LONGS_EQUAL(70, valleys[2].start);
    LONGS_EQUAL(2, valleys[2].width);
}

TEST(NavVfh, SeesTheWholeCircleAsOneValleyWhenNothingIsBlocked) {
    Valley valleys[app::nav::kMaxValleys];
    LONGS_EQUAL(1, app::nav::find_valleys(mask, valleys, app::nav::kMaxValleys));
    LONGS_EQUAL(72, valleys[0].width);
    block(mask, 0, 71);
    LONGS_EQUAL(0, app::nav::find_valleys(mask, valleys, app::nav::kMaxValleys));
}

TEST(NavVfh, SteersAtTheTargetItselfWhenItsSectorIsFree) {
    block(mask, 10, 20);
    const Steering s = app::nav::select_steering(mask, deg(33.3), 0.0, 18);
    CHECK_TRUE(s.kind == SteerKind::target_free);
    DOUBLES_EQUAL(deg(33.3), s.theta_star_rad, 1e-12);
    LONGS_EQUAL(6, s.target_sector);
}

TEST(NavVfh, SteersHalfSmaxInFromTheNearBorderOfAWideValley) {
    // Blocked 0..9 (0-50 deg), target 40 deg (sector 8): the near border is
    // sector 10 (2 away; sector 71 is 9 away); k_f = 10 + 18, theta* = 50 + 45 = 95 deg.
    block(mask, 0, 9);
    const Steering s = app::nav::select_steering(mask, deg(40.0), deg(40.0), 18);
    CHECK_TRUE(s.kind == SteerKind::wide_valley);
    LONGS_EQUAL(10, s.near_sector);
    DOUBLES_EQUAL(deg(95.0), s.theta_star_rad, 1e-12);
}

TEST(NavVfh, SteersClockwiseOfAWideValleysNearBorderOnTheOtherSide) {
    // Blocked 0..9, target 5 deg (sector 1): the near border is 71 (2 away,
    // its edge at 360 deg); theta* = 360 - 45 = 315 deg.
    block(mask, 0, 9);
    const Steering s = app::nav::select_steering(mask, deg(5.0), deg(5.0), 18);
    CHECK_TRUE(s.kind == SteerKind::wide_valley);
    LONGS_EQUAL(71, s.near_sector);
    DOUBLES_EQUAL(deg(315.0), s.theta_star_rad, 1e-12);
}

TEST(NavVfh, SteersThroughTheMiddleOfANarrowValley) {
    // Free 20..29 only (100-150 deg), target 0: theta* = 125 deg.
    block(mask, 30, 19);
    const Steering s = app::nav::select_steering(mask, 0.0, 0.0, 18);
    CHECK_TRUE(s.kind == SteerKind::narrow_valley);
    DOUBLES_EQUAL(deg(125.0), s.theta_star_rad, 1e-12);
}

TEST(NavVfh, SteersThroughTheMiddleOfANarrowValleyAcrossTheSeam) {
    // Free 68..71, 0..3 (340-20 deg), target 180: the middle is 0 deg.
    block(mask, 4, 67);
    const Steering s = app::nav::select_steering(mask, deg(180.0), deg(180.0), 18);
    CHECK_TRUE(s.kind == SteerKind::narrow_valley);
    DOUBLES_EQUAL(0.0, app::nav::wrap_pi(s.theta_star_rad), 1e-12);
}

TEST(NavVfh, TreatsAValleyOfExactlySmaxSectorsAsWide) {
    // Free 20..37 (18 sectors), target 0 -> near border 20, theta* = 100 + 45 = 145 deg,
    // which is also the valley's middle: the two rules meet at S_max.
    block(mask, 38, 19);
    const Steering s = app::nav::select_steering(mask, 0.0, 0.0, 18);
    CHECK_TRUE(s.kind == SteerKind::wide_valley);
    DOUBLES_EQUAL(deg(145.0), s.theta_star_rad, 1e-12);
    bool narrower[kSectors];
    for (int k = 0; k < kSectors; ++k) {
        narrower[k] = mask[k];
    }
    narrower[37] = true;  // 17 sectors: narrow, middle (20 + 8.5) x 5 = 142.5 deg
    const Steering n = app::nav::select_steering(narrower, 0.0, 0.0, 18);
    CHECK_TRUE(n.kind == SteerKind::narrow_valley);
    DOUBLES_EQUAL(deg(142.5), n.theta_star_rad, 1e-12);
}

TEST(NavVfh, PicksTheValleyNearestTheTarget) {
    // Valleys 20..29 and 50..59; target 65 deg (sector 13, blocked): the
    // first's border 20 is 7 away, the second's nearest (59) 26 away; take
    // 20..29, narrow, middle 125 deg.
    block(mask, 30, 49);
    block(mask, 60, 19);
    const Steering s = app::nav::select_steering(mask, deg(65.0), 0.0, 18);
    LONGS_EQUAL(20, s.valley.start);
    DOUBLES_EQUAL(deg(125.0), s.theta_star_rad, 1e-12);
    // Target 250 deg (sector 50 is free): straight at it.
    const Steering t = app::nav::select_steering(mask, deg(252.0), 0.0, 18);
    CHECK_TRUE(t.kind == SteerKind::target_free);
}

TEST(NavVfh, BreaksATieBetweenTwoValleysTowardsTheHeading) {
    // Blocked 0..10, target 27.5 deg (sector 5): the one valley 11..71 has
    // both borders 6 sectors away; its two steering angles are 55 + 45 = 100
    // and 360 - 45 = 315 deg, and the heading picks between them.
    block(mask, 0, 10);
    const Steering left = app::nav::select_steering(mask, deg(27.5), deg(90.0), 18);
    DOUBLES_EQUAL(deg(100.0), left.theta_star_rad, 1e-12);  // 55 + 45
    const Steering right = app::nav::select_steering(mask, deg(27.5), deg(300.0), 18);
    DOUBLES_EQUAL(deg(315.0), right.theta_star_rad, 1e-12);  // 360 - 45
}

TEST(NavVfh, ReportsBlockedWhenNoSectorIsFree) {
    block(mask, 0, 71);
    const Steering s = app::nav::select_steering(mask, deg(10.0), 0.0, 18);
    CHECK_TRUE(s.kind == SteerKind::blocked);
}

TEST(NavVfh, BlocksASectorAtTheThresholdAndFreesItBelow) {
    // One c = 50 cell at (5, 0): h^_0 = 6/11 x 2500 x 176.27417 = 240,373.9;
    // h^_4 = 2/11 x 440,685.4 = 80,124.6 >= 70,000; h^_5 = 40,062.3 < 70,000.
    put(5, 0, 50);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    const bool* b = g_vfh.blocked_sectors();
    CHECK_TRUE(b[0] && b[4] && b[68]);
    CHECK_FALSE(b[5]);
    CHECK_FALSE(b[67]);
}

TEST(NavVfh, AvoidsAWallAcrossTheTargetDirection) {
    // A wall of c = 50 one metre east, (10, -6..6), target east. Its 13 cells
    // fall in sectors 0..6 and 65..70 (eq. 5.7: (10, 6) is 30.96 deg -> 6,
    // (10, -6) 329.04 deg -> 65, (10, -1) 354.29 deg -> 70; 71 holds none,
    // so the histogram leans one sector clockwise); after eq. 5.9 the density is 75,859 at
    // sectors 10 and 61 (>= 70,000, blocked) and 24,922 at 11 and 60 (free).
    // The valley 11..60: border 11 is 11 sectors from k_targ = 0, border 60
    // is 12, so k_n = 11 and theta* = 55 + 45 = 100 deg (wide).
    for (int j = -6; j <= 6; ++j) {
        put(10, j, 50);
    }
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    const bool* b = g_vfh.blocked_sectors();
    CHECK_TRUE(b[10] && b[61] && b[0]);
    CHECK_FALSE(b[11] || b[60]);
    DOUBLES_EQUAL(75859.0, g_vfh.smoothed_histogram()[10], 1.0);
    CHECK_TRUE(s.kind == SteerKind::wide_valley);
    LONGS_EQUAL(11, s.near_sector);
    LONGS_EQUAL(11, s.valley.start);
    LONGS_EQUAL(50, s.valley.width);
    DOUBLES_EQUAL(deg(100.0), s.theta_star_rad, 1e-12);
}

TEST(NavVfh, EnlargesACellByTheRobotsWidthWhenTheOptionIsOn) {
    // (10, 0): d = 1 m, gamma = asin(0.31) = 18.06 deg: sectors 68..71, 0..3,
    // each m = 100 x 126.27417 = 12627.417.
    put(10, 0, 10);
    VfhConfig config;
    config.enlarge = true;
    g_vfh.configure(config);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    const double* polar = g_vfh.polar_histogram();
    for (int k = 68; k < 76; ++k) {
        DOUBLES_EQUAL(12627.417, polar[k % kSectors], 1e-3);
    }
    DOUBLES_EQUAL(0.0, polar[4], 0.0);
    DOUBLES_EQUAL(0.0, polar[67], 0.0);
}

TEST(NavVfh, KeepsACellInOneSectorWhenEnlargementIsOff) {
    put(10, 0, 10);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    DOUBLES_EQUAL(12627.417, g_vfh.polar_histogram()[0], 1e-3);
    DOUBLES_EQUAL(0.0, g_vfh.polar_histogram()[1], 0.0);
    DOUBLES_EQUAL(0.0, g_vfh.polar_histogram()[71], 0.0);
}

TEST(NavVfh, KeepsABlockedSectorBlockedBetweenTheTwoThresholdsWithHysteresis) {
    // c = 50 at (5, 0): h^_0 = 240,374 (blocked). Then c = 25: h^_0 =
    // 6/11 x 625 x 176.27417 = 60,093.5, between 0.6 x 70,000 = 42,000 and 70,000.
    VfhConfig config;
    config.hysteresis = true;
    g_vfh.configure(config);
    put(5, 0, 50);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    CHECK_TRUE(g_vfh.blocked_sectors()[0]);
    put(5, 0, 25);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    DOUBLES_EQUAL(60093.47, g_vfh.smoothed_histogram()[0], 0.01);
    CHECK_TRUE(g_vfh.blocked_sectors()[0]);
    // c = 15: 21,633.6 < 42,000: free again.
    put(5, 0, 15);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    CHECK_FALSE(g_vfh.blocked_sectors()[0]);
}

TEST(NavVfh, FreesTheSectorBetweenTheThresholdsWithoutHysteresis) {
    put(5, 0, 50);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    CHECK_TRUE(g_vfh.blocked_sectors()[0]);
    put(5, 0, 25);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    CHECK_FALSE(g_vfh.blocked_sectors()[0]);
}

TEST(NavVfh, FreesABetweenSectorThatWasNeverBlockedWithHysteresis) {
    VfhConfig config;
    config.hysteresis = true;
    g_vfh.configure(config);
    put(5, 0, 25);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    CHECK_FALSE(g_vfh.blocked_sectors()[0]);
}

TEST(NavVfh, CountsEveryWindowCellWithoutADistanceLimit) {
    put(15, 0, 10);  // 1.5 m ahead
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    CHECK(g_vfh.polar_histogram()[0] > 0.0);
}

TEST(NavVfh, IgnoresCellsBeyondTheDistanceLimit) {
    put(15, 0, 10);  // 1.5 m ahead: beyond a 1.0 m limit
    put(5, 18, 10);  // (0.5, 1.8) m: 1.87 m away, beyond it too
    put(0, 8, 10);   // 0.8 m along 90 degrees: within it
    g_vfh.set_distance_limit(1.0);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    DOUBLES_EQUAL(0.0, g_vfh.polar_histogram()[0], 0.0);
    // m = 100 x (226.27417 - 80) for the near cell, alone in sector 18 (90 degrees).
    DOUBLES_EQUAL(100.0 * (226.27417 - 80.0), g_vfh.polar_histogram()[18], 1e-3);
    g_vfh.set_distance_limit(-1.0);  // back to the thesis' whole window
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(180.0));
    CHECK(g_vfh.polar_histogram()[0] > 0.0);
}

// ---- VFH+ masked polar histogram (issue 8 item 2) ----
// The robot heading east (0) turning on circles of 1 m: their centres are
// 1 m to its left and right, and a cell bars a turn within 1 m + 0.26 m +
// 0.05 m of a centre.

TEST(NavVfh, MasksTheHeadingsLeftOfACellThatBarsTheLeftTurn) {
    VfhConfig config;
    config.mask = true;
    g_vfh.configure(config);
    put(5, 5, 10);  // (0.5, 0.5) m: 0.71 m from the left centre, 1.58 m from the right; below the threshold
    g_vfh.set_turn_radius(1.0);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_FALSE(g_vfh.blocked_sectors()[9]);
    CHECK_TRUE(g_vfh.steering_sectors()[9]);    // 45-50 deg: left of the cell's 45 deg
    CHECK_FALSE(g_vfh.steering_sectors()[8]);   // 40-45 deg: reachable
    CHECK_FALSE(g_vfh.steering_sectors()[63]);  // 315-320 deg: the right turn is free
}

TEST(NavVfh, MasksTheHeadingsRightOfACellThatBarsTheRightTurn) {
    VfhConfig config;
    config.mask = true;
    g_vfh.configure(config);
    put(5, -5, 10);  // (0.5, -0.5) m: the mirror image
    g_vfh.set_turn_radius(1.0);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_TRUE(g_vfh.steering_sectors()[62]);   // 310-315 deg: right of the cell's 315 deg
    CHECK_FALSE(g_vfh.steering_sectors()[63]);  // 315-320 deg
    CHECK_FALSE(g_vfh.steering_sectors()[9]);
}

TEST(NavVfh, MasksNothingAtRestForACellOutsideTheRobotsOwnRadius) {
    VfhConfig config;
    config.mask = true;
    g_vfh.configure(config);
    put(5, 5, 10);
    g_vfh.set_turn_radius(0.0);  // a synchro drive at rest turns on the spot
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    for (int k = 0; k < kSectors; ++k) {
        CHECK_FALSE(g_vfh.steering_sectors()[k]);
    }
}

TEST(NavVfh, IgnoresCellsBelowTheMaskCertainty) {
    VfhConfig config;
    config.mask = true;
    config.mask_certainty = 11;
    g_vfh.configure(config);
    put(5, 5, 10);
    g_vfh.set_turn_radius(1.0);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_FALSE(g_vfh.steering_sectors()[9]);
}

TEST(NavVfh, MasksNothingWhenTheOptionIsOff) {
    put(5, 5, 10);
    g_vfh.set_turn_radius(1.0);
    g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_FALSE(g_vfh.steering_sectors()[9]);
}

TEST(NavVfh, SteersWithinTheReachableHeadingsWhenMasked) {
    // The target at 90 deg is free in the histogram but out of reach past
    // the cell at 45 deg: the wide valley's right end, 45 deg, less S_max / 2.
    VfhConfig config;
    config.mask = true;
    g_vfh.configure(config);
    put(5, 5, 10);
    g_vfh.set_turn_radius(1.0);
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(90.0));
    CHECK_TRUE(s.kind == SteerKind::wide_valley);
    DOUBLES_EQUAL(deg(0.0), app::nav::wrap_pi(s.theta_star_rad), 1e-12);
}

// ---- VFH+ direction cost (issue 8 item 3) ----

namespace {
const app::nav::DirectionCost kCost{5.0, 2.0, 2.0};
}

TEST(NavVfh, CostTakesTheTargetWhenItsSectorIsFree) {
    block(mask, 10, 20);
    const Steering s = app::nav::select_steering_by_cost(mask, deg(33.3), 0.0, -1.0, 18, kCost);
    CHECK_TRUE(s.kind == SteerKind::target_free);
    DOUBLES_EQUAL(deg(33.3), s.theta_star_rad, 1e-12);
}

TEST(NavVfh, CostWeighsTheHeadingAgainstTheTarget) {
    // Blocked 0-50 deg, target 40 deg. The nearest valley border says 95
    // deg; with the heading at 300 deg the other side, 315 deg, costs
    // 5 x 85 + 2 x 15 = 455 deg against 5 x 55 + 2 x 155 = 585.
    block(mask, 0, 9);
    DOUBLES_EQUAL(deg(95.0), app::nav::select_steering(mask, deg(40.0), deg(300.0), 18).theta_star_rad, 1e-12);
    const Steering s = app::nav::select_steering_by_cost(mask, deg(40.0), deg(300.0), -1.0, 18, kCost);
    CHECK_TRUE(s.kind == SteerKind::wide_valley);
    DOUBLES_EQUAL(deg(315.0), s.theta_star_rad, 1e-12);
}

TEST(NavVfh, CostKeepsThePreviousChoiceBetweenTwoEqualWays) {
    // An obstacle dead ahead (340-20 deg blocked), target and heading 0:
    // 65 and 295 deg cost the same but for the previous choice.
    block(mask, 68, 3);
    DOUBLES_EQUAL(deg(295.0), app::nav::select_steering_by_cost(mask, 0.0, 0.0, deg(295.0), 18, kCost).theta_star_rad,
                  1e-12);
    DOUBLES_EQUAL(deg(65.0), app::nav::select_steering_by_cost(mask, 0.0, 0.0, deg(65.0), 18, kCost).theta_star_rad,
                  1e-12);
}

TEST(NavVfh, CostSteersThroughTheMiddleOfANarrowValley) {
    block(mask, 30, 19);  // free 100-150 deg only
    const Steering s = app::nav::select_steering_by_cost(mask, 0.0, 0.0, -1.0, 18, kCost);
    CHECK_TRUE(s.kind == SteerKind::narrow_valley);
    DOUBLES_EQUAL(deg(125.0), s.theta_star_rad, 1e-12);
}

TEST(NavVfh, CostReportsBlockedWhenNoSectorIsFree) {
    block(mask, 0, 71);
    CHECK_TRUE(app::nav::select_steering_by_cost(mask, 0.0, 0.0, -1.0, 18, kCost).kind == SteerKind::blocked);
}

TEST(NavVfh, RemembersItsChoiceForTheNextCycleWithTheCostRule) {
    // A capped cell 0.5 m dead ahead blocks 340-25 deg; the wide valley's
    // candidates are 70 and 295 deg. Heading 0: 295 costs 5 x 65 + 2 x 65 =
    // 455 against 490. Then heading 10 deg: alone, 70 would cost 470 against
    // 475, but the previous choice adds 2 x 135 deg to it: 295 stays.
    VfhConfig config;
    config.cost_selection = true;
    g_vfh.configure(config);
    put(5, 0, 50);
    DOUBLES_EQUAL(deg(295.0), g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0).theta_star_rad, 1e-12);
    DOUBLES_EQUAL(deg(295.0), g_vfh.update(g_grid, kRobot_m, kRobot_m, deg(10.0), 0.0).theta_star_rad, 1e-12);
    g_vfh.reset();  // no previous choice
    DOUBLES_EQUAL(deg(70.0), g_vfh.update(g_grid, kRobot_m, kRobot_m, deg(10.0), 0.0).theta_star_rad, 1e-12);
}


// ---- VFH* look-ahead (VfhConfig::lookahead) ----

namespace {

// Certainty of the look-ahead scenes' cells: the best method's sonar cap.
constexpr uint8_t kSeen = 15;

VfhConfig lookahead_config() {
    VfhConfig config;
    config.cost_selection = true;
    config.lookahead = true;
    return config;
}

double degrees_of(const Steering& s) { return s.theta_star_rad * 180.0 / kPi; }

}  // namespace

TEST(NavVfh, TheDirectionCostAloneTakesTheGapNearerTheTarget) {
    VfhConfig config = lookahead_config();
    config.lookahead = false;
    g_vfh.configure(config);
    scenes::two_gaps_one_a_dead_end(g_grid, 50, 50, kSeen);
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_TRUE_TEXT(degrees_of(s) > 5.0 && degrees_of(s) < 50.0, "gap A");
    LONGS_EQUAL(0, g_vfh.lookahead_nodes());
}

TEST(NavVfh, LookaheadTakesTheGapThatLeadsOnOverTheDeadEndNearerTheTarget) {
    g_vfh.configure(lookahead_config());
    scenes::two_gaps_one_a_dead_end(g_grid, 50, 50, kSeen);
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_TRUE(g_vfh.lookahead_found());
    CHECK_TRUE_TEXT(degrees_of(s) > 270.0 && degrees_of(s) < 335.0, "to the right, towards gap B");
}

TEST(NavVfh, LookaheadOfDepthOneIsTheDirectionCostAlone) {
    // Every candidate's first step is clear here, so one level of look-ahead
    // picks what the cost rule picks.
    VfhConfig config = lookahead_config();
    config.lookahead_depth = 1;
    g_vfh.configure(config);
    scenes::two_gaps_one_a_dead_end(g_grid, 50, 50, kSeen);
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    config.lookahead = false;
    Vfh plain_vfh;
    plain_vfh.configure(config);
    const Steering plain = plain_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_TRUE(g_vfh.lookahead_found());
    DOUBLES_EQUAL(plain.theta_star_rad, s.theta_star_rad, 1e-12);
}

TEST(NavVfh, LookaheadForgetsItsGoalWhenConfigured) {
    g_vfh.configure(lookahead_config());
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    g_vfh.configure(lookahead_config());
    (void)g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    LONGS_EQUAL(0, g_vfh.lookahead_nodes());  // not run without a goal
}

TEST(NavVfh, LookaheadCostsAMirroredSceneTheSame) {
    // A short wall 1 m ahead, just left of the robot's row (off the row, so
    // that its mirror image falls in the mirrored sectors), then its mirror
    // image: the same branch mirrored, at the same cost (left and right are
    // searched alike).
    g_vfh.configure(lookahead_config());
    for (int j = 1; j <= 3; ++j) {
        put(10, j, 50);
    }
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    const Steering left_wall = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    const double cost = g_vfh.lookahead_cost();
    g_grid.clear();
    for (int j = 1; j <= 3; ++j) {
        put(10, -j, 50);
    }
    g_vfh.reset();
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    const Steering right_wall = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_TRUE(g_vfh.lookahead_found());
    CHECK_TRUE(cost > 0.0);
    DOUBLES_EQUAL(cost, g_vfh.lookahead_cost(), 1e-9);
    DOUBLES_EQUAL(360.0 - degrees_of(left_wall), degrees_of(right_wall), 1e-9);
}

TEST(NavVfh, LookaheadSteersAtTheTargetWhenTheWayIsOpen) {
    g_vfh.configure(lookahead_config());
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m + 3.0, kRobot_m + 3.0, kRobot_m + 3.0);
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, deg(45.0));
    CHECK_TRUE(g_vfh.lookahead_found());
    CHECK_TRUE(s.kind == SteerKind::target_free);
    DOUBLES_EQUAL(45.0, degrees_of(s), 1e-9);
    LONGS_EQUAL(3, g_vfh.lookahead_nodes());  // one node a level: nothing else to choose
}

TEST(NavVfh, LookaheadKeepsThePlainChoiceWhenEveryBranchIsADeadEnd) {
    // A closed ring 1.3-1.4 m round the robot (cells of certainty 5): too
    // faint at that range to block a sector here, but every node 0.5 m and
    // more on meets it within a step.
    VfhConfig config = lookahead_config();
    g_vfh.configure(config);
    for (int i = -14; i <= 14; ++i) {
        for (int j = -14; j <= 14; ++j) {
            const double r = std::sqrt(static_cast<double>(i * i + j * j));
            if (r >= 13.0 && r <= 14.0) {
                put(i, j, 5);
            }
        }
    }
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    VfhConfig plain_config = config;
    plain_config.lookahead = false;
    Vfh plain_vfh;
    plain_vfh.configure(plain_config);
    const Steering plain = plain_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    CHECK_TRUE(plain.kind != SteerKind::blocked);
    CHECK_FALSE(g_vfh.lookahead_found());
    CHECK_TRUE(g_vfh.lookahead_nodes() > 0);
    DOUBLES_EQUAL(plain.theta_star_rad, s.theta_star_rad, 1e-12);
}

TEST(NavVfh, LookaheadCreatesNoMoreNodesThanItsBudget) {
    // The two gaps take 8 nodes unbounded; a budget of 5 stops there and
    // still steers.
    VfhConfig config = lookahead_config();
    scenes::two_gaps_one_a_dead_end(g_grid, 50, 50, kSeen);
    g_vfh.configure(config);
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    (void)g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    LONGS_EQUAL(8, g_vfh.lookahead_nodes());
    config.lookahead_max_nodes = 5;
    g_vfh.configure(config);
    g_vfh.set_lookahead_goal(kRobot_m + 3.0, kRobot_m, kRobot_m + 3.0, kRobot_m);
    const Steering s = g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
    LONGS_EQUAL(5, g_vfh.lookahead_nodes());
    CHECK_TRUE(s.kind != SteerKind::blocked);
}

TEST(NavVfh, AReconfigurationBuildsTheTablesOfItsOwnConfigurationWhateverCameBefore) {
    // configure() skips the window's tables when what they are built from
    // is unchanged: each of these, in turn on one Vfh, must give a freshly
    // configured one's weights and (with the enlargement) histogram.
    put(6, 2, 7);
    put(-3, 8, 4);
    put(2, -5, 9);
    put(-9, -9, 3);
    VfhConfig configs[5];
    for (VfhConfig& config : configs) {
        config.enlarge = true;  // the robot's radius and margin count
    }
    configs[1].safety_margin_m += 0.2;
    configs[2].b_per_m *= 2.0;
    configs[3].enlarge = !configs[3].enlarge;
    configs[4].robot_radius_m += 0.1;
    static Vfh fresh;
    for (int round = 0; round < 2; ++round) {
        for (const VfhConfig& config : configs) {
            g_vfh.configure(config);
            // The reference first built from something else in every one of
            // the four, so that it builds its tables for `config` whatever
            // the skip compares.
            VfhConfig other = config;
            other.b_per_m = 1.5 * config.b_per_m + 1.0;
            other.robot_radius_m += 0.33;
            other.safety_margin_m += 0.17;
            other.enlarge = !config.enlarge;
            fresh.configure(other);
            fresh.configure(config);
            (void)g_vfh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
            (void)fresh.update(g_grid, kRobot_m, kRobot_m, 0.0, 0.0);
            for (int j = -8; j <= 8; ++j) {
                for (int i = -8; i <= 8; ++i) {
                    DOUBLES_EQUAL(fresh.table_weight(i, j), g_vfh.table_weight(i, j), 0.0);
                }
            }
            for (int k = 0; k < kSectors; ++k) {
                DOUBLES_EQUAL(fresh.polar_histogram()[k], g_vfh.polar_histogram()[k], 0.0);
            }
        }
    }
}
