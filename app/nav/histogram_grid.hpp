//! \file histogram_grid.hpp
//! The Cartesian histogram grid C of VFF/VFH (thesis section 5.3.1), one per
//! sensor, and its two update rules: the sonar belt's (one cell on the
//! acoustic axis at the measured range per reading) and the camera's (a cell
//! incremented when more than 5 projected blue pixels fall in it, section 5.3.3).
//!
//! Memory is fixed and the map never ends: the grid is a 128 x 128 window of
//! 10 cm cells (12.8 m, a large room) that moves with the robot. A world cell
//! (ix, iy) = (floor(x / 0.1), floor(y / 0.1)) is stored at (ix mod 128,
//! iy mod 128); the window covers origin_ix .. origin_ix + 127 (and the same
//! in y), recentred on the robot every cycle. The columns and rows the window
//! leaves are cleared, and they are the storage the entering ones reuse, so an
//! obstacle keeps its world cell for as long as it is inside the window.
//!
//! Certainty values are 0..50: "In our implementation certainty values (CV's)
//! range from 0 to 50" (section 5.5). Each reading adds 1 (VFH's histogramic
//! in-motion mapping), capped at the maximum.
//!
//! Inputs are plain numbers in the world frame (metres, radians); the
//! firmware converts the rFLEX driver's readings and the ring geometry
//! (drivers/rflex/b21r_model.hpp: the body ring turns with the heading, the
//! base ring does not) into SonarSample, and the camera model's floor points
//! into FloorPoint.
#pragma once

#include <cstdint>

namespace app {
namespace nav {

constexpr int kGridCells = 128;          //!< per side: 12.8 m of 10 cm cells
constexpr unsigned kGridMask = 127u;     //!< kGridCells - 1 (a power of two)
constexpr double kCellSize_m = 0.10;     //!< 10 cm x 10 cm (section 5.3.1)
constexpr uint8_t kMaxCertaintyCap = 255;

static_assert((kGridCells & (kGridCells - 1)) == 0, "the grid wraps by masking: a power of two");

//! floor(coordinate / cell size): the world cell index along one axis.
//! Inline and without std::floor (a library call without SSE4.1): it runs
//! once per blue pixel of every frame.
inline int cell_index(double coordinate_m) {
    const double cells = coordinate_m * (1.0 / kCellSize_m);
    const int truncated = static_cast<int>(cells);
    return static_cast<double>(truncated) > cells ? truncated - 1 : truncated;
}

//! The world position of a cell's centre along one axis.
double cell_centre_m(int index);

struct GridConfig {
    //! Added per reading (VFH: 1).
    uint8_t increment = 1;
    //! The certainty cap: 50 (section 5.5).
    uint8_t max_certainty = 50;
};

class HistogramGrid {
public:
    HistogramGrid();

    void configure(const GridConfig& config) { config_ = config; }
    const GridConfig& config() const { return config_; }

    //! All cells 0, window at the origin.
    void clear();

    //! Moves the window so that the cell holding (x, y) is cell (64, 64) of
    //! it; clears what leaves. Bounded: at most 128 rows and 128 columns.
    void recenter(double x_m, double y_m);

    //! (Inline with at(): the safety layer and the camera's updates call them
    //! for every cell round the robot, every cycle.)
    bool contains(int ix, int iy) const {
        return ix >= origin_ix_ && ix < origin_ix_ + kGridCells && iy >= origin_iy_ && iy < origin_iy_ + kGridCells;
    }
    //! The certainty of world cell (ix, iy); 0 outside the window.
    uint8_t at(int ix, int iy) const {
        return contains(ix, iy) ? storage_row(iy)[storage_column(ix)] : static_cast<uint8_t>(0);
    }
    //! Adds the configured increment, capped at max_certainty; ignored
    //! outside the window. Returns false when ignored.
    bool increment(int ix, int iy);
    //! Adds `amount` instead, capped the same way.
    bool increment_by(int ix, int iy, uint8_t amount);
    //! Subtracts `amount` (floor 0); ignored outside the window.
    void decrement(int ix, int iy, uint8_t amount);
    //! decrement() of cells ix0..ix1 (inclusive) of row iy, in one pass over
    //! the storage row (the sonar cone's clearing, row by row).
    void decrement_run(int ix0, int ix1, int iy, uint8_t amount);
    //! The same down a column: cells iy0..iy1 (inclusive) of column ix.
    void decrement_column_run(int ix, int iy0, int iy1, uint8_t amount);
    //! For tests and benchmarks: sets a cell (capped at max_certainty).
    void set(int ix, int iy, uint8_t value);

