//! \file navigator.hpp
//! The navigation core of thesis chapter 5 in one per-cycle call: the two
//! histogram grids (sonar belt, camera), the two VFH controllers, their
//! fusion (section 5.3.3) and the navigation law (eq. 5.2) with the speed
//! profile of section 5.5.
//!
//! Fusion: "The absolute value of the difference between each of these
//! steering angles and theta_t* is calculated and the VFH controller
//! corresponding to the larger result takes over and its steering angle is
//! used as the theta* in equation (5.2)." Both controllers run every cycle;
//! which one steered is reported (none when both steer at theta_t*, the
//! thesis' "no obstacle" case; an exact tie of non-zero deviations goes to
//! sonar). A disabled controller (the thesis ran each one alone in its first
//! two experiments) is not run and never steers.
//!
//! Not in the thesis: when an enabled controller finds no free sector at
//! all, the navigator commands v = 0 and omega = 0 and says `blocked`.
//!
//! Per cycle the firmware calls step() with the pose, the goal, this cycle's
//! sonar readings (world-frame SonarSamples) and, when a frame was processed,
//! its blue floor points; it commands output.v_mps and output.omega_radps.
#pragma once

#include <cstdint>

#include "nav/blue_cells.hpp"
#include "nav/histogram_grid.hpp"
#include "nav/law.hpp"
#include "nav/mover_tracker.hpp"
#include "nav/planner.hpp"
#include "nav/vfh.hpp"

namespace app {
namespace nav {

enum class Controller : uint8_t { none, sonar, vision };

//! Which of the stuck rules (NavigatorConfig::stuck_after_cycles,
//! no_progress_cycles) ended the navigation; none while it goes on.
enum class StuckRule : uint8_t { none, no_path, no_progress };

const char* controller_text(Controller controller);

struct NavigatorConfig {
    LawConfig law;
    GridConfig sonar_grid;
    GridConfig vision_grid;
    SonarGridConfig sonar;
    VisionGridConfig vision;
    VfhConfig sonar_vfh;   //!< threshold 70,000 (section 5.5)
    VfhConfig vision_vfh;  //!< threshold 40,000 (section 5.5)
    bool sonar_enabled = true;
    bool vision_enabled = true;
    //! Option beyond the thesis (off: the thesis' method): obstacles farther
    //! than the goal plus the robot's radius do not count (Vfh::set_distance_limit).
    bool ignore_beyond_goal = false;
    double goal_margin_m = 0.26;

    // ---- Speed options (the thesis' future work; off by default) ----
    //! VFH's speed law: v x (1 - min(h_c, h_m) / h_m), h_c the smoothed
    //! density on the current heading, h_m the controller's threshold (the
    //! larger ratio of the two controllers counts).
    bool slow_near_obstacles = false;
    //! v x (1 - |omega| / max_omega).
    bool slow_when_turning = false;
    //! Neither reduction goes below this fraction of the goal speed, so the
    //! robot never stalls in front of an obstacle it is turning away from.
    double min_speed_fraction = 0.2;

