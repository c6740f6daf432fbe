// A frame's blue points counted into cells once, for the vision grid and
// the mover tracker (app/nav/blue_cells.hpp).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdlib>

#include "hal/cpu_features.hpp"
#include "nav/blue_cells.hpp"
#include "nav/histogram_grid.hpp"

using app::nav::BlueCellCounts;
using app::nav::FloorPoint;

namespace {

BlueCellCounts g_counts;

// The camera's cell (10, 10): the square's corner is cell (-22, -22).
constexpr double kCentre_m = 1.05;

}  // namespace

TEST_GROUP(BlueCellCounts){};

TEST(BlueCellCounts, CountsAPointInTheCellItLiesInFromTheSquaresCorner) {
    const FloorPoint point{1.53, 1.27};  // world cell (15, 12): the square's (37, 34)
    g_counts.count(kCentre_m, kCentre_m, &point, 1);
    LONGS_EQUAL(-22, g_counts.low_ix());
    LONGS_EQUAL(-22, g_counts.low_iy());
    const int cell = g_counts.index(37, 34);
    LONGS_EQUAL(cell, g_counts.point_cell(0));
    LONGS_EQUAL(1, g_counts.points_in(cell));
    // 3 cm and 7 cm into the cell: 75 and 175 of its 250 places (give or
    // take the rounding of the coordinates).
    CHECK(std::abs(g_counts.low_x(cell) - 75) <= 1 && g_counts.low_x(cell) == g_counts.high_x(cell));
    CHECK(std::abs(g_counts.low_y(cell) - 175) <= 1 && g_counts.low_y(cell) == g_counts.high_y(cell));
    LONGS_EQUAL(37, g_counts.box_x0());
    LONGS_EQUAL(37, g_counts.box_x1());
    LONGS_EQUAL(34, g_counts.box_y0());
    LONGS_EQUAL(34, g_counts.box_y1());
}

TEST(BlueCellCounts, LeavesAPointBeyondTheSquareOutOfEveryCell) {
    // The square reaches 32.5 cells (3.25 m) each way from the centre
    // cell's centre: 3.3 m from it is beyond.
    const FloorPoint points[2] = {{kCentre_m + 3.3, kCentre_m}, {kCentre_m, kCentre_m - 3.3}};
    g_counts.count(kCentre_m, kCentre_m, points, 2);
    LONGS_EQUAL(BlueCellCounts::kNotInSquare, g_counts.point_cell(0));
    LONGS_EQUAL(BlueCellCounts::kNotInSquare, g_counts.point_cell(1));
    CHECK(g_counts.box_x0() > g_counts.box_x1());
}

TEST(BlueCellCounts, ForgetsTheLastFramesCounts) {
    FloorPoint points[6];
    for (FloorPoint& p : points) {
        p = FloorPoint{1.53, 1.27};
    }
    g_counts.count(kCentre_m, kCentre_m, points, 6);
    g_counts.count(kCentre_m, kCentre_m, nullptr, 0);
    LONGS_EQUAL(0, g_counts.points_in(g_counts.index(37, 34)));
    CHECK(g_counts.box_x0() > g_counts.box_x1());
}

TEST(BlueCellCounts, JudgesACellBlueByItsCountAndTheSpreadOfItsPoints) {
    // Six points along x, 1 cm apart (a spread of 5 cm in x, none in y).
    FloorPoint points[6];
    for (int k = 0; k < 6; ++k) {
        points[k] = FloorPoint{1.52 + 0.01 * k, 1.25};
    }
    g_counts.count(kCentre_m, kCentre_m, points, 6);
    const int cell = g_counts.index(37, 34);
    CHECK_TRUE(g_counts.is_blue(cell, 5, 0));
    CHECK_FALSE(g_counts.is_blue(cell, 6, 0));   // not more than six points
    CHECK_FALSE(g_counts.is_blue(cell, 5, 50));  // 2 cm: 50 places, none in y
}

