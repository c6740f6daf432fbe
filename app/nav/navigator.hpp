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

#include "nav/histogram_grid.hpp"
#include "nav/law.hpp"
#include "nav/vfh.hpp"

namespace app {
namespace nav {

enum class Controller : uint8_t { none, sonar, vision };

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
};

//! The fusion rule of section 5.3.3 (see the header). Writes theta* and
//! returns the controller that takes over.
Controller fuse_steering(const Steering& sonar, bool sonar_enabled, const Steering& vision, bool vision_enabled,
                         double target_rad, double* theta_star_rad);

class Navigator {
public:
    Navigator();

    void configure(const NavigatorConfig& config);
    const NavigatorConfig& config() const { return config_; }

    //! Clears both grids and both controllers' state.
    void reset();

    NavOutput step(const NavInput& input);

    HistogramGrid& sonar_grid() { return sonar_grid_; }
    HistogramGrid& vision_grid() { return vision_grid_; }
    const Vfh& sonar_vfh() const { return sonar_vfh_; }
    const Vfh& vision_vfh() const { return vision_vfh_; }

private:
    NavigatorConfig config_;
    HistogramGrid sonar_grid_;
    HistogramGrid vision_grid_;
    VisionGridUpdater vision_updater_;
    Vfh sonar_vfh_;
    Vfh vision_vfh_;
};

}  // namespace nav
}  // namespace app
