// The robot's pose from the tape lines: see tape_pose.hpp.
#include "localization/tape_pose.hpp"

#include <cmath>

namespace app {
namespace localization {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2.0;

}  // namespace

double wrap_pi(double angle_rad) {
    double wrapped = std::fmod(angle_rad, 2.0 * kPi);
    if (wrapped <= -kPi) {
        wrapped += 2.0 * kPi;
    } else if (wrapped > kPi) {
        wrapped -= 2.0 * kPi;
    }
    return wrapped;
}

const char* tape_pose_error_text(TapePoseError error) {
    switch (error) {
        case TapePoseError::none: return "none";
        case TapePoseError::not_orthogonal: return "lines not orthogonal";
        case TapePoseError::swapped: return "red and green lines in the wrong order";
        case TapePoseError::outside_square: return "pose outside the tape square";
    }
    return "unknown";
}

TapePoseResult pose_from_tapes(const Line& green, const Line& red, double mcp_m, double orthogonal_tolerance_rad) {
    TapePoseResult result{{0.0, 0.0, 0.0}, TapePoseError::none, 0.0};
    // The red normal should be the green one turned by -90 degrees.
    const double red_minus_green = wrap_pi(red.theta_rad - green.theta_rad);
    result.orthogonality_error_rad = std::fabs(red_minus_green + kHalfPi);
    if (std::fabs(std::fabs(red_minus_green) - kHalfPi) > orthogonal_tolerance_rad) {
        result.error = TapePoseError::not_orthogonal;
        return result;
    }
    if (red_minus_green > 0.0) {
        result.error = TapePoseError::swapped;
        return result;
    }
    // Eq. 4.5 at the image: psi = -pi/2 - theta_G. The red line says
    // psi = pi - theta_R; average the two so both lines' angles count.
    const double psi_from_green = -kHalfPi - green.theta_rad;
    const double psi_from_red = kPi - red.theta_rad;
    const double psi = psi_from_green + 0.5 * wrap_pi(psi_from_red - psi_from_green);
    // Eqs. 4.6-4.7 in this frame (see the header).
    result.pose.x_m = red.rho_m + mcp_m * std::cos(red.theta_rad);
    result.pose.y_m = green.rho_m + mcp_m * std::cos(green.theta_rad);
    result.pose.theta_rad = wrap_pi(psi);
    if (result.pose.x_m <= 0.0 || result.pose.y_m <= 0.0) {
        result.error = TapePoseError::outside_square;
    }
    return result;
}

Pose2 tape_to_world(const Pose2& tape_pose, const Pose2& tape_frame_in_world) {
    const double c = std::cos(tape_frame_in_world.theta_rad);
    const double s = std::sin(tape_frame_in_world.theta_rad);
    return Pose2{tape_frame_in_world.x_m + c * tape_pose.x_m - s * tape_pose.y_m,
                 tape_frame_in_world.y_m + s * tape_pose.x_m + c * tape_pose.y_m,
                 wrap_pi(tape_frame_in_world.theta_rad + tape_pose.theta_rad)};
}

Pose2 carry_odometry(const Pose2& world_at_fix, const Pose2& odometry_at_fix, const Pose2& odometry_now) {
    // Eq. 4.8: the odometry frame turned onto the world by the difference of
    // the headings at the fix (the thesis' 3 pi / 2 - theta_offset - theta_G).
    const double rotation = world_at_fix.theta_rad - odometry_at_fix.theta_rad;
    const double c = std::cos(rotation);
    const double s = std::sin(rotation);
    const double dx = odometry_now.x_m - odometry_at_fix.x_m;
    const double dy = odometry_now.y_m - odometry_at_fix.y_m;
    return Pose2{world_at_fix.x_m + c * dx - s * dy, world_at_fix.y_m + s * dx + c * dy,
                 wrap_pi(world_at_fix.theta_rad + odometry_now.theta_rad - odometry_at_fix.theta_rad)};
}

}  // namespace localization
}  // namespace app
