// The navigation law and the speed profile: see law.hpp.
#include "nav/law.hpp"

#include <cmath>

#include "nav/angles.hpp"

namespace app {
namespace nav {

double thesis_target_direction_rad(double x_m, double y_m, double theta_rad) {
    // Eq. 5.4, quadrant-aware: phi in [0, 2 pi).
    const double phi = wrap_2pi(std::atan2(y_m, x_m));
    // Eq. 5.3, with theta compared in [0, 2 pi) like phi.
    return phi <= wrap_2pi(theta_rad) ? phi + kPi : phi - kPi;
}

double target_direction_rad(const Pose2& pose, const Point2& goal) {
    return wrap_2pi(std::atan2(goal.y_m - pose.y_m, goal.x_m - pose.x_m));
}

double navigation_law_omega_radps(const LawConfig& config, double theta_rad, double theta_star_rad) {
    const double omega = -config.k_w_per_s * angle_diff_rad(theta_rad, theta_star_rad);
    return std::fmax(-config.max_omega_radps, std::fmin(config.max_omega_radps, omega));
}

double goal_speed_mps(const LawConfig& config, double distance_to_goal_m) {
    if (goal_reached(config, distance_to_goal_m)) {
        return 0.0;
    }
    if (distance_to_goal_m < config.slowdown_radius_m) {
        return config.cruise_speed_mps * distance_to_goal_m / config.slowdown_radius_m;
    }
    return config.cruise_speed_mps;
}

bool goal_reached(const LawConfig& config, double distance_to_goal_m) { return distance_to_goal_m < config.stop_radius_m; }

double distance_m(const Pose2& pose, const Point2& goal) { return std::hypot(goal.x_m - pose.x_m, goal.y_m - pose.y_m); }

}  // namespace nav
}  // namespace app
