// The scrolling histogram grids and their updates (thesis sections 5.3.1
// and 5.3.3), cell by cell.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "blue_counts.hpp"
#include "nav/histogram_grid.hpp"

using app::nav::FloorPoint;
using app::nav::HistogramGrid;
using app::nav::SonarGridConfig;
using app::nav::SonarSample;
using app::nav::VisionGridConfig;
using app::nav::VisionGridUpdater;

namespace {

HistogramGrid g_grid;
VisionGridUpdater g_vision;

// A reading from (1.05, 1.05) along +x: its echo at 1.05 + r.
SonarSample east_reading(double range_m) { return SonarSample{range_m, 1.05, 1.05, 0.0, true}; }

// The run tests' random numbers: a linear congruential generator.
struct Lcg {
    uint32_t state;
    int below(int n) {
        state = state * 1664525u + 1013904223u;
        return static_cast<int>((state >> 8) % static_cast<uint32_t>(n));
    }
};

// The window at (-54, -54)..(73, 73) filled with certainties 0..7.
void fill_window(HistogramGrid* grid, Lcg* random) {
    for (int iy = -54; iy < 74; ++iy) {
        for (int ix = -54; ix < 74; ++ix) {
            grid->set(ix, iy, static_cast<uint8_t>(random->below(8)));
        }
    }
}

// Every cell of the window and a margin round it alike.
void check_same_cells(const HistogramGrid& expected, const HistogramGrid& grid) {
    for (int iy = -60; iy < 80; ++iy) {
        for (int ix = -60; ix < 80; ++ix) {
            LONGS_EQUAL(expected.at(ix, iy), grid.at(ix, iy));
        }
    }
}

}  // namespace

TEST_GROUP(NavGrid) {
    SonarGridConfig sonar;
    void setup() override {
        g_grid.configure(app::nav::GridConfig{});
        g_grid.clear();
        g_grid.recenter(1.05, 1.05);  // robot cell (10, 10)
    }
};

TEST(NavGrid, IndexesTenCentimetreCellsByFloor) {
    LONGS_EQUAL(20, app::nav::cell_index(2.05));
    LONGS_EQUAL(-1, app::nav::cell_index(-0.05));
    LONGS_EQUAL(-11, app::nav::cell_index(-1.05));
    DOUBLES_EQUAL(2.05, app::nav::cell_centre_m(20), 1e-12);
}

TEST(NavGrid, IncrementsTheOneCellOnTheAcousticAxisAtTheMeasuredRange) {
    // Echo at (1.05 + 1.0, 1.05) = (2.05, 1.05): cell (20, 10).
    const SonarSample reading = east_reading(1.0);
    LONGS_EQUAL(1, app::nav::add_sonar_readings(g_grid, sonar, &reading, 1));
    LONGS_EQUAL(1, g_grid.at(20, 10));
    LONGS_EQUAL(0, g_grid.at(19, 10));
    LONGS_EQUAL(0, g_grid.at(21, 10));
    LONGS_EQUAL(0, g_grid.at(20, 11));
}

TEST(NavGrid, FollowsTheAxisDirectionOfARotatedSensor) {
    // From (1.05, 1.05) at 90 deg, 0.5 m: (1.05, 1.55), cell (10, 15); at
    // 225 deg, 0.5 m: (0.6964, 0.6964), cell (6, 6).
    const SonarSample readings[] = {{0.5, 1.05, 1.05, M_PI / 2, true}, {0.5, 1.05, 1.05, 1.25 * M_PI, true}};
    LONGS_EQUAL(2, app::nav::add_sonar_readings(g_grid, sonar, readings, 2));
    LONGS_EQUAL(1, g_grid.at(10, 15));
    LONGS_EQUAL(1, g_grid.at(6, 6));
}

TEST(NavGrid, IgnoresSonarReadingsOutsideTwentyCentimetresToFourMetres) {
    const SonarSample readings[] = {east_reading(0.15), east_reading(4.2), {1.0, 1.05, 1.05, 0.0, false}};
    LONGS_EQUAL(0, app::nav::add_sonar_readings(g_grid, sonar, readings, 3));
    LONGS_EQUAL(0, g_grid.at(12, 10));
    LONGS_EQUAL(0, g_grid.at(52, 10));
    LONGS_EQUAL(0, g_grid.at(20, 10));
}

TEST(NavGrid, AcceptsTheBandsEdges) {
    // 0.2 m: (1.25, 1.05) -> cell 12; 4.0 m: (5.05, 1.05) -> cell 50.
    const SonarSample readings[] = {east_reading(0.2), east_reading(4.0)};
    LONGS_EQUAL(2, app::nav::add_sonar_readings(g_grid, sonar, readings, 2));
    LONGS_EQUAL(1, g_grid.at(12, 10));
    LONGS_EQUAL(1, g_grid.at(50, 10));
}

