// rFLEX command frames: see commands.hpp, fact sheet sections 2.1, 3.1, 6.
#include "rflex/commands.hpp"

#include <cmath>

#include "hal/assert.hpp"
#include "rflex/frame.hpp"

namespace drv {
namespace rflex {

uint32_t nearest_escape_free(uint32_t value) {
    // Fix the highest 0x1B byte: below it nothing changes, and the two
    // candidates (..1A FF..FF and ..1C 00..00) have no 0x1B at or below it.
    for (int k = 3; k >= 0; --k) {
        const unsigned shift = static_cast<unsigned>(8 * k);
        if (((value >> shift) & 0xFFu) != kEsc) {
            continue;
        }
        const uint32_t lower_mask = shift == 0 ? 0u : ((1u << shift) - 1u);
        const uint32_t upper = value & ~((0xFFu << shift) | lower_mask);
        const uint32_t down = upper | (0x1Au << shift) | lower_mask;
        const uint32_t up = upper | (0x1Cu << shift);
        return (value - down <= up - value) ? down : up;
    }
    return value;
}

namespace {

bool has_escape(uint32_t value) { return nearest_escape_free(value) != value; }

// Fills the data of one command, keeping 0x1B out of every field.
class Payload {
public:
    void u8(uint8_t value) {
        // Our one-byte fields are axis, direction and mode: never 0x1B.
        FW_ASSERT(value != kEsc);
        FW_ASSERT(m_length < kMaxCommandData_bytes);
        m_data[m_length++] = value;
    }
    void u32(uint32_t value) {
        FW_ASSERT(m_length + 4 <= kMaxCommandData_bytes);
        const uint32_t safe = nearest_escape_free(value);
        if (safe != value) {
            ++m_nudges;
        }
        put_u32(m_data + m_length, safe);
        m_length += 4;
    }
    //! The next u32 is the field moved when the checksum comes out as 0x1B.
    void mark_slack() { m_slack_offset = m_length; }

    CommandFrame finish(uint8_t port, uint8_t id, uint8_t opcode) {
        if (frame_checksum(port, id, opcode, m_data, m_length) == kEsc) {
            fix_checksum(port, id, opcode);
        }
        CommandFrame frame{};
        const size_t n = encode_frame(port, id, opcode, m_data, m_length, frame.bytes, sizeof frame.bytes);
        FW_ASSERT(n != 0);
        frame.length = static_cast<uint8_t>(n);
        frame.nudges = m_nudges;
        return frame;
    }

private:
    void fix_checksum(uint8_t port, uint8_t id, uint8_t opcode) {
        // A frame whose checksum is 0x1B must have a field to move; the
        // fixed frames (brake, defaults, status, all-zero "off") do not
        // come out as 0x1B (section 6: 09, 0E, 08, 00, 0D, 13).
        FW_ASSERT(m_slack_offset + 4 <= m_length);
        const uint32_t original = get_u32(m_data + m_slack_offset);
        // Try original -1, +1, -2, +2, ...: of -1 and +1 at least one has no
        // 0x1B; a single-count change can leave the XOR unchanged only when
        // a carry flips a whole byte pair (7FFF -> 8000), so a few more
        // candidates always suffice. The bound keeps the loop fixed.
        constexpr uint32_t kMaxMove_counts = 8;
        for (uint32_t move = 1; move <= kMaxMove_counts; ++move) {
            for (int sign = -1; sign <= 1; sign += 2) {
                if ((sign < 0 && original < move) || (sign > 0 && original > UINT32_MAX - move)) {
                    continue;
                }
                const uint32_t candidate = sign < 0 ? original - move : original + move;
                if (has_escape(candidate)) {
                    continue;
                }
                put_u32(m_data + m_slack_offset, candidate);
                if (frame_checksum(port, id, opcode, m_data, m_length) != kEsc) {
                    ++m_nudges;
                    return;
                }
            }
        }
        FW_ASSERT(false);
    }