    // ---- Beyond the thesis (issue 8; off by default) ----
    //! The camera's bare floor clears the vision grid and tells the relaxed
    //! plan which sonar cells it may cross (VisionGridUpdater::clear_floor);
    //! needs the footprint (the firmware projects the image's corners).
    bool camera_clears_floor = false;
    CameraFootprint camera_footprint{};
    //! With camera_clears_floor: cells this near a blue cell of the frame,
    //! unseen this frame and never seen bare, are obstacles in doubt
    //! (VisionGridUpdater::mark_doubt_beside_blue); 0 is off. Not the
    //! robot's own cells (within robot_radius_m of its centre).
    double camera_doubt_m = 0.0;
    //! With camera_clears_floor and the sonar: the cells this far behind a
    //! short blue cell of the frame, on the ray from the camera, unseen this
    //! frame and never seen bare, are obstacles in doubt too
    //! (VisionGridUpdater::mark_doubt_behind_short_blue); 0 is off.
    double camera_doubt_depth_m = 0.0;
    //! ... and the cells this near such a cell, likewise, wherever they lie
    //! (beyond the view's far edge too); 0 is off.
    double camera_doubt_short_m = 0.0;
    double robot_radius_m = 0.26;
    //! Nothing stands where the robot stands: every cycle, the sonar and
    //! camera cells whose centre is nearer than this to the robot's centre
    //! are emptied (0 is off). A cell wholly under the body has its centre
    //! within the radius less the half-diagonal of a cell (0.26 - 0.07 m);
    //! best's 0.18 leaves a centimetre for the pose's error. A phantom echo
    //! mapped there from afar otherwise stays, and with the plan's 0.36 m
    //! lethal radius walls the robot in where it stands.
    double clear_under_body_m = 0.0;
    //! Option (issue 8 item 3): one blocked mask for both controllers, a
    //! sector blocked when either's is (fuse_densities()), steered by the
    //! sonar controller's rule (its cost_selection and s_max), instead of
    //! the thesis' larger-deviation choice between two steering angles.
    bool fuse_densities = false;
    //! Follow a global plan on the fused grids (planner.hpp): theta_t* becomes
    //! the direction of the plan's waypoint instead of the goal's.
    bool use_planner = false;
    PlannerConfig planner;
    //! With the planner: true, the VFH controllers steer towards the
    //! waypoint (and may deviate from it); false, the waypoint is theta*.
    bool vfh_follows_plan = true;
    //! Re-plan every this many cycles (1: every cycle); between, the robot
    //! follows the last plan from where it is (after a failed plan it stands
    //! and turns as the stuck rules say). The safety layer runs every cycle.
    int plan_period_cycles = 1;
    //! No path, even relaxed, for this many cycles in a row, or no progress
    //! (the distance to the goal no better by progress_m) for
    //! no_progress_cycles: `stuck` (the robot stops).
    int stuck_after_cycles = 100;
    int no_progress_cycles = 600;
    double progress_m = 0.25;
    //! The safety layer under every controller: the free distance straight
    //! ahead within the robot's width (both grids, the planner's thresholds)
    //! caps v so that the robot can stop min_clearance_m short of it at
    //! brake_decel_mps2; more than turn_in_place_rad off the steering angle
    //! the robot turns on the spot (a round synchro-drive body sweeps nothing
    //! turning), and in between v falls with the cosine of the error.
    bool safety_layer = false;
    //! The body's radius for the layer: 0.26 m and half a cell's diagonal
    //! (an obstacle can be anywhere in its cell).
    double safety_radius_m = 0.33;
    double min_clearance_m = 0.10;
    //! Cells between squeeze_radius_m and safety_radius_m of the line ahead
    //! slow the robot to squeeze_speed_mps instead of stopping it: the cell
    //! model is conservative by up to half a cell's diagonal, and a doorway
    //! a few centimetres off the plan's line must not deadlock the robot.
    double squeeze_radius_m = 0.30;
    double squeeze_speed_mps = 0.10;
    //! The relaxed plan may cross the sonar cells the camera saw bare, but
    //! the camera sees only blue: a plain wall's floor looks bare too, and a
    //! relaxed plan through a room's wall held the robot facing it until it
    //! was declared stuck. With the planner, a robot the layer has held still
    //! for held_cycles cycles while facing its way remembers the sonar cells
    //! that hold it (the last kMaxHeldCells of them) as not floor, whatever
    //! the camera says, and as confirmed (at least the certainty a relaxed
    //! plan leaves alone, PlannerConfig::relaxed_unseen_below), and plans
    //! again at once. 0 is off.
    int held_cycles = 0;
    //! Option (off: the thesis projects a frame from the pose of the cycle
    //! that uses it): the firmware projects a frame's blue pixels from the
    //! pose at the frame's timestamp, carried from the odometry's by its
    //! speeds (frame_pose()). Turning at 1.5 rad/s, the odometry's and the
    //! frame's times 40 ms apart put a base 2.5 m off 15 cm to the side.
    bool pose_at_frame_time = false;
    double brake_decel_mps2 = 0.3;
    double turn_in_place_rad = 0.9;
    //! With the safety layer: a turn on the spot waits while the base may
    //! still be coasting faster than this (its speed estimated from the
    //! commands, falling at brake_decel_mps2), and the robot brakes
    //! straight: the layer's cap makes a stop along the heading clear, but a
    //! turn while it coasts curves the way into what lies beside it (from
    //! 0.95 m/s the base coasts about 0.9 m). Not while a blue base is seen
    //! moving: turning away from one matters more. 0 is off.
    double turn_only_below_mps = 0.0;
    //! Speed that adapts to clearance (the thesis' future work, section 6):
    //! with the nearest mapped obstacle's cell centre at distance c from the
    //! robot's, v <= slow + (cruise - slow) x clamp((c - near) / (far - near)).
    bool slow_by_clearance = false;
    double clearance_slow_mps = 0.2;
    //! With the safety layer: a relaxed plan (the planner's last resort,
    //! across sonar cells, to look again) is driven no faster than this
    //! (0: no cap).
    double relaxed_plan_mps = 0.0;
    double clearance_near_m = 0.40;
    double clearance_far_m = 1.10;
    //! Obstacles that move (mover_tracker.hpp; horizon_s 0 is off): the way
    //! a blue base seen moving will take over the next horizon_s is an
    //! obstacle for the plan and the safety layer.
    MoverTrackerConfig movers;
    //! The control cycle: how much time each step() is (the task table's 10 Hz).
    double cycle_s = 0.1;

