//! \file synchro_drive.hpp
//! The B21r's synchro drive: all wheels roll together (translation along the
//! heading, rFLEX axis 0) and steer together (rotation of the heading, axis
//! 1). The upper enclosure turns with the steering; the base does not turn in
//! the world (fact sheet 4.3).
//!
//! Each axis follows its commanded speed with a trapezoidal profile: the speed
//! moves toward the target by at most the commanded acceleration per second,
//! and both are clamped to the robot's limits. Odometry counts what the wheels
//! did (axis 0 cumulative distance, axis 1 cumulative bearing, counts); the
//! true pose can differ from it by seeded slip noise (zero by default).
//!
//! Stepped at a fixed dt by RobotSim (1 ms); plan() proposes a step and
//! commit() applies it, so the caller can block a translation that would
//! enter an obstacle. No heap.
#pragma once

#include <cstdint>

#include "sim_math.hpp"

namespace sim {

struct DriveConfig {
    //! B21r top speed, "about 1 m/s" (issue 3).
    double max_speed_mps = 1.0;
    //! The drivers use 0.5-1.0 m/s^2 (fact sheet 4.1: PL 0.5, ROS 0.7 with a
    //! 0..1 range, CA 1.0); 1.0 is the most any of them asks for.
    double max_accel_mps2 = 1.0;
    //! 90 deg/s: a brisk but plausible turret rate for a 0.5 m, 120 kg robot,
    //! about 9x what PL uses to look for the home switch (10 deg/s).
    double max_omega_radps = kPi / 2.0;
    //! 3 rad/s^2: above the 100000 counts/s^2 = 2.86 rad/s^2 that every
    //! driver sends for the rotation axis (fact sheet 3.1), so it is honoured.
    double max_alpha_radps2 = 3.0;
    //! The rFLEX's own accelerations (after MOT_SET_DEFAULTS, or when a
    //! command asks for 0): PL's B21r default 0.5 m/s^2 and the drivers'
    //! fixed rotation 100000 counts/s^2.
    double default_accel_mps2 = 0.5;
    double default_alpha_radps2 = 100000.0 / 35000.0;
    //! PL/ROS conversion factors (fact sheet 4.1).
    double counts_per_m = 103000.0;
    double counts_per_rad = 35000.0;
    //! Slip: random-walk densities. After travelling d metres the true
    //! distance differs from the odometry's by N(0, trans^2 d); turning a
    //! rad differs by N(0, rot^2 a); driving d metres drifts the heading by
    //! N(0, drift^2 d). Zero: odometry is exact.
    double slip_trans_m_per_sqrt_m = 0.0;
    double slip_rot_rad_per_sqrt_rad = 0.0;
    double slip_drift_rad_per_sqrt_m = 0.0;
};

//! A proposed step: what the wheels do and where the robot would end.
struct DriveStep {
    double wheel_distance_m;  //!< rolled by the wheels (odometry's view)
    double wheel_rotation_rad;
    double new_x_m, new_y_m, new_heading_rad;  //!< true pose after the step
    double rotation_true_rad;
    double v_end_mps, omega_end_radps;
};

class SynchroDrive {
   public:
    void init(const DriveConfig& config, double x_m, double y_m, double heading_rad, uint64_t seed);

    //! A velocity command for one axis in SI units (signed speed, and the
    //! acceleration to reach it; <= 0 means the default).
    void command_translation(double speed_mps, double accel_mps2);
    void command_rotation(double omega_radps, double alpha_radps2);
    //! Stop both axes at the fastest allowed deceleration (watchdog).
    void halt();
    //! MOT_SET_DEFAULTS: zero targets, default accelerations.
    void set_defaults();
    //! The brake stops the wheels at once and holds them.
    void set_braked(bool braked);
    bool braked() const { return m_braked; }

    DriveStep plan(double dt_s);
    //! Applies a planned step; with `translation_blocked` the robot keeps its
    //! position (wheels stall: no distance counts, speed drops to zero), but
    //! the rotation still happens (a round robot turns in place freely).
    void commit(const DriveStep& step, bool translation_blocked);

    double x_m() const { return m_x; }
    double y_m() const { return m_y; }
    double heading_rad() const { return m_heading; }
    //! Enclosure heading minus base heading, unwrapped (the base never turns).
    double twist_rad() const { return m_twist; }
    double speed_mps() const { return m_v; }
    double omega_radps() const { return m_omega; }
    double target_speed_mps() const { return m_target_v; }
    double target_omega_radps() const { return m_target_omega; }
    double accel_mps2() const { return m_accel; }
    double alpha_radps2() const { return m_alpha; }

    //! Cumulative odometry, signed 32-bit counts that wrap (fact sheet 3.2).
    int32_t distance_counts() const;
    int32_t bearing_counts() const;
    //! MOT_AXIS_SET_POS: the axis's counter becomes `counts`.
    void set_counts(int axis, int32_t counts);
    const DriveConfig& config() const { return m_config; }

   private:
    DriveConfig m_config;
    Rng m_rng;
    double m_x = 0.0, m_y = 0.0, m_heading = 0.0, m_twist = 0.0;
    double m_v = 0.0, m_omega = 0.0;
    double m_target_v = 0.0, m_target_omega = 0.0;
    double m_accel = 0.5, m_alpha = 2.86;
    double m_distance_counts = 0.0;  // exact in a double up to 2^53 counts
    double m_bearing_counts = 0.0;
    bool m_braked = true;
};

}  // namespace sim
