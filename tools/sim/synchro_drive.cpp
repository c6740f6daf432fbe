// The synchro drive: see synchro_drive.hpp.
#include "synchro_drive.hpp"

#include <algorithm>
#include <cmath>

namespace sim {
namespace {

double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// One profile step: move `v` toward `target` by at most `a * dt`.
double approach(double v, double target, double a, double dt) {
    const double dv = a * dt;
    if (target > v) {
        return std::min(target, v + dv);
    }
    return std::max(target, v - dv);
}

int32_t wrap_counts(double counts) {
    // Two's complement wrap of the 64-bit count into 32 bits, as the rFLEX's
    // 32-bit register does.
    const long long whole = std::llround(counts);
    return static_cast<int32_t>(static_cast<uint32_t>(static_cast<unsigned long long>(whole)));
}

}  // namespace

void SynchroDrive::init(const DriveConfig& config, double x_m, double y_m, double heading_rad, uint64_t seed) {
    m_config = config;
    m_rng.seed(seed);
    m_x = x_m;
    m_y = y_m;
    m_heading = heading_rad;
    m_twist = 0.0;
    m_v = m_omega = 0.0;
    m_target_v = m_target_omega = 0.0;
    m_accel = config.default_accel_mps2;
    m_alpha = config.default_alpha_radps2;
    m_distance_counts = m_bearing_counts = 0.0;
    m_braked = true;  // the rFLEX powers up braked (fact sheet 5, 7.7)
}

void SynchroDrive::command_translation(double speed_mps, double accel_mps2) {
    m_target_v = clamp(speed_mps, -m_config.max_speed_mps, m_config.max_speed_mps);
    m_accel = accel_mps2 > 0.0 ? std::min(accel_mps2, m_config.max_accel_mps2) : m_config.default_accel_mps2;
}

void SynchroDrive::command_rotation(double omega_radps, double alpha_radps2) {
    m_target_omega = clamp(omega_radps, -m_config.max_omega_radps, m_config.max_omega_radps);
    m_alpha = alpha_radps2 > 0.0 ? std::min(alpha_radps2, m_config.max_alpha_radps2) : m_config.default_alpha_radps2;
}

void SynchroDrive::halt() {
    m_target_v = 0.0;
    m_target_omega = 0.0;
    m_accel = m_config.max_accel_mps2;
    m_alpha = m_config.max_alpha_radps2;
}

void SynchroDrive::set_defaults() {
    m_target_v = 0.0;
    m_target_omega = 0.0;
    m_accel = m_config.default_accel_mps2;
    m_alpha = m_config.default_alpha_radps2;
}

void SynchroDrive::set_braked(bool braked) {
    m_braked = braked;
    if (braked) {
        m_v = m_omega = 0.0;
        m_target_v = m_target_omega = 0.0;
    }
}

DriveStep SynchroDrive::plan(double dt_s) {
    DriveStep s{};
    const double v0 = m_v, w0 = m_omega;
    if (m_braked) {
        s.new_x_m = m_x;
        s.new_y_m = m_y;
        s.new_heading_rad = m_heading;
        return s;
    }
    s.v_end_mps = approach(v0, m_target_v, m_accel, dt_s);
    s.omega_end_radps = approach(w0, m_target_omega, m_alpha, dt_s);
    // Trapezoid rule: exact for the piecewise-linear speed of the profile.
    s.wheel_distance_m = 0.5 * (v0 + s.v_end_mps) * dt_s;
    s.wheel_rotation_rad = 0.5 * (w0 + s.omega_end_radps) * dt_s;
    double true_d = s.wheel_distance_m;
    double true_r = s.wheel_rotation_rad;
    if (m_config.slip_trans_m_per_sqrt_m > 0.0 && true_d != 0.0) {
        true_d += m_config.slip_trans_m_per_sqrt_m * std::sqrt(std::fabs(s.wheel_distance_m)) * m_rng.normal();
    }
    if (m_config.slip_rot_rad_per_sqrt_rad > 0.0 && s.wheel_rotation_rad != 0.0) {
        true_r += m_config.slip_rot_rad_per_sqrt_rad * std::sqrt(std::fabs(s.wheel_rotation_rad)) * m_rng.normal();
    }
    if (m_config.slip_drift_rad_per_sqrt_m > 0.0 && s.wheel_distance_m != 0.0) {
        true_r += m_config.slip_drift_rad_per_sqrt_m * std::sqrt(std::fabs(s.wheel_distance_m)) * m_rng.normal();
    }
    const double mid = m_heading + 0.5 * true_r;  // midpoint heading for the translation
    if (true_d == 0.0 && m_x != 0.0 && m_y != 0.0) {
        // No translation (turning in place, as while localizing): x + 0 * cos
        // is x exactly for x other than a zero (whose sign the sum could
        // change), so the sine and cosine, a tenth of the step, are skipped.
        s.new_x_m = m_x;
        s.new_y_m = m_y;
    } else {
        s.new_x_m = m_x + true_d * std::cos(mid);
        s.new_y_m = m_y + true_d * std::sin(mid);
    }
    s.new_heading_rad = wrap_angle_rad(m_heading + true_r);
    s.rotation_true_rad = true_r;
    return s;
}

void SynchroDrive::commit(const DriveStep& step, bool translation_blocked) {
    if (m_braked) {
        return;
    }
    if (translation_blocked) {
        // The wheels stall against the obstacle: no distance, and the motion
        // of the enclosure only.
        m_v = 0.0;
        const double r = step.rotation_true_rad;
        m_heading = wrap_angle_rad(m_heading + r);
        m_twist += r;
        m_omega = step.omega_end_radps;
        m_bearing_counts += step.wheel_rotation_rad * m_config.counts_per_rad;
        return;
    }
    m_x = step.new_x_m;
    m_y = step.new_y_m;
    m_heading = step.new_heading_rad;
    m_twist += step.rotation_true_rad;
    m_v = step.v_end_mps;
    m_omega = step.omega_end_radps;
    m_distance_counts += step.wheel_distance_m * m_config.counts_per_m;
    m_bearing_counts += step.wheel_rotation_rad * m_config.counts_per_rad;
}

int32_t SynchroDrive::distance_counts() const { return wrap_counts(m_distance_counts); }
int32_t SynchroDrive::bearing_counts() const { return wrap_counts(m_bearing_counts); }

void SynchroDrive::set_counts(int axis, int32_t counts) {
    if (axis == 0) {
        m_distance_counts = counts;
    } else if (axis == 1) {
        m_bearing_counts = counts;
    }
}

}  // namespace sim
