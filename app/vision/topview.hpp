//! \file topview.hpp
//! The top view of thesis section 4.5: where the thinned image's black
//! pixels lie on the floor, on a grid of 0.5 cm cells.
//!
//! Frame (CONTRACTS section 3, thesis section 4.6): origin at C_P, the floor
//! point below the focal point; x forward along the robot's heading, y to the
//! robot's left; integer coordinates in cells, x_cells = round(x_cm / 0.5).
//! These are the HoughPoints the localization votes with (hough.hpp), so the
//! Hough's rho comes out in cells from C_P (rho_cm = rho * 0.5).
//!
//! Extent: ThesisCamera sees the floor from 50.1 cm (bottom edge of row 120)
//! to 237.2 cm (top edge of row 1) ahead of C_P and up to 146.0 cm to either
//! side at the top corners; the grid covers x = 48.0 .. 237.5 cm (380 cells)
//! and y = -146.0 .. +145.5 cm (584 cells), so every pixel centre of the
//! thesis' camera lands inside (pixels of another camera that fall outside
//! are dropped and counted).
//!
//! The grid image: row 0 is the farthest line (x = kTopViewXMax_cells),
//! column 0 the leftmost (y = kTopViewYMax_cells), so it looks like the camera
//! image seen from above. Bit-packed: 10 words of 64 bits per row, 30.4 KB.
//!
//! Two ways to the Hough (the pipeline may use either):
//!  - project_to_points(): the mask's pixels straight to a point list, one
//!    table read per black pixel. Cheapest; two pixels that fall into the
//!    same cell (only on cameras finer than 160x120) both vote.
//!  - project_to_grid() then TopViewGrid::to_points(): the thesis' top-view
//!    image; each marked cell votes once. Costs the grid's clear and scan.
//! Both read a per-pixel table built once from the camera model, so no
//! trigonometry runs per frame.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vision/camera_model.hpp"
#include "vision/hough.hpp"
#include "vision/image.hpp"

namespace app {
namespace vision {

constexpr double kTopViewCell_cm = 0.5;  //!< section 4.5
constexpr int kTopViewXMin_cells = 96;   //!< 48.0 cm ahead of C_P
constexpr int kTopViewXMax_cells = 475;  //!< 237.5 cm
constexpr int kTopViewYMin_cells = -292; //!< 146.0 cm to the right
constexpr int kTopViewYMax_cells = 291;  //!< 145.5 cm to the left
constexpr int kTopViewRows = kTopViewXMax_cells - kTopViewXMin_cells + 1;  //!< 380
constexpr int kTopViewCols = kTopViewYMax_cells - kTopViewYMin_cells + 1;  //!< 584
//! A table entry for a pixel whose floor point is outside the grid.
constexpr int16_t kTopViewOutside = INT16_MIN;

//! Hough geometry for the top view: 1 degree, 1 cell, the grid's box.
HoughConfig topview_hough_config();

//! The per-pixel table: the floor cell of each pixel's centre, row-major.
//! Declare the storage FW_STATIC; build once at start-up.
template <int MaxWidth, int MaxHeight>
struct TopViewTable {
    HoughPoint cells[static_cast<size_t>(MaxWidth) * static_cast<size_t>(MaxHeight)];
    int width = 0;
    int height = 0;
};
using FrameTopViewTable = TopViewTable<kFrameWidth, kFrameHeight>;  //!< 76.8 KB

//! What the projection functions read.
struct TopViewTableView {
    const HoughPoint* cells;
    int width;
    int height;
};
template <int W, int H>
TopViewTableView view_of(const TopViewTable<W, H>& table) {
    return TopViewTableView{table.cells, table.width, table.height};
}

//! Fills `cells` (width * height entries) from the camera (eqs. 3.18-3.20);
//! width and height must be the camera's cols and rows. Returns the number
//! of pixels outside the grid.
int build_topview_table(const ThesisCamera& camera, int width, int height, HoughPoint* cells);
template <int W, int H>
int build_topview_table(const ThesisCamera& camera, TopViewTable<W, H>* table) {
    FW_ASSERT(camera.params().cols <= W && camera.params().rows <= H);
    table->width = camera.params().cols;
    table->height = camera.params().rows;
    return build_topview_table(camera, table->width, table->height, table->cells);
}

//! The floor cell of a floor point in the robot frame (nearest cell).
HoughPoint floor_to_cell(const FloorPoint& point, const ThesisCameraParams& params);
//! The centre of a cell back in the robot frame.
FloorPoint cell_to_floor(HoughPoint cell, const ThesisCameraParams& params);

//! cell_to_floor() of every cell of the grid, worked out once for a
//! camera's parameters: its x depends on the cell's row of the grid alone,
//! its y on the column, so a table of each holds the very numbers, and a
//! frame's thousands of blue cells take two loads each instead of two
//! divisions. `cell` must be inside the grid.
class CellFloorTable {
public:
    void configure(const ThesisCameraParams& params);
    FloorPoint floor(HoughPoint cell) const {
        return FloorPoint{x_m_[cell.x - kTopViewXMin_cells], y_m_[cell.y - kTopViewYMin_cells]};
    }

private:
    double x_m_[kTopViewRows] = {};
    double y_m_[kTopViewCols] = {};
};

//! The nonzero pixels of `mask` (of the table's size) as floor cells, in
//! scan order, at most max_points. If class_image and classes are given,
//! classes[k] receives the class bits of point k's pixel (classify.hpp).
//! Returns the number of points written.
int project_to_points(ConstGrayView mask, const TopViewTableView& table, HoughPoint* points, int max_points,
                      ConstGrayView class_image = ConstGrayView{nullptr, 0, 0, 0}, uint8_t* classes = nullptr);

//! The top-view image of section 4.5, bit-packed.
class TopViewGrid {
public:
    static constexpr int kWordsPerRow = (kTopViewCols + 63) / 64;  //!< 10
    void clear();
    //! Marks the cell of a point (ignored when outside the grid).
    void mark(HoughPoint cell);
    bool is_marked(HoughPoint cell) const;
    //! Grid-image access: row 0 farthest, column 0 leftmost.
    bool is_marked_at(int row, int col) const;
    int count() const;
    //! The marked cells as points, in grid scan order, at most max_points.
    int to_points(HoughPoint* points, int max_points) const;

private:
    uint64_t m_words[kTopViewRows * kWordsPerRow] = {};
};

//! Section 4.5 as written: marks the cell of every nonzero pixel of `mask`
//! (without clearing first). Returns the number of pixels projected.
int project_to_grid(ConstGrayView mask, const TopViewTableView& table, TopViewGrid* grid);

}  // namespace vision
}  // namespace app