TEST(BlueCellCounts, FindsThePointsCellsPlacesAndBoxWithAvx2AsTheScalarPassDoes) {
    // Random points round a camera's square, some on cell borders exactly,
    // some negative, some beyond the square; batches of every length mod 4.
    if (!hal::cpu_has_avx2()) {
        UT_PRINT("no AVX2 on this CPU: the scalar pass alone runs");
        return;
    }
    static FloorPoint points[BlueCellCounts::kBatch];
    static int16_t scalar_cells[BlueCellCounts::kBatch], lane_cells[BlueCellCounts::kBatch];
    static BlueCellCounts::Placed scalar, lanes;
    uint64_t state = 0x9E3779B97F4A7C15ull;
    auto uniform = [&state]() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
    };
    int differing = 0, compared = 0, outside = 0;
    for (int batch = 0; batch < 200; ++batch) {
        const int n = BlueCellCounts::kBatch - batch % 7;
        // Squares of the tracker's size and the vision grid's window; the
        // points round them, 1.5 m beyond each side.
        const int size = batch % 2 == 0 ? app::nav::kBlueSquareCells : 33;
        const double low_x_m = (-32 + batch % 5) * 0.1, low_y_m = (-29 - batch % 3) * 0.1;
        const double span_m = 0.1 * size + 3.0;
        for (int k = 0; k < n; ++k) {
            const double x = low_x_m - 1.5 + span_m * uniform(), y = low_y_m - 1.5 + span_m * uniform();
            // One point in eight on a cell border (a multiple of 0.1 m).
            points[k] = k % 8 == 0 ? FloorPoint{std::round(x * 10.0) / 10.0, std::round(y * 10.0) / 10.0}
                                   : FloorPoint{x, y};
        }
        scalar.box_x0 = lanes.box_x0 = scalar.box_y0 = lanes.box_y0 = 99;
        scalar.box_x1 = lanes.box_x1 = scalar.box_y1 = lanes.box_y1 = -1;
        BlueCellCounts::place_points(points, 0, n, low_x_m, low_y_m, size, scalar_cells, &scalar);
        BlueCellCounts::place_points_avx2(points, n, low_x_m, low_y_m, size, lane_cells, &lanes);
        for (int k = 0; k < n; ++k) {
            ++compared;
            const bool in = scalar_cells[k] != BlueCellCounts::kNotInSquare;
            outside += in ? 0 : 1;
            differing += scalar_cells[k] != lane_cells[k] ||
                                 (in && (scalar.at_x[k] != lanes.at_x[k] || scalar.at_y[k] != lanes.at_y[k]))
                             ? 1
                             : 0;
        }
        differing += scalar.box_x0 != lanes.box_x0 || scalar.box_x1 != lanes.box_x1 ||
                             scalar.box_y0 != lanes.box_y0 || scalar.box_y1 != lanes.box_y1
                         ? 1
                         : 0;
    }
    LONGS_EQUAL(0, differing);
    CHECK(compared > 50000);
    CHECK(outside > compared / 4 && outside < compared * 3 / 4);  // both kinds, many of each
}

TEST(BlueCellCounts, CountsIntoASmallerSquareWithoutPlacesOrPointCellsWhenNoReaderWantsThem) {
    // The vision grid's window alone (33 cells round the camera's cell
    // (10, 10): the corner is cell (-6, -6)), and no spread rule.
    FloorPoint points[6];
    for (int k = 0; k < 6; ++k) {
        points[k] = FloorPoint{1.52, 1.25};  // one place: no spread at all
    }
    BlueCellCounts::Wanted window;
    window.square_cells = 33;
    window.places = false;
    g_counts.count(kCentre_m, kCentre_m, points, 6, window);
    LONGS_EQUAL(33, g_counts.size());
    CHECK_FALSE(g_counts.has_places());
    LONGS_EQUAL(-6, g_counts.low_ix());
    const int cell = g_counts.index(21, 18);  // world cell (15, 12)
    LONGS_EQUAL(cell, g_counts.point_cell(0));
    LONGS_EQUAL(6, g_counts.points_in(cell));
    CHECK_TRUE(g_counts.is_blue(cell, 5, 0));  // the rule off: the count alone
    // Without the point cells (no tracker) the counts are the same.
    window.point_cells = false;
    g_counts.count(kCentre_m, kCentre_m, points, 6, window);
    CHECK_FALSE(g_counts.has_point_cells());
    LONGS_EQUAL(6, g_counts.points_in(cell));
}