    NavigatorConfig() { vision_vfh.threshold = 40000.0; }
};

struct NavInput {
    Pose2 pose;  //!< world frame
    Point2 goal;
    const SonarSample* sonar;  //!< this cycle's readings (may be null when count is 0)
    int sonar_count;           //!< <= kMaxSonarSamples
    const FloorPoint* blue_points;  //!< the frame's projected blue pixels, world frame
    int blue_count;                 //!< <= kMaxBluePoints
    bool new_frame;                 //!< false: no frame this cycle, the vision grid is not updated
    //! With a frame: the pose it was taken at (NavigatorConfig::
    //! pose_at_frame_time), for the camera's footprint, its bare floor and
    //! its doubt as for its blue points; false: the cycle's pose.
    bool has_frame_pose = false;
    Pose2 frame_pose{};
};

struct NavOutput {
    double v_mps;
    double omega_radps;
    double theta_target_rad;  //!< theta_t*, [0, 2 pi)
    double theta_star_rad;    //!< the steering angle used in eq. 5.2
    Steering sonar;           //!< the sonar controller's steering (theta_t* when disabled)
    Steering vision;
    //! theta_Steer - theta_t* of each controller, in (-pi, pi]: the "Sonar
    //! theta_Steer" and "Vision theta_Steer" traces of Figure 5.17.
    double sonar_deviation_rad;
    double vision_deviation_rad;
    Controller controller;  //!< which controller steered
    double distance_to_goal_m;
    bool arrived;  //!< closer than the stop radius: v = omega = 0
    bool blocked;  //!< an enabled controller has no free sector: v = omega = 0
    int sonar_cells_incremented;
    int vision_cells_incremented;
    bool planned;       //!< use_planner: this cycle's plan reaches the robot
    bool relaxed_plan;  //!< ... only with the sonar's cells made crossable (planner.hpp)
    bool stuck;         //!< use_planner: a stuck rule fired (stuck_rule): v = omega = 0
    StuckRule stuck_rule;  //!< which one (none when !stuck)
    Point2 waypoint;    //!< use_planner and planned: what theta_t* points at
    double free_ahead_m;  //!< safety_layer: the free distance straight ahead (capped at 2 m)
    double nearest_obstacle_m;  //!< safety_layer: the nearest mapped cell's centre (capped at 2 m)
};

//! The fusion rule of section 5.3.3 (see the header). Writes theta* and
//! returns the controller that takes over.
Controller fuse_steering(const Steering& sonar, bool sonar_enabled, const Steering& vision, bool vision_enabled,
                         double target_rad, double* theta_star_rad);

//! The fusion option beyond the thesis (NavigatorConfig::fuse_densities):
//! a sector is blocked when either controller's smoothed density, over its
//! own threshold, reaches 1 (the per-sector maximum of the normalised
//! densities; each controller's hysteresis and mask included: its
//! steering_sectors()); the steering rule (`cost`: VFH+'s direction cost
//! with `previous_rad`, else the thesis' nearest valley) runs on that one
//! mask. Writes the steering; returns the controller whose normalised
//! density in the target's sector is the larger (none when the target's
//! sector is free), for the telemetry's "which controller steered".
Controller fuse_densities(const Vfh& sonar, const Vfh& vision, double target_rad, double heading_rad,
                          double previous_rad, bool cost, Steering* fused);

//! The pose a frame was taken at (NavigatorConfig::pose_at_frame_time): the
//! odometry's pose, at its own time, carried along by its speeds to the
//! frame's (`shift_s` = frame time - odometry time; negative: before),
//! straight ahead at v and turned at omega; a shift beyond +-0.2 s (a stale
//! stamp) counts as 0.2 s, so a stale stamp cannot throw the view far off.
Pose2 frame_pose(const Pose2& odometry_pose, double v_mps, double omega_radps, double shift_s);

//! The cells remembered as holding the robot (NavigatorConfig::held_cycles).
constexpr int kMaxHeldCells = 128;

class Navigator {
public:
    Navigator();