    int origin_ix() const { return origin_ix_; }
    int origin_iy() const { return origin_iy_; }

    //! Raw access for the polar histogram's inner loop: the storage row of
    //! world row iy (only for iy inside the window); index it with
    //! storage_column(ix).
    const uint8_t* storage_row(int iy) const { return cells_ + (static_cast<unsigned>(iy) & kGridMask) * kGridCells; }
    static unsigned storage_column(int ix) { return static_cast<unsigned>(ix) & kGridMask; }

private:
    uint8_t& cell(int ix, int iy) { return cells_[(static_cast<unsigned>(iy) & kGridMask) * kGridCells + (static_cast<unsigned>(ix) & kGridMask)]; }
    void clear_storage_column(int ix);
    void clear_storage_row(int iy);

    uint8_t cells_[kGridCells * kGridCells];
    int origin_ix_ = 0;
    int origin_iy_ = 0;
    GridConfig config_;
};

//! One sonar reading in the world: the range and the sensor's position and
//! acoustic axis (the ring geometry applied by the caller).
struct SonarSample {
    double range_m;
    double sensor_x_m;
    double sensor_y_m;
    double axis_rad;  //!< direction of the acoustic axis, CCW from world +x
    bool valid;       //!< false: no echo or no reading this cycle (no increment)
    //! The sonar listened and heard nothing (no reflector in its cone within
    //! its range, or a smooth surface at a steep angle): used only by the
    //! clear_on_no_echo option. Default false.
    bool no_echo = false;
};

struct SonarGridConfig {
    //! The sonar's band: "within the range of 20cm to 4m" (section 5.4.3);
    //! readings outside [min, max] are ignored.
    double min_range_m = 0.2;
    double max_range_m = 4.0;
    //! Option (off by default; not in the thesis): decrement the cells along
    //! the acoustic axis before the echo by clear_amount, as HIMM does, so
    //! obstacles that moved away and ghost readings clear.
    bool clear_along_beam = false;
    uint8_t clear_amount = 1;
    //! Option (off by default): clear the whole cone, not only its axis. A
    //! sonar answers with its nearest reflector anywhere in its cone, so the
    //! cone is empty up to the echo (less a cell); clearing it removes the
    //! ghosts a wide beam leaves in doorways (the wall's end seen on the axis
    //! of a beam that looks through the opening).
    bool clear_cone = false;
    //! Half the cone: 7.5 deg (a 15 deg beam, the simulated B21r's).
    double cone_half_angle_rad = 7.5 * 3.14159265358979323846 / 180.0;
    //! Option (off by default): a reading with no echo clears its cone out to
    //! no_echo_clear_range_m (with clear_cone) or its axis (without). Not
    //! further: a smooth surface met at a steep angle is silent too, and must
    //! not be erased from afar.
    bool clear_on_no_echo = false;
    double no_echo_clear_range_m = 2.0;
    //! Option (off by default): an echo farther than far_range_m adds only
    //! far_increment (a wide beam's far echo says little about where), a
    //! nearer one the grid's increment.
    bool weigh_by_range = false;
    double far_range_m = 1.5;
    uint8_t far_increment = 1;
    //! Where the CPU has AVX2, a cone's rows are met four at a time, a row a
    //! lane; off, one by one: the same cells either way (the tests run both).
    bool cone_lanes = true;
};

//! The sonar update of section 5.3.1: for each valid reading inside the band,
//! the one cell on the acoustic axis at the measured range is incremented
//! (by the far increment beyond far_range_m with weigh_by_range; the
//! clearing options first clear the beam or cone before the echo, and a
//! silent sonar's cone with clear_on_no_echo). Returns the number of cells
//! incremented. Bounded: count <= kMaxSonarSamples.
constexpr int kMaxSonarSamples = 48;  //!< both belts of 24 (section 5.4.3)
int add_sonar_readings(HistogramGrid& grid, const SonarGridConfig& config, const SonarSample* samples, int count);

//! A projected blue pixel on the floor, world frame.
struct FloorPoint {
    double x_m;
    double y_m;
};

constexpr int kMaxBluePoints = 160 * 120;  //!< one per pixel of a frame
//! The largest square (in cells, odd) the vision update counts points in.
constexpr int kMaxVisionWindowCells = 65;

struct VisionGridConfig {
    //! "If the number of the pixels overlying a cell is greater than a
    //! certain amount (5 pixels in our application), the value of the
    //! corresponding cell is incremented" (section 5.3.3).
    int min_points_exclusive = 5;
    //! The top view is "superposed on the active window" (section 5.3.3):
    //! points are counted in a window_cells square centred on the robot's
    //! cell, 33 by default (the active window); odd, at most 65.
    int window_cells = 33;
    //! Option beyond the thesis (0: off, the thesis' count alone): a cell
    //! counts as blue (incremented, not seen bare, a doubt's source) only
    //! when its blue points also spread at least this far across it in x
    //! and in y. A base whose edge lies on a cell border (the fields' every
    //! 0.3 m) puts a sliver of blue into the next cell when the projection
    //! errs by a centimetre or two, and that one cell closes a 0.75 m way.
    double min_spread_m = 0.0;
};

//! The camera's view of the floor, in the robot frame (x ahead, y left):
//! the four corners of the image projected (eqs. 3.18-3.20), near-left,
//! near-right, far-right, far-left. A convex quadrilateral (a trapezoid).
struct CameraFootprint {
    FloorPoint corners[4];
};

//! A footprint placed in the world at a camera pose, for the question "does
//! this point lie at least margin_m inside the view?". The corners go round
//! counterclockwise (near-left, near-right, far-right, far-left seen from
//! above with x ahead), so inside is to the left of every edge.
struct PlacedFootprint {
    double x_m[4];
    double y_m[4];
    double edge_m[4];  //!< the edge from corner k to corner k + 1

