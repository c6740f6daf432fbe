//! \file blue_cells.hpp
//! A frame's blue floor points (eq. 5.12's pixels, on the floor by eqs.
//! 3.18-3.20) counted into 10 cm cells once, for the two that judge a cell
//! blue by them: the vision grid ("If the number of the pixels overlying a
//! cell is greater than a certain amount ... the value of the corresponding
//! cell is incremented", section 5.3.3: VisionGridUpdater::add_frame) and
//! the mover tracker (MoverTracker::observe), which follows the vision
//! grid's rule. Each had counted the same points itself, by arithmetic that
//! could differ at a cell's very edge; now both read one count.
//!
//! The square: centred on the camera's cell, odd, as large as its readers
//! need: 65 cells a side (its corner 32 cells below in x and y) for the
//! tracker's 64-cell square (the same corner, one column and row to spare),
//! whose middle is the vision grid's window; the window alone (33 cells by
//! default) without the tracker. Per cell: the number of points and, with
//! the spread rule (VisionGridConfig::min_spread_m), their extent across it
//! in x and y, in 1/250 of a cell from its low edge. Per point: the cell it
//! lies in (the tracker sums each blob's points for its centroid).
//!
//! Memory: 64 KiB of fixed arrays (the per-point cells are most of it); the
//! navigator holds one, statically.
#pragma once

#include <cstdint>

#include "nav/histogram_grid.hpp"

namespace app {
namespace nav {

//! The largest square, the tracker's (and the vision grid's largest window).
constexpr int kBlueSquareCells = kMaxVisionWindowCells;
constexpr int kBlueSquareHalf = kBlueSquareCells / 2;  //!< its centre cell's offset from the corner
static_assert(kBlueSquareCells % 2 == 1, "a centre cell");

class BlueCellCounts {
public:
    static constexpr int kSquareCellCount = kBlueSquareCells * kBlueSquareCells;
    static constexpr int16_t kNotInSquare = -1;
    static_assert(kSquareCellCount <= 32767, "a cell's index fits an int16_t");

    //! What the readers want of a frame's count.
    struct Wanted {
        int square_cells = kBlueSquareCells;  //!< the square's side: odd, at most kBlueSquareCells
        bool places = true;                   //!< the points' extents across each cell (the spread rule)
        bool point_cells = true;              //!< each point's cell and the box of the cells (the tracker)
    };
    //! Counts `count` points (world frame) into the square round the cell
    //! holding (centre_x_m, centre_y_m), with what `wanted` asks beside the
    //! counts; forgets the last frame's.
    void count(double centre_x_m, double centre_y_m, const FloorPoint* points, int count, const Wanted& wanted);
    void count(double centre_x_m, double centre_y_m, const FloorPoint* points, int count) {
        this->count(centre_x_m, centre_y_m, points, count, Wanted{});
    }

    int size() const { return size_; }  //!< the square's side, in cells
    bool has_places() const { return places_; }
    bool has_point_cells() const { return point_cells_; }
    //! The world cell of the square's low corner (the centre cell less size() / 2).
    int low_ix() const { return low_ix_; }
    int low_iy() const { return low_iy_; }
    int index(int lx, int ly) const { return ly * size_ + lx; }

    //! Points in a cell of the square.
    uint16_t points_in(int cell) const { return points_[cell]; }
    const uint16_t* points_per_cell() const { return points_; }  //!< size() x size() of them
    //! A point's place across its cell is counted in 1/250 of a cell (0.4 mm).
    static constexpr double kPlacesPerCell = 250.0;
    //! The spread rule's least extent (VisionGridConfig::min_spread_m) in
    //! places (0: the rule off, which every cell with a point passes).
    static int spread_places(double min_spread_m) {
        return min_spread_m > 0.0 ? static_cast<int>(min_spread_m / kCellSize_m * kPlacesPerCell) : 0;
    }
    //! More than min_points_exclusive points, spread at least min_spread
    //! places across the cell in x and in y (0: the rule off, which a count
    //! without places passes too: its extents all read 0; else counted with
    //! places).
    bool is_blue(int cell, int min_points_exclusive, int min_spread) const {
        return points_[cell] > min_points_exclusive && high_x_[cell] - low_x_[cell] >= min_spread &&
               high_y_[cell] - low_y_[cell] >= min_spread;
    }
    //! With places: the smallest and largest place of a cell's points
    //! across it, in 1/250 of a cell (255 and 0 with none); without, 0 and 0.
    uint8_t low_x(int cell) const { return low_x_[cell]; }
    uint8_t high_x(int cell) const { return high_x_[cell]; }
    uint8_t low_y(int cell) const { return low_y_[cell]; }
    uint8_t high_y(int cell) const { return high_y_[cell]; }

    //! The frame's points, and (with point cells) the cell point k lies in
    //! (kNotInSquare: outside).
    int point_count() const { return point_count_; }
    int16_t point_cell(int k) const { return point_cell_[k]; }
    //! With point cells: the box of the cells holding a point, in the
    //! square's columns and rows (x0 > x1 when no point is inside).
    int box_x0() const { return box_x0_; }
    int box_x1() const { return box_x1_; }
    int box_y0() const { return box_y0_; }
    int box_y1() const { return box_y1_; }

    //! count()'s first pass, a batch of points at a time (public for the
    //! tests): each point's cell in a square of `size` cells from its corner
    //! at (low_x_m, low_y_m) and its place in the cell, and the box of the cells.
    static constexpr int kBatch = 256;
    struct Placed {
        uint8_t at_x[kBatch], at_y[kBatch];  //!< unspecified for a point outside
        int box_x0, box_x1, box_y0, box_y1;  //!< widened by the batch's points inside
        void widen(int column, int row) {
            box_x0 = column < box_x0 ? column : box_x0;
            box_x1 = column > box_x1 ? column : box_x1;
            box_y0 = row < box_y0 ? row : box_y0;
            box_y1 = row > box_y1 ? row : box_y1;
        }
    };
    //! Points first..n-1 (n <= kBatch): cells into cells[first..n-1],
    //! places into `placed`'s entries first..n-1.
    static void place_points(const FloorPoint* points, int first, int n, double low_x_m, double low_y_m, int size,
                             int16_t* cells, Placed* placed);
    //! Points 0..n-1 the same with AVX2, four a step (the same numbers);
    //! call only where hal::cpu_has_avx2().
    static void place_points_avx2(const FloorPoint* points, int n, double low_x_m, double low_y_m, int size,
                                  int16_t* cells, Placed* placed);

private:
    // Written before they are read (count() clears the square), so no
    // initialiser: in the firmware's static navigator a zeroing constructor
    // would touch the pages at start for nothing.
    int size_ = kBlueSquareCells;
    bool places_ = true;
    bool point_cells_ = true;
    int low_ix_ = 0, low_iy_ = 0;
    int point_count_ = 0;
    int box_x0_ = kBlueSquareCells, box_x1_ = -1, box_y0_ = kBlueSquareCells, box_y1_ = -1;
    uint16_t points_[kSquareCellCount];
    uint8_t low_x_[kSquareCellCount];
    uint8_t high_x_[kSquareCellCount];
    uint8_t low_y_[kSquareCellCount];
    uint8_t high_y_[kSquareCellCount];
    int16_t point_cell_[kMaxBluePoints];
};

}  // namespace nav
}  // namespace app