    uint8_t m_data[kMaxCommandData_bytes] = {};
    size_t m_length = 0;
    size_t m_slack_offset = SIZE_MAX;
    uint8_t m_nudges = 0;
};

}  // namespace

uint32_t to_counts(double value, double counts_per_unit) {
    const double counts = std::fabs(value * counts_per_unit);
    if (std::isnan(counts)) {  // the safe command for a NaN is none
        return 0;
    }
    if (counts >= 4294967295.0) {
        return UINT32_MAX;
    }
    return static_cast<uint32_t>(std::llround(counts));
}

CommandFrame encode_set_dir(uint8_t axis, uint32_t speed_counts, uint32_t accel_counts, uint32_t torque,
                            uint8_t direction) {
    Payload p;
    p.u8(axis);
    p.u32(speed_counts);
    p.mark_slack();
    p.u32(accel_counts);
    p.u32(torque);
    p.u8(direction);
    return p.finish(kMotPort, kDefaultId, kMotAxisSetDir);
}

namespace {
uint8_t direction_of(double value, uint32_t counts) {
    return (counts == 0 || value >= 0.0) ? kDirectionForward : kDirectionReverse;
}
}  // namespace

CommandFrame encode_translation_velocity(const B21rModel& model, double v_mps, double accel_mps2) {
    const uint32_t speed = to_counts(v_mps, model.distance_counts_per_m);
    return encode_set_dir(kAxisTranslation, speed, to_counts(accel_mps2, model.distance_counts_per_m),
                          kStdTransTorque, direction_of(v_mps, speed));
}

CommandFrame encode_rotation_velocity(const B21rModel& model, double omega_radps) {
    const uint32_t speed = to_counts(omega_radps, model.bearing_counts_per_rad);
    return encode_set_dir(kAxisRotation, speed, kStdRotAcc, kStdRotTorque, direction_of(omega_radps, speed));
}

CommandFrame encode_brake_set() { return Payload().finish(kMotPort, kDefaultId, kMotBrakeSet); }
CommandFrame encode_brake_release() { return Payload().finish(kMotPort, kDefaultId, kMotBrakeRelease); }
CommandFrame encode_motion_defaults() { return Payload().finish(kMotPort, kDefaultId, kMotSetDefaults); }
CommandFrame encode_system_status_request() { return Payload().finish(kSysPort, kDefaultId, kSysStatus); }

CommandFrame encode_odometry_stream(uint32_t period_us, uint32_t axis_mask) {
    Payload p;
    p.mark_slack();
    p.u32(period_us);
    p.u32(axis_mask);
    return p.finish(kMotPort, kDefaultId, kMotSystemReportReq);
}

CommandFrame encode_dio_stream(uint32_t period_us) {
    Payload p;
    p.mark_slack();
    p.u32(period_us);
    return p.finish(kDioPort, kDefaultId, kDioReportsReq);
}

CommandFrame encode_sonar_on(uint32_t echo_delay_us, uint32_t ping_delay_us, uint32_t set_delay_us) {
    Payload p;
    p.mark_slack();
    p.u32(echo_delay_us);
    p.u32(ping_delay_us);
    p.u32(set_delay_us);
    p.u8(kSonarModeOn);
    return p.finish(kSonarPort, kSonarRunId, kSonarRun);
}

CommandFrame encode_sonar_off() {
    Payload p;
    p.u32(0);
    p.u32(0);
    p.u32(0);
    p.u8(0);
    return p.finish(kSonarPort, kSonarRunId, kSonarRun);
}

namespace {
// IR_RUN's five u32 values when on (section 3.1; undocumented guesses of the note).
constexpr uint32_t kIrOnDelays[5] = {0, 70, 10, 20, 150};
}  // namespace

CommandFrame encode_ir_on() {
    Payload p;
    for (size_t i = 0; i < 5; ++i) {
        if (i == 4) {
            p.mark_slack();
        }
        p.u32(kIrOnDelays[i]);
    }
    p.u8(kIrRunOn);
    return p.finish(kIrPort, kDefaultId, kIrRun);
}

CommandFrame encode_ir_off() {
    Payload p;
    for (size_t i = 0; i < 5; ++i) {
        p.u32(0);
    }
    p.u8(0);
    return p.finish(kIrPort, kDefaultId, kIrRun);
}

}  // namespace rflex
}  // namespace drv
