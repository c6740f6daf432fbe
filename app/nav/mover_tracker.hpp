//! \file mover_tracker.hpp
//! Obstacles that move (issue 8 item 6; the thesis' future work, section
//! 6): where a blue base the camera sees is going, so that the plan passes
//! behind it rather than into its way.
//!
//! Why it is needed. A histogram grid remembers where a mover has been:
//! its trail stays until the sonar's beams or the camera's bare floor clear
//! it, and the side it is heading for looks free. The plan then takes the
//! robot round the mover's front, into its way (measured, tools/
//! mover_sweep.py: every collision of the crossing sweep was the robot
//! passing on the side the mover was heading for).
//!
//! What it does, once a frame (observe()):
//! - the frame's blue floor points, counted into 10 cm cells once for the
//!   tracker and the vision grid (BlueCellCounts), are read in a 6.4 m
//!   square round the robot; a cell is blue by the vision grid's own
//!   rules (more points than VisionGridConfig::min_points_exclusive, spread
//!   at least its min_spread_m across it: a sliver of a static base's face on
//!   a cell border, growing as the robot nears, is not a leading edge);
//! - 8-connected blue cells make a blob: its centroid (of the points), its
//!   extent, and how many of its cells are *fresh*: blue now, without a
//!   single blue point in the last frame, well inside the last frame's
//!   view, and not held by the vision grid (observe()'s `mapped`). A static
//!   base seen again lands where it was (its edge cells
//!   grow and shrink as the view moves, but keep some points); a base that
//!   moved lands on floor the camera saw bare a frame ago, at its leading
//!   edge;
//! - its velocity: the shift of its points' centroid between the last
//!   frame and this one, both taken over only the cells round it that lie
//!   well inside both views, so that the view's own motion moves neither
//!   (a base half out of view would seem to move with the view's edge);
//!   where too little of it lies in both views, the step of its whole
//!   centroid since the track last saw it;
//! - each blob is matched to the nearest track within kMatchRadius_m of
//!   where that track was predicted to be; an unmatched blob starts one.
//!   A track's velocity follows the measurements (kVelocityGain);
//! - a track is *moving* once its fresh cells, older ones weighing less,
//!   add up to kMovingEvidence, and its speed is at least min_speed_mps.
//! A track not seen for kLostAfter_s is forgotten; until then it is carried
//! along at its velocity (a mover beside the robot is out of the camera's
//! narrow view, and that is where it is most dangerous).
//!
//! stamp() marks, for every moving track, the cells its disc sweeps over
//! the next horizon_s seconds into a copy of the vision grid (at the grid's
//! maximum certainty), which the planner and the safety layer then read:
//! the plan passes behind the mover or waits, and the layer stops the robot
//! short of its way. The way is at least as long as at kLeastWaySpeed_mps:
//! where the view cuts a base, the part seen moves less than the base, so
//! the measured speed is low (by up to half); its direction is not.
//!
//! Measured (tools/mover_sweep.py, 64 crossings of a person-sized blue
//! cylinder, best): 37 reached and 27 collisions without it; 52 and 12 with
//! horizon_s 5 (4: 49 and 15; 3: 47 and 17; more than 5 changes nothing,
//! the way is at most kMaxStampSteps long). The misses left are mostly the
//! crossings at 1.2 m/s, faster than the robot.
//!
//! Memory: fixed (the last frame's cell counts, the labels and flood queue
//! of the square, 16 tracks, 32 blobs a frame: 28 KB; this frame's counts
//! are the caller's); bounded: one flood over the square a frame.
#pragma once

#include <cstdint>

#include "nav/blue_cells.hpp"
#include "nav/histogram_grid.hpp"