    void place(const CameraFootprint& footprint, double camera_x_m, double camera_y_m, double heading_rad);
    //! Along the line y = py_m, where inside(px, py_m, margin_m) holds: each
    //! edge bounds px on one side (a convex view: one interval, lo_m to
    //! hi_m; empty when lo_m > hi_m), up to rounding far below kUnsureRun_m.
    //! False, and nothing said, when an edge runs within 1 mm of the line's
    //! direction over its length (a bound from it would be ill-conditioned).
    bool run_along_x(double py_m, double margin_m, double* lo_m, double* hi_m) const;
    static constexpr double kUnsureRun_m = 1e-6;
    //! The first edge the point lies less than margin_m inside of says no.
    bool inside(double px_m, double py_m, double margin_m) const {
        for (int k = 0; k < 4; ++k) {
            const int n = (k + 1) & 3;
            const double cross = (x_m[n] - x_m[k]) * (py_m - y_m[k]) - (y_m[n] - y_m[k]) * (px_m - x_m[k]);
            if (!(cross >= margin_m * edge_m[k])) {
                return false;
            }
        }
        return true;
    }
};

class BlueCellCounts;  // nav/blue_cells.hpp: a frame's blue points per cell

class VisionGridUpdater {
public:
    //! Increments each cell of the window (config.window_cells, the middle
    //! of the counts' square or the square itself, centred on the camera's
    //! cell) whose count holds more than min_points_exclusive blue points,
    //! spread across it at least min_spread_m when that rule is on (the
    //! counts then with their extents). Call once per frame, with that
    //! frame's counts. Returns the number of cells incremented.
    int add_frame(HistogramGrid& grid, const VisionGridConfig& config, const BlueCellCounts& counts);

    //! Option beyond the thesis (issue 8 item 1), after add_frame() of the
    //! same frame: the square's cells whose centre the camera saw (inside
    //! the footprint at the pose) with no more than min_points_exclusive blue
    //! points are bare floor: their vision certainty drops by one (a moved
    //! blue base clears) and `floor` counts them up; a cell with blue in it
    //! resets its floor count. Returns the cells seen bare.
    int clear_floor(HistogramGrid& grid, HistogramGrid& floor, const VisionGridConfig& config,
                    const CameraFootprint& footprint, double robot_x_m, double robot_y_m, double heading_rad);

