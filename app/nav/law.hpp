//! \file law.hpp
//! The equations of motion and the navigation law (thesis sections 5.1-5.2,
//! eqs. 5.1-5.4) and the speed profile of the experiments (section 5.5).
//!
//! Eq. 5.1 is the unicycle the robot is (x' = v cos theta, y' = v sin theta,
//! theta' = omega); this file computes the two inputs v and omega.
//!
//! The target direction theta_t*. Eqs. 5.3-5.4 are written for a goal at the
//! world origin: phi = atan(y / x) in [0, 2 pi) is the direction of the robot
//! seen from the goal (quadrant-aware, i.e. atan2(y, x) wrapped), and the
//! direction from the robot to the goal is the opposite one, phi +/- pi. The
//! case split of eq. 5.3 only picks which of the two equal representatives
//! (they differ by exactly 2 pi) is returned: phi + pi when phi <= theta,
//! phi - pi otherwise. On the circle both are atan2(-y, -x), so for a goal
//! anywhere the same direction is atan2(y_g - y, x_g - x), which is what the
//! navigator uses; thesis_target_direction_rad keeps eq. 5.3 as written and
//! the tests check that the two agree modulo 2 pi.
//!
//! The law, eq. 5.2: omega = -k_w (theta - theta*), with the difference taken
//! on the circle (in (-pi, pi]), so a heading of 359 deg and a steering angle
//! of 1 deg give a 2 deg turn to the left, never a 358 deg one.
#pragma once

namespace app {
namespace nav {

struct Pose2 {
    double x_m;
    double y_m;
    double theta_rad;  //!< heading, CCW from world +x
};

struct Point2 {
    double x_m;
    double y_m;
};

struct LawConfig {
    //! k_w of eq. 5.2: 1.6 s^-1 in every experiment (section 5.5).
    double k_w_per_s = 1.6;
    //! The constant linear speed: 10 cm/s (section 5.5).
    double cruise_speed_mps = 0.10;
    //! Inside this distance of the goal the speed is proportional to the
    //! distance: "within a circle centered at the goal with a radius of 50 cm".
    double slowdown_radius_m = 0.50;
    //! Closer than this the robot stops: "less than 5 cm" (section 5.5).
    double stop_radius_m = 0.05;
    //! |omega| is clamped here. Not from the thesis (at its k_w a 180 deg
    //! error would ask 5 rad/s): the firmware's drive limit, 1.57 rad/s (90 deg/s).
    double max_omega_radps = 1.57;
};

//! Eqs. 5.3-5.4 as written: the goal is the world origin, (x, y) the robot.
double thesis_target_direction_rad(double x_m, double y_m, double theta_rad);

//! theta_t* for a goal anywhere: the direction from the robot to the goal,
//! in [0, 2 pi) (equal to eq. 5.3 modulo 2 pi; see the header comment).
double target_direction_rad(const Pose2& pose, const Point2& goal);

//! Eq. 5.2 on the circle, clamped to +/- max_omega_radps.
double navigation_law_omega_radps(const LawConfig& config, double theta_rad, double theta_star_rad);

//! The speed profile of section 5.5: cruise speed, proportional to the
//! distance inside slowdown_radius_m, zero inside stop_radius_m.
double goal_speed_mps(const LawConfig& config, double distance_to_goal_m);

//! True when the goal is reached (closer than stop_radius_m).
bool goal_reached(const LawConfig& config, double distance_to_goal_m);

double distance_m(const Pose2& pose, const Point2& goal);

}  // namespace nav
}  // namespace app
