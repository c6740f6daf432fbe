//! \file self_localization.hpp
//! The self-localization behaviour (thesis sections 4.1-4.2, 4.7): revolve in
//! place while capturing, count the red and green pixels of each frame (eqs.
//! 4.1, 4.2) and stop as soon as conditions 4.3 and 4.4 hold, or give up
//! after two full rotations; wait for the image to settle; run the pipeline
//! on a fresh frame; keep the odometry heading of that frame as theta_offset.
//!
//! A state machine stepped by the control task (10 Hz); it never blocks and
//! knows nothing of cameras or motors: the firmware hands it the odometry and
//! each new frame's colour counts, asks it what to command, and runs the
//! pipeline when it asks for a fix. Failure is an answer with a reason.
#pragma once

#include <cstdint>

#include "localization/tape_pose.hpp"

namespace app {
namespace localization {

struct SelfLocalizationConfig {
    //! The thesis gives no speed; 0.3 rad/s (17 deg/s) turns 1.7 degrees per
    //! 10 Hz control cycle, so a frame where both tapes show is not missed,
    //! and two rotations take 42 s.
    double revolve_omega_radps = 0.3;
    //! "Otherwise the robot will stop revolving after two rotations" (4.1.2).
    double max_rotation_rad = 2.0 * 2.0 * 3.14159265358979323846;
    //! "Waits for a little while to let the image ... become stable" (4.2):
    //! half a second after the turn has stopped.
    uint32_t settle_us = 500000;
    //! The robot counts as stopped below this turn rate (odometry).
    double stopped_omega_radps = 0.01;
    //! Conditions 4.3-4.4: R_th = G_th = 200 pixels, RG_th = 1.3.
    uint32_t red_threshold_pixels = 200;
    uint32_t green_threshold_pixels = 200;
    double red_green_ratio = 1.3;
    //! No frame for this long while revolving or capturing: the camera is not
    //! delivering, so the behaviour fails instead of turning blind.
    uint32_t frame_timeout_us = 3000000;
    //! A stopped robot that does not settle within this fails (a stuck turn).
    uint32_t settle_timeout_us = 5000000;
    //! Beyond the thesis' single capture: a fix that fails is tried again on
    //! the next frames (sensor noise differs frame to frame) before the
    //! behaviour gives up with the pipeline's reason.
    uint32_t max_fix_attempts = 3;
    //! Beyond the thesis: when two rotations never satisfied conditions
    //! 4.3-4.4 (close to the corner the tapes' pixel counts may never come
    //! within RG_th of each other), turn back to the heading where the
    //! scarcer colour was most plentiful, if it had at least this many
    //! pixels, and try the fix there. 0 turns the fallback off.
    uint32_t fallback_min_pixels = 80;
    //! Turning back: proportional to the remaining angle, at most the
    //! revolve rate, done within this much.
    double return_gain_per_s = 1.5;
    double return_tolerance_rad = 0.5 * 3.14159265358979323846 / 180.0;
};

enum class LocalizationState : uint8_t {
    idle,       //!< not started
    revolving,  //!< turning in place, counting colours
    returning,  //!< after two rotations: turning back to the best view seen
    settling,   //!< stopped, waiting for a steady image
    fixing,     //!< waiting for a frame captured after settling, to run the pipeline on
    done,       //!< fix() succeeded: pose() holds the tape-frame pose at the fix
    failed,     //!< reason() says why
};

const char* localization_state_name(LocalizationState state);

struct ColorCounts {
    uint32_t red_pixels;
    uint32_t green_pixels;
};

//! Conditions 4.3 and 4.4.
bool both_tapes_in_view(const ColorCounts& counts, const SelfLocalizationConfig& config);

class SelfLocalization {
public:
    explicit SelfLocalization(const SelfLocalizationConfig& config = SelfLocalizationConfig{});

    void start(uint64_t now_us, double odometry_theta_rad);
    void abort(const char* reason);

    //! One control cycle. `odometry_omega_radps` is the measured turn rate;
    //! `new_frame` points to the counts of a frame captured since the last
    //! step (nullptr when none came), `frame_time_us` is its capture time.
    void step(uint64_t now_us, double odometry_theta_rad, double odometry_omega_radps, const ColorCounts* new_frame,
              uint64_t frame_time_us);

    //! True in `fixing` for a frame captured at `frame_time_us`: run the
    //! pipeline on that frame and report with fix().
    bool wants_fix_from(uint64_t frame_time_us) const;

    //! The pipeline's answer for the requested frame: `found` with the pose
    //! in the tape frame, or not with the pipeline's reason (kept as given: a
    //! string literal). `odometry_theta_rad` is the heading at that frame.
    void fix(bool found, const Pose2& tape_pose, const char* reason, double odometry_theta_rad);

    LocalizationState state() const { return m_state; }
    double commanded_omega_radps() const { return m_commanded_omega_radps; }
    const Pose2& tape_pose() const { return m_tape_pose; }
    //! The thesis' theta_offset: the odometry heading of the frame the pose came from.
    double theta_offset_rad() const { return m_theta_offset_rad; }
    const char* reason() const { return m_reason; }
    double rotated_rad() const { return m_rotated_rad; }
    uint32_t frames_counted() const { return m_frames_counted; }
    uint32_t fix_attempts() const { return m_fix_attempts; }

private:
    void fail(const char* reason);

    SelfLocalizationConfig m_config;
    LocalizationState m_state;
    const char* m_reason;
    double m_last_theta_rad;
    double m_rotated_rad;
    uint64_t m_last_frame_us;
    uint64_t m_stopped_since_us;
    uint64_t m_settle_started_us;
    uint64_t m_fix_after_us;
    uint32_t m_frames_counted;
    uint32_t m_fix_attempts;
    uint32_t m_best_pixels;
    double m_best_theta_rad;
    double m_commanded_omega_radps;
    Pose2 m_tape_pose;
    double m_theta_offset_rad;
};

}  // namespace localization
}  // namespace app
