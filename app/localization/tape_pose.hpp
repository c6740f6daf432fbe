//! \file tape_pose.hpp
//! The robot's pose from the two tape lines (thesis section 4.7, eqs.
//! 4.5-4.8), in the project's conventions (../shared/CONTRACTS.md section 3).
//!
//! Conventions, and where they differ from the thesis' text:
//! - Lines are in the robot frame (x forward, y left, metres), in normal form
//!   about C_P, the floor point below the camera, |MC_P| ahead of the robot
//!   centre M: the points p with n(theta) . (p - C_P) = rho, n = (cos, sin),
//!   rho >= 0. So theta is the direction from C_P to the line's nearest point.
//! - Tape frame: origin where the tapes' centre lines meet, +x along the
//!   green tape, +y along the red tape, the robot inside the square (x, y > 0).
//!   The green tape is the tape frame's x axis, the red tape its y axis.
//! - From C_P the green line lies towards tape -y and the red line towards
//!   tape -x. With psi the robot's heading in the tape frame, R(psi) n_G =
//!   (0, -1), so psi = -pi/2 - theta_G: the thesis' eq. 4.5,
//!   theta_W = theta_odo - theta_offset + (pi/2 - theta_G) + pi, at the
//!   moment of the image. The red normal is then theta_G - pi/2: the two
//!   normals must be 90 degrees apart in that order, which is how a pair
//!   whose colours were swapped is recognised.
//! - The distances: M lies |MC_P| behind C_P, so its distance to a line is
//!   rho + |MC_P| cos(theta). Hence MG = y = rho_G + |MC_P| cos(theta_G) and
//!   MR = x = rho_R + |MC_P| cos(theta_R). The thesis writes eqs. 4.6-4.7 with
//!   sin/cos of theta_G for both because its top view's axes are turned 90
//!   degrees from ours (its theta is measured from the image's column axis);
//!   the two agree once the axes are matched, and this form is the one the
//!   tests check against the simulator's truth.
//! - World: the tape frame's pose in the world comes from the configuration;
//!   odometry displacements after the image are carried into the world with
//!   the rotation of eq. 4.8 (here: the world heading at the image minus the
//!   odometry heading at the image).
#pragma once

namespace app {
namespace localization {

struct Line {
    double theta_rad;  //!< normal direction from C_P, [0, 2 pi)
    double rho_m;      //!< distance from C_P, >= 0
};

struct Pose2 {
    double x_m;
    double y_m;
    double theta_rad;
};

enum class TapePoseError : unsigned char {
    none,
    not_orthogonal,   //!< the normals are not 90 degrees apart (within the tolerance)
    swapped,          //!< red is 90 degrees counterclockwise of green: the colours cannot be right
    outside_square,   //!< the pose has x <= 0 or y <= 0: the robot is not inside the tape square
};

const char* tape_pose_error_text(TapePoseError error);

struct TapePoseResult {
    Pose2 pose;          //!< the robot centre M in the tape frame (valid when error == none)
    TapePoseError error;
    double orthogonality_error_rad;  //!< how far the normals are from exactly 90 degrees apart
};

//! Eqs. 4.5-4.7 in the conventions above. `mcp_m` is |MC_P| (0.27 m);
//! `orthogonal_tolerance_rad` bounds the normals' deviation from 90 degrees.
TapePoseResult pose_from_tapes(const Line& green, const Line& red, double mcp_m, double orthogonal_tolerance_rad);

//! Carries a pose in the tape frame into the world, given the tape frame's
//! pose in the world (its origin and the direction of its +x axis).
Pose2 tape_to_world(const Pose2& tape_pose, const Pose2& tape_frame_in_world);

//! Eq. 4.8: the robot's world pose now, from the world pose fixed at the
//! image and the odometry then and now (odometry frame: x, y, theta).
Pose2 carry_odometry(const Pose2& world_at_fix, const Pose2& odometry_at_fix, const Pose2& odometry_now);

//! Wraps an angle into (-pi, pi].
double wrap_pi(double angle_rad);

}  // namespace localization
}  // namespace app