TEST(NavGrid, CapsCertaintyAtFifty) {
    const SonarSample reading = east_reading(1.0);
    for (int i = 0; i < 49; ++i) {
        app::nav::add_sonar_readings(g_grid, sonar, &reading, 1);
    }
    LONGS_EQUAL(49, g_grid.at(20, 10));
    app::nav::add_sonar_readings(g_grid, sonar, &reading, 1);
    LONGS_EQUAL(50, g_grid.at(20, 10));
    for (int i = 0; i < 20; ++i) {
        app::nav::add_sonar_readings(g_grid, sonar, &reading, 1);
    }
    LONGS_EQUAL(50, g_grid.at(20, 10));
}

TEST(NavGrid, KeepsObstaclesInPlaceInWorldCoordinatesAsItScrolls) {
    g_grid.set(20, 12, 7);
    g_grid.set(-30, -40, 9);  // inside the first window (origin (-54, -54))
    // Drive 5 m east and 3 m south-west in 1 cm steps: hundreds of recentres.
    for (int i = 0; i < 500; ++i) {
        g_grid.recenter(1.05 + 0.01 * i, 1.05);
    }
    LONGS_EQUAL(7, g_grid.at(20, 12));
    LONGS_EQUAL(0, g_grid.at(21, 12));
    LONGS_EQUAL(60 - 64, g_grid.origin_ix());  // robot cell 60
    CHECK_FALSE(g_grid.contains(-30, -40));
    for (int i = 0; i < 300; ++i) {
        g_grid.recenter(6.04 - 0.01 * i, 1.05 - 0.01 * i);
    }
    LONGS_EQUAL(7, g_grid.at(20, 12));
}

TEST(NavGrid, ClearsCellsThatLeaveSoTheirStorageStartsEmptyWhenReused) {
    g_grid.set(20, 12, 7);
    // Robot to cell 90: origin 26 > 20, so column 20 left and its storage now
    // holds world column 148 (= 20 + 128), which must read 0.
    g_grid.recenter(9.05, 1.05);
    CHECK_FALSE(g_grid.contains(20, 12));
    LONGS_EQUAL(0, g_grid.at(148, 12));
    g_grid.recenter(1.05, 1.05);  // back: column 20 enters again, empty
    LONGS_EQUAL(0, g_grid.at(20, 12));
}

TEST(NavGrid, ClearsEverythingAfterAJumpLongerThanTheGrid) {
    g_grid.set(20, 12, 7);
    g_grid.recenter(101.05, 1.05);
    g_grid.recenter(1.05, 1.05);
    LONGS_EQUAL(0, g_grid.at(20, 12));
}

TEST(NavGrid, WorksAtNegativeCoordinates) {
    g_grid.recenter(-3.05, -2.05);
    const SonarSample reading{1.0, -3.05, -2.05, M_PI, true};  // echo (-4.05, -2.05)
    LONGS_EQUAL(1, app::nav::add_sonar_readings(g_grid, sonar, &reading, 1));
    LONGS_EQUAL(1, g_grid.at(-41, -21));
}

TEST(NavGrid, ClearsAlongTheBeamBeforeTheEchoWhenTheOptionIsOn) {
    for (int ix = 9; ix <= 22; ++ix) {
        g_grid.set(ix, 10, 3);
    }
    sonar.clear_along_beam = true;
    const SonarSample reading = east_reading(1.0);  // sensor cell 10, echo cell 20
    app::nav::add_sonar_readings(g_grid, sonar, &reading, 1);
    for (int ix = 10; ix <= 19; ++ix) {
        LONGS_EQUAL(2, g_grid.at(ix, 10));
    }
    LONGS_EQUAL(3, g_grid.at(9, 10));   // behind the sensor
    LONGS_EQUAL(4, g_grid.at(20, 10));  // the echo
    LONGS_EQUAL(3, g_grid.at(21, 10));  // beyond it
}

TEST(NavGrid, LeavesTheBeamAloneWhenTheOptionIsOff) {
    for (int ix = 10; ix <= 19; ++ix) {
        g_grid.set(ix, 10, 3);
    }
    const SonarSample reading = east_reading(1.0);
    app::nav::add_sonar_readings(g_grid, sonar, &reading, 1);
    for (int ix = 10; ix <= 19; ++ix) {
        LONGS_EQUAL(3, g_grid.at(ix, 10));
    }
}

