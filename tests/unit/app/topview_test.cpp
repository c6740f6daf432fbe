// The top view (section 4.5): the per-pixel table against ThesisCamera, the
// grid's extent, and the two projections.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "vision/topview.hpp"

using namespace app::vision;

namespace {
FrameTopViewTable g_table;
uint8_t g_mask[kFrameWidth * kFrameHeight];
TopViewGrid g_grid;
}  // namespace

TEST_GROUP(TopView) {
    ThesisCamera camera;
    void setup() override {
        build_topview_table(camera, &g_table);
        for (uint8_t& v : g_mask) {
            v = 0;
        }
        g_grid.clear();
    }
    GrayView mask() { return GrayView{g_mask, kFrameWidth, kFrameHeight, kFrameWidth}; }
};

TEST(TopView, FitsEveryPixelOfTheThesisCamera) {
    LONGS_EQUAL(0, build_topview_table(camera, &g_table));
}

TEST(TopView, PutsTheImageCentre113cmAheadOfCp) {
    // Row 60, column 80 (0-based 59, 79) is O: 113 cm = 226 cells, on the axis.
    const HoughPoint cell = g_table.cells[59 * kFrameWidth + 79];
    LONGS_EQUAL(226, cell.x);
    LONGS_EQUAL(0, cell.y);
}

TEST(TopView, MatchesThesisCameraOnEveryPixelWithinHalfACell) {
    for (int row = 0; row < kFrameHeight; ++row) {
        for (int col = 0; col < kFrameWidth; ++col) {
            const FloorPoint p = camera.pixel_to_floor(row + 1, col + 1);
            const HoughPoint cell = g_table.cells[row * kFrameWidth + col];
            DOUBLES_EQUAL((p.x_m * 100.0 - 27.0) / 0.5, cell.x, 0.5);
            DOUBLES_EQUAL(p.y_m * 100.0 / 0.5, cell.y, 0.5);
        }
    }
}

TEST(TopView, PutsImageRightOnTheRobotsRight) {
    CHECK(g_table.cells[119 * kFrameWidth + 159].y < 0);  // bottom-right pixel: negative y
    CHECK(g_table.cells[119 * kFrameWidth + 0].y > 0);
}

TEST(TopView, RoundTripsACellThroughTheRobotFrame) {
    const HoughPoint cell{300, -41};
    const HoughPoint back = floor_to_cell(cell_to_floor(cell, camera.params()), camera.params());
    LONGS_EQUAL(cell.x, back.x);
    LONGS_EQUAL(cell.y, back.y);
}

TEST(TopView, ProjectsMaskPixelsToTheirTableCellsInScanOrder) {
    g_mask[10 * kFrameWidth + 20] = 1;
    g_mask[100 * kFrameWidth + 150] = 1;
    HoughPoint points[4];
    const int n = project_to_points(as_const(mask()), view_of(g_table), points, 4);
    LONGS_EQUAL(2, n);
    LONGS_EQUAL(g_table.cells[10 * kFrameWidth + 20].x, points[0].x);
    LONGS_EQUAL(g_table.cells[100 * kFrameWidth + 150].y, points[1].y);
}

TEST(TopView, CarriesEachPointsClassWhenAsked) {
    static uint8_t classes_image[kFrameWidth * kFrameHeight];
    g_mask[5 * kFrameWidth + 5] = 1;
    classes_image[5 * kFrameWidth + 5] = 2;
    HoughPoint points[2];
    uint8_t classes[2] = {};
    project_to_points(as_const(mask()), view_of(g_table), points, 2,
                      ConstGrayView{classes_image, kFrameWidth, kFrameHeight, kFrameWidth}, classes);
    LONGS_EQUAL(2, classes[0]);
}

TEST(TopView, StopsAtTheCallersCapacity) {
    for (int col = 0; col < kFrameWidth; ++col) {
        g_mask[60 * kFrameWidth + col] = 1;
    }
    HoughPoint points[10];
    LONGS_EQUAL(10, project_to_points(as_const(mask()), view_of(g_table), points, 10));
}

TEST(TopView, GridMarksTheSameCellsThePointListNames) {
    for (int k = 0; k < 120; ++k) {
        g_mask[k * kFrameWidth + (k * 4) % kFrameWidth] = 1;
    }
    static HoughPoint points[200];
    const int n = project_to_points(as_const(mask()), view_of(g_table), points, 200);
    LONGS_EQUAL(n, project_to_grid(as_const(mask()), view_of(g_table), &g_grid));
    LONGS_EQUAL(n, g_grid.count());  // 160x120 pixels never share a 0.5 cm cell here
    for (int k = 0; k < n; ++k) {
        CHECK(g_grid.is_marked(points[k]));
    }
    static HoughPoint back[200];
    LONGS_EQUAL(n, g_grid.to_points(back, 200));
    for (int k = 0; k < n; ++k) {
        CHECK(g_grid.is_marked(back[k]));
    }
}

TEST(TopView, GridImageHasTheFarthestLineOnTopAndTheLeftOnTheLeft) {
    g_grid.mark(HoughPoint{kTopViewXMax_cells, kTopViewYMax_cells});
    CHECK(g_grid.is_marked_at(0, 0));
    g_grid.mark(HoughPoint{kTopViewXMin_cells, kTopViewYMin_cells});
    CHECK(g_grid.is_marked_at(kTopViewRows - 1, kTopViewCols - 1));
    g_grid.mark(HoughPoint{kTopViewXMin_cells - 1, 0});  // outside: ignored
    LONGS_EQUAL(2, g_grid.count());
}

TEST(TopView, TheCellFloorTableGivesCellToFloorsPointForEveryCellOfTheGridBitForBit) {
    static CellFloorTable table;  // 7.6 KB: off the stack
    ThesisCameraParams params;
    params.mcp_cm = 31.7;  // not the default: the table follows the parameters
    table.configure(params);
    int differing = 0;
    for (int x = kTopViewXMin_cells; x <= kTopViewXMax_cells; ++x) {
        for (int y = kTopViewYMin_cells; y <= kTopViewYMax_cells; ++y) {
            const HoughPoint cell{static_cast<int16_t>(x), static_cast<int16_t>(y)};
            const FloorPoint want = cell_to_floor(cell, params);
            const FloorPoint got = table.floor(cell);
            differing += std::memcmp(&want.x_m, &got.x_m, sizeof want.x_m) != 0 ||
                                 std::memcmp(&want.y_m, &got.y_m, sizeof want.y_m) != 0
                             ? 1
                             : 0;
        }
    }
    LONGS_EQUAL(0, differing);
}
