//! \file b21r_model.hpp
//! The B21r's numbers: conversion factors, the sonar and bump-panel layout,
//! and how the turning enclosure relates to the fixed base.
//!
//! Defaults are from ../shared/docs/rflex-protocol.md section 4 (PL's B21r
//! cfg and ROS's b21_config.h agree on them unless noted). Every field is
//! configurable: the fact sheet says to calibrate the factors on the robot.
//!
//! Frames. The heading frame is the robot's: +x along the direction of
//! travel (the wheels and the upper enclosure point there; synchro drive),
//! +y to the left, angles CCW. The enclosure turns with the steering, so the
//! body ring and the body bump panels are fixed in the heading frame. The
//! base (the lower sonar ring and the base bump panels) does not turn: it is
//! fixed in the base frame, which coincides with the heading frame when
//! bearing == home_bearing_counts. In the heading frame the base is rotated
//! by -twist, twist = (bearing - home) / bearing_counts_per_rad (section 4.3).
//!
//! Ring start angles: PL's (body 172.5 deg, base 240 deg), not ROS's (180 /
//! 90). PL's numbers come from a real B21r configuration and are stated in
//! exactly this convention (body ring fixed to the heading frame, base ring
//! rotated by -heading, `SonarRotate`); they put forward halfway between
//! body sonars 11 and 12, symmetric like the six body panels centred at
//! +-30, +-90, +-150 deg. ROS's values belong to its `body`/`base` TF frames
//! tied by a per-robot HOME_BEARING constant. Either way: calibrate.
//!
//! No state; pure functions of the model.
#pragma once

#include <cstddef>
#include <cstdint>

namespace drv {
namespace rflex {

constexpr size_t kSonarBanks = 14;       //!< section 4.2
constexpr size_t kMaxSonars = 48;        //!< 24 body + 24 base
constexpr size_t kSonarSlotsPerBank = 16;  //!< id = 16 x bank + slot (section 3.2)
constexpr size_t kBumpPanels = 14;       //!< DIO addresses 0x40..0x4D (section 3.2)
constexpr size_t kBodyBumpPanels = 6;    //!< 0x40..0x45 on the enclosure; the other 8 on the base
constexpr size_t kBumpZones = 4;         //!< low 4 bits of a panel's DIO data
constexpr size_t kIrBanks = 6;           //!< B21r: 6 banks x 4 sensors (section 3.2, IR_REPORT)
constexpr size_t kIrPerBank = 4;
constexpr size_t kIrs = kIrBanks * kIrPerBank;
constexpr uint8_t kHeadingHomeAddress = 0x31;  //!< DIO address of the home index switch (section 3.2)
constexpr uint8_t kFirstBumpAddress = 0x40;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

struct B21rModel {
    // ---- conversion factors (section 4.1; PL and ROS; CA differs) ----
    double distance_counts_per_m = 103000.0;
    double bearing_counts_per_rad = 35000.0;
    double sonar_counts_per_m = 1476.0;
    //! volts = raw / 100 + this (PL `rflex_power_offset`, ROS POWER_OFFSET).
    double battery_offset_v = 1.2;

    // ---- sonar rings (section 4.2) ----
    uint8_t sonars_per_bank[kSonarBanks] = {4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3, 3, 3, 3};
    //! Banks 0..5 are the body ring, 6..13 the base ring (ROS SONAR_RING_BANK_BOUND).
    uint8_t first_base_bank = 6;
    double body_ring_radius_m = 0.25;
    double base_ring_radius_m = 0.26;
    double body_ring_start_rad = 172.5 * kDegToRad;  //!< angle of body sonar 0 (PL; see the header)
    double base_ring_start_rad = 240.0 * kDegToRad;  //!< angle of base sonar 0 (PL)
    //! Angle step from one sonar to the next: 15 deg, decreasing with the index.
    double ring_step_rad = -15.0 * kDegToRad;
    //! Readings outside this band are invalid: below 0.2 m the transducer is
    //! still ringing from its own ping (the Polaroid's blanking), beyond 4 m
    //! the 30 ms echo window (about 5 m, section 4.2) gives unreliable returns.
    double sonar_min_range_m = 0.2;
    double sonar_max_range_m = 4.0;
    //! Raw ranges at or above this mean "no echo" (CA's 32766, section 3.2).
    uint16_t sonar_no_echo_raw = 32766;