    void configure(const NavigatorConfig& config);
    const NavigatorConfig& config() const { return config_; }

    //! Clears both grids and both controllers' state.
    void reset();

    NavOutput step(const NavInput& input);
    //! step()'s first part, for a caller with other work before the rest:
    //! the grids recentred on `pose` and the cycle's sonar readings folded
    //! in. The step() that follows, with the same pose and readings, does
    //! not do it again. (The firmware takes the sonar before it reads the
    //! camera's frame: in the simulator the band helper draws the frame
    //! meanwhile.)
    void take_sonar(const Pose2& pose, const SonarSample* samples, int count);

    HistogramGrid& sonar_grid() { return sonar_grid_; }
    HistogramGrid& vision_grid() { return vision_grid_; }
    const Vfh& sonar_vfh() const { return sonar_vfh_; }
    const Vfh& vision_vfh() const { return vision_vfh_; }
    const Planner& planner() const { return planner_; }
    //! The cells the last step() marked as a mover's way (0: none moving).
    int predicted_cells() const { return predicted_cells_; }
    HistogramGrid& floor_grid() { return floor_grid_; }
    //! held_cycles: how many cells are remembered as holding the robot.
    int held_cell_count() const { return held_count_; }

private:
    //! The free distance straight ahead (see safety_layer) for the safety
    //! and the squeeze radius, and the nearest mapped obstacle's distance in
    //! the active window (all capped at 2 m), in one pass.
    void clearance_ahead(const Pose2& pose, const HistogramGrid& vision, double* free_m, double* squeeze_free_m,
                         double* nearest_m) const;

    NavigatorConfig config_;
    HistogramGrid sonar_grid_;
    HistogramGrid vision_grid_;
    HistogramGrid floor_grid_;  //!< frames the camera saw each cell bare (camera_clears_floor)
    //! The frame's blue points per cell, for the tracker and the vision grid.
    BlueCellCounts blue_counts_;
    VisionGridUpdater vision_updater_;
    Vfh sonar_vfh_;
    Vfh vision_vfh_;
    Planner planner_;
    MoverTracker mover_tracker_;
    //! The vision grid with the movers' ways marked (movers.horizon_s > 0 and
    //! a mover moving): what the plan and the safety layer read then.
    HistogramGrid predicted_vision_;
    int predicted_cells_ = 0;
    int no_path_cycles_ = 0;
    int cycles_since_plan_ = 0;
    bool have_planned_ = false;  // since reset(): the first cycle plans at once
    // take_sonar() ran for the coming step(): at this pose, with this many
    // readings, which raised this many cells.
    bool sonar_taken_ = false;
    Pose2 sonar_taken_pose_{0.0, 0.0, 0.0};
    int sonar_taken_count_ = 0;
    int sonar_taken_cells_ = 0;
    bool last_planned_ = false;
    bool last_relaxed_ = false;
    //! The base's speed at most, from the commands (turn_only_below_mps).
    double coast_estimate_mps_ = 0.0;
    void note_commanded_speed(double v_mps);
    double last_v_mps_ = 0.0;            // the last command: the mask's turning radius
    double fused_previous_rad_ = -1.0;  // fuse_densities with the cost rule: its previous choice
    int cycles_since_progress_ = 0;
    // held_cycles: how long the layer has held the robot, and the cells that
    // held it (world cells, a ring: the oldest is forgotten first).
    int held_cycles_ = 0;
    int held_ix_[kMaxHeldCells] = {};
    int held_iy_[kMaxHeldCells] = {};
    int held_count_ = 0;
    int held_next_ = 0;
    void remember_blockers(const Pose2& pose);
    void clear_under_body(const Pose2& pose);
    double best_distance_m_ = 1e300;
};

}  // namespace nav
}  // namespace app
