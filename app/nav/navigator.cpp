// The navigation core: see navigator.hpp.
#include "nav/navigator.hpp"

#include <cmath>

#include "hal/assert.hpp"
#include "nav/angles.hpp"

namespace app {
namespace nav {

const char* controller_text(Controller controller) {
    switch (controller) {
        case Controller::none: return "none";
        case Controller::sonar: return "sonar";
        case Controller::vision: return "vision";
    }
    return "unknown";
}

Controller fuse_steering(const Steering& sonar, bool sonar_enabled, const Steering& vision, bool vision_enabled,
                         double target_rad, double* theta_star_rad) {
    const double sonar_dev = sonar_enabled ? std::fabs(angle_diff_rad(sonar.theta_star_rad, target_rad)) : 0.0;
    const double vision_dev = vision_enabled ? std::fabs(angle_diff_rad(vision.theta_star_rad, target_rad)) : 0.0;
    *theta_star_rad = wrap_2pi(target_rad);
    if (sonar_dev == 0.0 && vision_dev == 0.0) {
        return Controller::none;
    }
    if (vision_dev > sonar_dev) {
        *theta_star_rad = vision.theta_star_rad;
        return Controller::vision;
    }
    *theta_star_rad = sonar.theta_star_rad;
    return Controller::sonar;
}

Navigator::Navigator() { configure(NavigatorConfig{}); }

void Navigator::configure(const NavigatorConfig& config) {
    config_ = config;
    sonar_grid_.configure(config.sonar_grid);
    vision_grid_.configure(config.vision_grid);
    sonar_vfh_.configure(config.sonar_vfh);
    vision_vfh_.configure(config.vision_vfh);
    reset();
}

void Navigator::reset() {
    sonar_grid_.clear();
    vision_grid_.clear();
    sonar_vfh_.reset();
    vision_vfh_.reset();
}

namespace {

Steering steering_at_target(double target_rad) {
    return Steering{target_rad, SteerKind::target_free, sector_of(target_rad), Valley{0, 0}, -1};
}

}  // namespace

NavOutput Navigator::step(const NavInput& input) {
    NavOutput out{};
    const Pose2& pose = input.pose;
    // The grids move with the robot; then this cycle's readings go in.
    sonar_grid_.recenter(pose.x_m, pose.y_m);
    vision_grid_.recenter(pose.x_m, pose.y_m);
    out.sonar_cells_incremented = add_sonar_readings(sonar_grid_, config_.sonar, input.sonar, input.sonar_count);
    if (input.new_frame) {
        out.vision_cells_incremented = vision_updater_.add_frame(vision_grid_, config_.vision, pose.x_m, pose.y_m,
                                                                 input.blue_points, input.blue_count);
    }

    out.theta_target_rad = target_direction_rad(pose, input.goal);
    out.distance_to_goal_m = distance_m(pose, input.goal);
    if (config_.ignore_beyond_goal) {
        const double limit_m = std::hypot(input.goal.x_m - pose.x_m, input.goal.y_m - pose.y_m) + config_.goal_margin_m;
        sonar_vfh_.set_distance_limit(limit_m);
        vision_vfh_.set_distance_limit(limit_m);
    }
    out.sonar = config_.sonar_enabled
                    ? sonar_vfh_.update(sonar_grid_, pose.x_m, pose.y_m, pose.theta_rad, out.theta_target_rad)
                    : steering_at_target(out.theta_target_rad);
    out.vision = config_.vision_enabled
                     ? vision_vfh_.update(vision_grid_, pose.x_m, pose.y_m, pose.theta_rad, out.theta_target_rad)
                     : steering_at_target(out.theta_target_rad);
    out.sonar_deviation_rad = angle_diff_rad(out.sonar.theta_star_rad, out.theta_target_rad);
    out.vision_deviation_rad = angle_diff_rad(out.vision.theta_star_rad, out.theta_target_rad);
    out.controller = fuse_steering(out.sonar, config_.sonar_enabled, out.vision, config_.vision_enabled,
                                   out.theta_target_rad, &out.theta_star_rad);

    out.arrived = goal_reached(config_.law, out.distance_to_goal_m);
    out.blocked = (config_.sonar_enabled && out.sonar.kind == SteerKind::blocked) ||
                  (config_.vision_enabled && out.vision.kind == SteerKind::blocked);
    if (out.arrived || out.blocked) {
        out.v_mps = 0.0;
        out.omega_radps = 0.0;
        return out;
    }
    out.omega_radps = navigation_law_omega_radps(config_.law, pose.theta_rad, out.theta_star_rad);
    double v = goal_speed_mps(config_.law, out.distance_to_goal_m);
    const double floor_fraction = config_.min_speed_fraction;
    if (config_.slow_near_obstacles) {
        // VFH's V' = V (1 - min(h_c, h_m) / h_m), h_m the threshold.
        double ratio = 0.0;
        if (config_.sonar_enabled) {
            ratio = std::fmax(ratio, sonar_vfh_.density_at(pose.theta_rad) / config_.sonar_vfh.threshold);
        }
        if (config_.vision_enabled) {
            ratio = std::fmax(ratio, vision_vfh_.density_at(pose.theta_rad) / config_.vision_vfh.threshold);
        }
        v *= std::fmax(floor_fraction, 1.0 - std::fmin(1.0, ratio));
    }
    if (config_.slow_when_turning && config_.law.max_omega_radps > 0.0) {
        v *= std::fmax(floor_fraction, 1.0 - std::fabs(out.omega_radps) / config_.law.max_omega_radps);
    }
    out.v_mps = v;
    return out;
}

}  // namespace nav
}  // namespace app