    // ---- bump panels (section 4.3; PL's centres) ----
    double body_panel_start_rad = 150.0 * kDegToRad;  //!< panel 0x40; then -60 deg each
    double body_panel_step_rad = -60.0 * kDegToRad;
    double base_panel_start_rad = 157.5 * kDegToRad;  //!< panel 0x46; then -45 deg each
    double base_panel_step_rad = -45.0 * kDegToRad;

    // ---- enclosure vs base (section 4.3) ----
    //! Bearing (axis 1 counts) at which the enclosure faces the base's front.
    //! Per-robot calibration (ROS used -32500); 0 until measured.
    int32_t home_bearing_counts = 0;

    // ---- IR (section 3.2, PL parseIrReport) ----
    double ir_a = 4000.0;  //!< range_m = a * raw^b
    double ir_b = -2.0;
    double ir_min_range_m = 0.10;  //!< PL: below becomes 0 (invalid here)
    double ir_max_range_m = 0.80;  //!< PL: above becomes 0.80
};

//! A sensor's pose in the heading frame.
struct SensorPose {
    double x_m;
    double y_m;
    double yaw_rad;
};

//! Sonars the model's banks describe (48 for the defaults; never above kMaxSonars).
size_t sonar_count(const B21rModel& model);
//! Sonars on the body ring (banks before first_base_bank).
size_t body_sonar_count(const B21rModel& model);

//! Index 0..sonar_count-1 of the sonar with this id (16 x bank + slot), or -1
//! when no such sonar exists (bank past 13 or slot past the bank's count).
int sonar_index_from_id(const B21rModel& model, uint8_t id);
//! The id of sonar `index` (the inverse); 0xFF for an index out of range.
uint8_t sonar_id_from_index(const B21rModel& model, size_t index);
bool sonar_is_on_base(const B21rModel& model, size_t index);

//! How far the enclosure has turned relative to the base, (bearing - home) /
//! counts_per_rad, normalised to (-pi, pi]. 32-bit wrap safe.
double enclosure_twist_rad(const B21rModel& model, int32_t bearing_counts);

//! Sonar `index` in the heading frame for the given bearing (only base-ring
//! poses depend on it). An index out of range is a programming error.
SensorPose sonar_pose_in_heading_frame(const B21rModel& model, size_t index, int32_t bearing_counts);

//! sonar_pose_in_heading_frame() remembered: a body sonar's pose is worked
//! out once, a base sonar's once per bearing (the function's sines and
//! cosines were 2.1 M instructions of a walled-lab run; the cache saves
//! 1.5 M of them: the bearing changes from nearly every cycle to the next,
//! so most base sonars' poses are still worked out). The same bits as the
//! function; one model between resets.
class SonarPoseCache {
public:
    //! Forgets every pose (a new model).
    void reset();
    SensorPose pose(const B21rModel& model, size_t index, int32_t bearing_counts);

private:
    SensorPose m_pose[kMaxSonars] = {};
    int32_t m_bearing_counts[kMaxSonars] = {};  // the bearing a base sonar's pose is for
    bool m_on_body[kMaxSonars] = {};            // the pose holds at any bearing
    bool m_known[kMaxSonars] = {};
};

//! Centre direction of bump panel 0..13 in the heading frame.
double bump_panel_angle_in_heading_frame(const B21rModel& model, size_t panel, int32_t bearing_counts);

double sonar_range_m(const B21rModel& model, uint16_t raw);
//! True when the raw range is an echo inside [sonar_min_range_m, sonar_max_range_m].
bool sonar_range_valid(const B21rModel& model, uint16_t raw);
double battery_volts(const B21rModel& model, uint32_t raw);
//! PL's IR conversion: a*raw^b, below the minimum 0 (no reading), above the
//! maximum clipped to it. raw 0 gives 0.
double ir_range_m(const B21rModel& model, uint8_t raw);

//! Normalises an angle to (-pi, pi].
double normalize_angle_rad(double angle_rad);

}  // namespace rflex
}  // namespace drv
