//! \file commands.hpp
//! Host-to-rFLEX command frames (fact sheet section 3.1), byte for byte as
//! the reference drivers send them (section 6), with one addition: no 0x1B
//! ever goes out in PORT..CHECKSUM.
//!
//! The 0x1B rule (section 2.1): the rFLEX's parser mishandles an unescaped
//! 0x1B, and whether it accepts 1B 00 from the host was never tested. So a
//! 32-bit field holding a 0x1B byte is moved to the nearest value without
//! one: a 0x1B low byte is one count away (velocity, acceleration, period:
//! harmless), a 0x1B in bits 8-15 goes to ..1AFF or ..1C00 as PL's 2003
//! workaround does, and so on up; ties go towards zero (the gentler value).
//! When the checksum would be 0x1B, the frame's "slack" field (translation
//! or rotation acceleration, a stream period, the sonar echo delay, the
//! last IR delay) is moved by 1, 2, ... counts until it is not; a change of
//! one count of such a field is far below anything the robot can resolve.
//! Each moved field counts as one nudge in CommandFrame::nudges.
//!
//! No state; each function returns the frame by value (at most 30 bytes).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rflex/b21r_model.hpp"
#include "rflex/protocol.hpp"

namespace drv {
namespace rflex {

//! The longest command is IR_RUN: 21 data bytes, 30 on the wire (section 2).
constexpr size_t kMaxCommandData_bytes = 21;
constexpr size_t kMaxCommandFrame_bytes = kMaxCommandData_bytes + kFrameOverhead_bytes;

// Velocity constants of section 3.1 (their units are unknown).
constexpr uint32_t kStdTransTorque = 30000;
constexpr uint32_t kStdRotTorque = 35000;
constexpr uint32_t kStdRotAcc = 100000;
//! SONAR_RUN mode byte (section 3.1).
constexpr uint8_t kSonarModeOn = 2;
//! IR_RUN run byte.
constexpr uint8_t kIrRunOn = 2;
//! Direction byte of SET_DIR: 1 when the value is >= 0 (so zero goes out as 1).
constexpr uint8_t kDirectionForward = 1;
constexpr uint8_t kDirectionReverse = 0;

struct CommandFrame {
    uint8_t bytes[kMaxCommandFrame_bytes];
    uint8_t length;  //!< bytes used
    uint8_t nudges;  //!< fields moved to keep 0x1B off the wire
};

//! The value nearest to `value` that has no 0x1B byte (ties: the smaller).
uint32_t nearest_escape_free(uint32_t value);

//! MOT_AXIS_SET_DIR (port 2, opcode 7, LEN 14): axis u8, |velocity| u32,
//! acceleration u32, torque u32, direction u8. Acceleration is the slack field.
CommandFrame encode_set_dir(uint8_t axis, uint32_t speed_counts, uint32_t accel_counts, uint32_t torque,
                            uint8_t direction);

//! Counts of a physical value: round(|value| x counts_per_unit), saturated
//! to the 32-bit range; NaN gives 0.
uint32_t to_counts(double value, double counts_per_unit);

//! Axis 0: v in m/s and the caller's acceleration in m/s^2, torque 30000
//! (section 3.1). The direction follows the rounded count, so anything that
//! rounds to zero goes out as 0 with direction 1.
CommandFrame encode_translation_velocity(const B21rModel& model, double v_mps, double accel_mps2);
//! Axis 1: omega in rad/s, acceleration fixed at 100000, torque 35000.
CommandFrame encode_rotation_velocity(const B21rModel& model, double omega_radps);

CommandFrame encode_brake_set();         //!< MOT_BRAKE_SET (brake on)
CommandFrame encode_brake_release();     //!< MOT_BRAKE_RELEASE (brake off)
CommandFrame encode_motion_defaults();   //!< MOT_SET_DEFAULTS
//! MOT_SYSTEM_REPORT_REQ: period u32 (us, section 5), axis mask u32 (bit n =
//! axis n). Period 0 and mask 0 stop the stream. The period is the slack field.
CommandFrame encode_odometry_stream(uint32_t period_us, uint32_t axis_mask);
//! DIO_REPORTS_REQ (port 5, opcode 0, id 0): period u32; 0 stops the stream.
CommandFrame encode_dio_stream(uint32_t period_us);
//! SONAR_RUN on (port 4, id 4): echo, ping and set delays (us), mode 2.
CommandFrame encode_sonar_on(uint32_t echo_delay_us, uint32_t ping_delay_us, uint32_t set_delay_us);
//! SONAR_RUN off: all 13 data bytes zero (section 6 (c)).
CommandFrame encode_sonar_off();
//! IR_RUN on: delays 0, 70, 10, 20, 150 and run 2 (the note's guesses, section 3.1).
CommandFrame encode_ir_on();
//! IR_RUN off: all 21 data bytes zero.
CommandFrame encode_ir_off();
//! SYS_STATUS request (port 1, opcode 1, LEN 0).
CommandFrame encode_system_status_request();

}  // namespace rflex
}  // namespace drv