    //! Option beyond the thesis (issue 6's camera-only obstacles), after
    //! clear_floor() of the same frame: the forward camera sees a short blue
    //! base (one the sonar ring passes over) only where it lies inside the
    //! view, and nothing within 0.77 m of the robot's centre or beside it, so
    //! the unseen rest of a base cut by the view's edge may lie nearer than
    //! its seen cells. Every cell within radius_m of a cell with blue in this
    //! frame that the camera did not see this frame and has never seen bare
    //! (`floor` 0) is raised to `level` (the planner's and the safety layer's
    //! camera threshold): an obstacle in doubt, until the camera looks at it
    //! (clear_floor then drops it as bare floor, or it stays blue). Only
    //! cells beside or below the view: one beyond its far edge is seen before
    //! the robot, driving on, can reach it (a doubt there would only hide the
    //! way ahead from the plan). Cells within keep_clear_m of the robot's
    //! centre are never raised: the robot stands on them. A blue cell with
    //! a sonar echo in or next to it (`sonar` certainty at least 1; null: no
    //! sonar) is a tall obstacle the sonar ring maps itself, and raises
    //! nothing. Returns the cells raised.
    int mark_doubt_beside_blue(HistogramGrid& grid, const HistogramGrid& floor, const HistogramGrid* sonar,
                               const VisionGridConfig& config, const CameraFootprint& footprint, double radius_m,
                               uint8_t level, double robot_x_m, double robot_y_m, double heading_rad,
                               double keep_clear_m);

    //! Option beyond the thesis (room 18's hazard: README, "Navigation"),
    //! after clear_floor() of the same frame: a short blue base seen by one
    //! face may reach farther behind it, away from the camera, than the
    //! doubt beside its cells covers. For each cell with blue in this frame
    //! that is a short obstacle, the cells on the ray from the camera
    //! through it, out to depth_m beyond it, that the camera did not see
    //! this frame and has never seen bare (`floor` 0) are raised to `level`
    //! (cells within keep_clear_m of the camera's centre never). Unlike the
    //! doubt beside a base, a cell outside the frame's square counts as not
    //! seen: clear_floor() records nothing there, so until the robot comes
    //! near enough for the square to hold it the camera cannot clear it
    //! either, and what lies behind a short base may be its own rest (room
    //! 18's hidden corner lay 0.45 m behind the cells seen). A short
    //! obstacle: no sonar echo in or next to the cell, and one of this
    //! cycle's `samples` passes over it (kPassedOverAxis_rad and
    //! kPassedOverMargin_m below); a tall blue base answers the ring, a
    //! short one lets its beams through to what lies beyond. Returns the
    //! cells raised.
    //! Round such a cell too, the cells within round_m of it (a disc of
    //! cells, as the doubt beside a base), on the same terms, and wherever
    //! they lie: beyond the view's far edge and outside the frame's square
    //! as well, which the doubt beside a base leaves alone because the
    //! camera will see them as the robot comes on. A robot going round a
    //! short base does not come on: room 18's robot saw a box's north-east
    //! faces from 2 m off, drove round it with the box on its left, and
    //! never had its west corner in view (0.74 m ahead at most, inside the
    //! blind 0.77 m); the body passed that corner at 1-3 mm.
    int mark_doubt_behind_short_blue(HistogramGrid& grid, const HistogramGrid& floor, const HistogramGrid& sonar,
                                     const SonarSample* samples, int sample_count, double depth_m, double round_m,
                                     uint8_t level, double camera_x_m, double camera_y_m, double keep_clear_m);

    //! A beam passes over a cell when its axis runs within this of the
    //! cell's centre (of the cone's 7.5 deg half angle): a tall face near the
    //! cone's edge may go unanswered (a smooth one at a slant sends its echo
    //! away), so only near its axis does a beam's reach say the cell is
    //! empty at the ring's height. Measured (best, 100 fields, five
    //! simulation seeds, the doubt 0.5 m deep): with the whole cone the
    //! fields, whose walls are all tall, lost 19 of 454 ways; at 3 deg 4
    //! (and none at the default depth, 0.25 m).
    static constexpr double kPassedOverAxis_rad = 3.0 * 3.14159265358979323846 / 180.0;
    //! ... and its echo lies beyond the cell's centre by more than this: the
    //! echo's own cell and the next (a range read off a reflector anywhere
    //! in its cell).
    static constexpr double kPassedOverMargin_m = 0.2;

private:
    int last_size_ = 0;  // the square of the last add_frame()
    int last_low_ix_ = 0;
    int last_low_iy_ = 0;
    //! Per cell of the last square: 1 when add_frame() found it blue.
    uint8_t blue_[kMaxVisionWindowCells * kMaxVisionWindowCells] = {};
    //! The part of the last square outside which no cell is blue (the whole
    //! square, or the box of the cells holding a point; empty: x1 < x0).
    int box_x0_ = 0, box_x1_ = -1, box_y0_ = 0, box_y1_ = -1;
    //! Per cell of the last square: 1 when clear_floor() found its centre
    //! inside the camera's view (seen this frame, blue or bare).
    uint8_t in_view_[kMaxVisionWindowCells * kMaxVisionWindowCells] = {};
};

}  // namespace nav
}  // namespace app