TEST(NavGrid, ClearsTheCellsADiagonalBeamCrosses) {
    // From (1.05, 1.05) at 45 deg, 0.5 m: echo (1.4036, 1.4036), cell (14, 14).
    // The ray passes through the cell corners, so it crosses the diagonal
    // cells (10,10) .. (13,13) (and one neighbour at each corner, whichever
    // way the rounding of cos/sin 45 deg breaks the tie) before the echo.
    for (int i = 10; i <= 14; ++i) {
        g_grid.set(i, i, 5);
    }
    sonar.clear_along_beam = true;
    const SonarSample reading{0.5, 1.05, 1.05, M_PI / 4, true};
    app::nav::add_sonar_readings(g_grid, sonar, &reading, 1);
    for (int i = 10; i <= 13; ++i) {
        CHECK(g_grid.at(i, i) == 4);
    }
    LONGS_EQUAL(6, g_grid.at(14, 14));
}

TEST(NavGrid, IncrementsAVisionCellOnlyWithMoreThanFivePoints) {
    FloorPoint points[11];
    for (int i = 0; i < 6; ++i) {
        points[i] = FloorPoint{1.51 + 0.01 * i, 1.21};  // cell (15, 12): six points
    }
    for (int i = 6; i < 11; ++i) {
        points[i] = FloorPoint{1.71 + 0.01 * (i - 6), 1.21};  // cell (17, 12): five points
    }
    const VisionGridConfig vision;
    LONGS_EQUAL(1, nav_test::add_frame_counted(g_vision, g_grid, vision, 1.05, 1.05, points, 11));
    LONGS_EQUAL(1, g_grid.at(15, 12));
    LONGS_EQUAL(0, g_grid.at(17, 12));
    // Counts do not carry over between frames: five more points in (17, 12)
    // are again five.
    LONGS_EQUAL(1, nav_test::add_frame_counted(g_vision, g_grid, vision, 1.05, 1.05, points, 11));
    LONGS_EQUAL(2, g_grid.at(15, 12));
    LONGS_EQUAL(0, g_grid.at(17, 12));
}

TEST(NavGrid, CountsVisionPointsOnlyInsideTheActiveWindowByDefault) {
    // Robot cell (10, 10), window cells -6..26: cell 27 is outside.
    FloorPoint points[6];
    for (int i = 0; i < 6; ++i) {
        points[i] = FloorPoint{2.75, 1.05};
    }
    VisionGridConfig vision;
    LONGS_EQUAL(0, nav_test::add_frame_counted(g_vision, g_grid, vision, 1.05, 1.05, points, 6));
    vision.window_cells = 65;
    LONGS_EQUAL(1, nav_test::add_frame_counted(g_vision, g_grid, vision, 1.05, 1.05, points, 6));
    LONGS_EQUAL(1, g_grid.at(27, 10));
}

namespace {

// 300 random runs decremented at once (a row's run with decrement_run(), a
// column's with decrement_column_run()) against decrement() cell by cell,
// on a filled window: runs that start or end outside it, rows or columns
// outside it, and runs over the storage's wrap.
void check_runs_against_cells_one_by_one(uint32_t seed, bool along_columns) {
    static HistogramGrid expected;
    Lcg random{seed};
    fill_window(&g_grid, &random);
    expected = g_grid;
    int changed = 0;
    for (int k = 0; k < 300; ++k) {
        const int line = -60 + random.below(140), first = -60 + random.below(140), last = first + random.below(40) - 5;
        const uint8_t amount = static_cast<uint8_t>(1 + random.below(3));
        if (along_columns) {
            g_grid.decrement_column_run(line, first, last, amount);
        } else {
            g_grid.decrement_run(first, last, line, amount);
        }
        for (int at = first; at <= last; ++at) {
            const int ix = along_columns ? line : at, iy = along_columns ? at : line;
            changed += expected.at(ix, iy) > 0 ? 1 : 0;
            expected.decrement(ix, iy, amount);
        }
    }
    CHECK_TRUE(changed > 1000);
    check_same_cells(expected, g_grid);
}

}  // namespace

TEST(NavGrid, DecrementsARunOfARowAsItsCellsOneByOneWouldAcrossTheWindowsEdgesAndItsWrap) {
    // The window at (-54, -54)..(73, 73): world column 0 is not storage
    // column 0 here.
    check_runs_against_cells_one_by_one(12345u, false);
}

TEST(NavGrid, DecrementsARunOfAColumnAsItsCellsOneByOneWouldAcrossTheWindowsEdgesAndItsWrap) {
    // decrement_run()'s test down the columns (the sonar cones along them).
    check_runs_against_cells_one_by_one(54321u, true);
}