namespace app {
namespace nav {

struct MoverTrackerConfig {
    //! The predicted way's length in time (0: the tracker is off; best: 5).
    double horizon_s = 0.0;
    //! Slower than this, a blob is a base seen from another place (the
    //! centroid of its seen part wanders by a few cm a frame), not a mover.
    double min_speed_mps = 0.15;
    //! Blobs larger than this across are walls or clusters of bases, not
    //! one mover: not tracked (a person or a cart is under a metre).
    double max_size_m = 1.0;
};

constexpr int kMoverSquareCells = 64;  //!< the square round the robot the tracker looks in: 6.4 m
constexpr int kMaxMoverTracks = 16;

struct MoverTrack {
    double x_m, y_m;         //!< the centroid of the blob last seen, carried along since
    double vx_mps, vy_mps;   //!< smoothed velocity
    double radius_m;         //!< half the blob's extent across (at least a cell)
    double unseen_s;         //!< time since the blob was last seen
    double evidence;         //!< fresh cells seen, decaying (see the .cpp)
    bool active;
};

class MoverTracker {
public:
    //! `blue_rule`: the vision grid's own configuration, whose rule for a
    //! blue cell (min_points_exclusive, min_spread_m) the tracker follows.
    void configure(const MoverTrackerConfig& config, const VisionGridConfig& blue_rule);
    const MoverTrackerConfig& config() const { return config_; }
    void reset();

    //! One frame's blue points (world frame), counted into `counts` round
    //! the camera's cell (BlueCellCounts::count: the largest square, with
    //! the points' cells, and their extents for a spread rule), dt_s after the last call
    //! (observe() or coast()), seen from the camera at (robot_x_m, robot_y_m,
    //! heading_rad), which centres the square the tracker looks in.
    //! `footprint` is the camera's view on the floor (robot frame), placed
    //! at this frame's camera pose and the last's: a fresh cell lies well
    //! inside the last view, and a velocity is measured over the cells well
    //! inside both (see the header).
    //! `mapped` (may be null): the vision grid before the frame went in; a
    //! cell it holds at all (certainty above 0) is not fresh.
    void observe(const BlueCellCounts& counts, const FloorPoint* blue, int count, double dt_s, double robot_x_m,
                 double robot_y_m, double heading_rad, const CameraFootprint& footprint,
                 const HistogramGrid* mapped = nullptr);
    //! Carries the tracks along dt_s without a frame (cycles without one).
    void coast(double dt_s);

    //! Moving tracks now.
    int moving_count() const;
    //! Marks every moving track's way over horizon_s into `grid` at
    //! `certainty`, except the cells within keep_clear_m of the robot's
    //! centre (the plan starts there). Returns the cells marked.
    int stamp(HistogramGrid* grid, uint8_t certainty, double robot_x_m, double robot_y_m, double keep_clear_m) const;

    const MoverTrack& track(int k) const { return tracks_[k]; }

private:
    struct Blob {
        double x_m, y_m;
        double size_m;
        int fresh_cells;
        bool has_velocity;  //!< measured this frame (see the .cpp)
        double vx_mps, vy_mps;
    };
    int find_blobs(const BlueCellCounts& counts, const FloorPoint* blue, int count, double dt_s, double robot_x_m,
                   double robot_y_m, double heading_rad, const CameraFootprint& footprint,
                   const HistogramGrid* mapped);

    bool moving(const MoverTrack& track) const;
    uint16_t previous_points(int ix, int iy) const;  // the last frame's count of a world cell

    MoverTrackerConfig config_;
    int min_points_exclusive_ = 5;  // the blue rule (configure())
    double min_spread_m_ = 0.0;
    bool have_previous_ = false;  // the last frame's camera pose, for its view
    double previous_x_m_ = 0.0, previous_y_m_ = 0.0, previous_heading_rad_ = 0.0;
    MoverTrack tracks_[kMaxMoverTracks] = {};
    // The per-frame scratch below is written before it is read (find_blobs()
    // clears its labels; the last frame's counts are read only
    // after a first frame, have_previous_), so it carries no initialiser: in
    // the firmware's static navigator a zeroing constructor would touch its
    // 28 KB of pages at start for nothing.
    static constexpr int kMaxBlobs = 32;
    Blob blobs_[kMaxBlobs];
    // Indexed as the counts' square (BlueCellCounts::index), whose last
    // column and row the tracker leaves out.
    int16_t label_[BlueCellCounts::kSquareCellCount];
    int16_t queue_[kMoverSquareCells * kMoverSquareCells];  // the cells of one blob, each once
    uint16_t previous_points_[BlueCellCounts::kSquareCellCount];
    int previous_ox_ = 0, previous_oy_ = 0;
    double sum_x_[kMaxBlobs];
    double sum_y_[kMaxBlobs];
    int blob_points_[kMaxBlobs];
};

}  // namespace nav
}  // namespace app
