// The self-localization behaviour: see self_localization.hpp.
#include "localization/self_localization.hpp"

#include <cmath>

namespace app {
namespace localization {

const char* localization_state_name(LocalizationState state) {
    switch (state) {
        case LocalizationState::idle: return "idle";
        case LocalizationState::revolving: return "revolving";
        case LocalizationState::returning: return "returning";
        case LocalizationState::settling: return "settling";
        case LocalizationState::fixing: return "fixing";
        case LocalizationState::done: return "done";
        case LocalizationState::failed: return "failed";
    }
    return "unknown";
}

bool both_tapes_in_view(const ColorCounts& counts, const SelfLocalizationConfig& config) {
    // Condition 4.3: enough of each tape in view.
    if (counts.red_pixels <= config.red_threshold_pixels || counts.green_pixels <= config.green_threshold_pixels) {
        return false;
    }
    // Condition 4.4: 1 / RG_th <= red / green <= RG_th.
    const double ratio = static_cast<double>(counts.red_pixels) / static_cast<double>(counts.green_pixels);
    return ratio >= 1.0 / config.red_green_ratio && ratio <= config.red_green_ratio;
}

SelfLocalization::SelfLocalization(const SelfLocalizationConfig& config)
    : m_config(config),
      m_state(LocalizationState::idle),
      m_reason("-"),
      m_last_theta_rad(0.0),
      m_rotated_rad(0.0),
      m_last_frame_us(0),
      m_stopped_since_us(0),
      m_settle_started_us(0),
      m_fix_after_us(0),
      m_frames_counted(0),
      m_fix_attempts(0),
      m_best_pixels(0),
      m_best_theta_rad(0.0),
      m_commanded_omega_radps(0.0),
      m_tape_pose{0.0, 0.0, 0.0},
      m_theta_offset_rad(0.0) {}

void SelfLocalization::start(uint64_t now_us, double odometry_theta_rad) {
    m_state = LocalizationState::revolving;
    m_reason = "-";
    m_last_theta_rad = odometry_theta_rad;
    m_rotated_rad = 0.0;
    m_last_frame_us = now_us;  // the frame timeout runs from the start
    m_stopped_since_us = 0;
    m_frames_counted = 0;
    m_fix_attempts = 0;
    m_best_pixels = 0;
    m_best_theta_rad = odometry_theta_rad;
    m_commanded_omega_radps = m_config.revolve_omega_radps;
}

void SelfLocalization::abort(const char* reason) {
    if (m_state != LocalizationState::done) {
        fail(reason);
    }
}

void SelfLocalization::fail(const char* reason) {
    m_state = LocalizationState::failed;
    m_reason = reason;
    m_commanded_omega_radps = 0.0;
}

void SelfLocalization::step(uint64_t now_us, double odometry_theta_rad, double odometry_omega_radps,
                            const ColorCounts* new_frame, uint64_t frame_time_us) {
    // Accumulated turn from the odometry, wrap-safe.
    m_rotated_rad += std::fabs(wrap_pi(odometry_theta_rad - m_last_theta_rad));
    m_last_theta_rad = odometry_theta_rad;
    if (new_frame != nullptr) {
        m_last_frame_us = frame_time_us > m_last_frame_us ? frame_time_us : now_us;
    }
    switch (m_state) {
        case LocalizationState::revolving:
            if (new_frame != nullptr) {
                ++m_frames_counted;
                if (both_tapes_in_view(*new_frame, m_config)) {
                    m_state = LocalizationState::settling;  // "stops revolving immediately"
                    m_commanded_omega_radps = 0.0;
                    m_settle_started_us = now_us;
                    m_stopped_since_us = 0;
                    return;
                }
                const uint32_t scarcer =
                    new_frame->red_pixels < new_frame->green_pixels ? new_frame->red_pixels : new_frame->green_pixels;
                if (scarcer > m_best_pixels) {
                    m_best_pixels = scarcer;
                    m_best_theta_rad = odometry_theta_rad;
                }
            }
            if (m_rotated_rad >= m_config.max_rotation_rad) {
                if (m_config.fallback_min_pixels > 0 && m_best_pixels >= m_config.fallback_min_pixels) {
                    m_state = LocalizationState::returning;
                } else {
                    fail("tapes not found after two rotations");
                }
            } else if (now_us - m_last_frame_us > m_config.frame_timeout_us) {
                fail("no camera frames while revolving");
            }
            return;
        case LocalizationState::returning: {
            const double remaining = wrap_pi(m_best_theta_rad - odometry_theta_rad);
            if (std::fabs(remaining) <= m_config.return_tolerance_rad) {
                m_state = LocalizationState::settling;
                m_commanded_omega_radps = 0.0;
                m_settle_started_us = now_us;
                m_stopped_since_us = 0;
                return;
            }
            const double wanted = m_config.return_gain_per_s * remaining;
            const double limit = m_config.revolve_omega_radps;
            m_commanded_omega_radps = wanted > limit ? limit : (wanted < -limit ? -limit : wanted);
            return;
        }
        case LocalizationState::settling:
            if (std::fabs(odometry_omega_radps) > m_config.stopped_omega_radps) {
                m_stopped_since_us = 0;
            } else if (m_stopped_since_us == 0) {
                m_stopped_since_us = now_us;
            }
            if (m_stopped_since_us != 0 && now_us - m_stopped_since_us >= m_config.settle_us) {
                m_state = LocalizationState::fixing;
                m_fix_after_us = now_us;
                m_last_frame_us = now_us;
            } else if (now_us - m_settle_started_us > m_config.settle_timeout_us) {
                fail("the robot did not come to rest after revolving");
            }
            return;
        case LocalizationState::fixing:
            if (now_us - m_last_frame_us > m_config.frame_timeout_us) {
                fail("no camera frame to localize on");
            }
            return;
        case LocalizationState::idle:
        case LocalizationState::done:
        case LocalizationState::failed:
            return;
    }
}

bool SelfLocalization::wants_fix_from(uint64_t frame_time_us) const {
    return m_state == LocalizationState::fixing && frame_time_us >= m_fix_after_us;
}

void SelfLocalization::fix(bool found, const Pose2& tape_pose, const char* reason, double odometry_theta_rad) {
    if (m_state != LocalizationState::fixing) {
        return;
    }
    ++m_fix_attempts;
    if (!found) {
        if (m_fix_attempts >= m_config.max_fix_attempts) {
            fail(reason);
        }
        return;  // otherwise the next frame gets its turn
    }
    m_tape_pose = tape_pose;
    m_theta_offset_rad = odometry_theta_rad;
    m_state = LocalizationState::done;
    m_reason = "-";
}

}  // namespace localization
}  // namespace app
