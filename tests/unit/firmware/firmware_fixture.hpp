// What the tests that run the whole fw::Firmware on the fakes share: every
// fake back to its start, and the robot's side of the rFLEX link.
#pragma once

#include "fakes/fake_files.hpp"
#include "fakes/fake_hal.hpp"
#include "fakes/record_fake.hpp"
#include "hal/clock.hpp"
#include "log/log.hpp"
#include "unit/drivers/rflex_test_bytes.hpp"

namespace firmware_fixture {

//! Every fake the firmware touches, and the log ring, back to its start
//! (before a test's firmware starts, and after it is gone).
inline void reset_fakes() {
    fake::clock::reset();
    fake::serial::reset();
    fake::console::reset();
    fake::system::reset();
    fake::log_sink::reset();
    fake::telemetry_sink::reset();
    fake::files::reset();
    fake::record::reset();
    drv::log_reset();
}

//! A motor report of `axis` standing at position 0 (fact sheet section 6).
inline rflex_test::Bytes standing_motor(uint8_t axis) {
    rflex_test::ReportBuilder b(2, 0x21);
    b.u32(0).u32(0).u8(axis).s32(0).s32(0).u32(0).u32(0);
    return b.wire();
}

//! A sonar report: ring 1, sonar 1 at 1476 mm.
inline rflex_test::Bytes sonar_report() {
    rflex_test::ReportBuilder b(4, 2);
    b.u32(0).u32(0).u8(0x11).u16(1476);
    return b.wire();
}

//! Plays the robot: every 100 ms an odometry pair and a sonar report, while
//! `alive`; stops the firmware's loop after `ticks_left` base ticks.
struct Robot {
    bool alive = true;
    uint64_t next_report_us = 0;
    int ticks_left = 0;
    static bool step(void* self) {
        auto& robot = *static_cast<Robot*>(self);
        if (robot.alive && hal::clock_now_us() >= robot.next_report_us) {
            using rflex_test::operator+;
            const rflex_test::Bytes reports = standing_motor(0) + standing_motor(1) + sonar_report();
            fake::serial::inject_rx(reports.data(), reports.size());
            robot.next_report_us = hal::clock_now_us() + 100000;
        }
        return robot.ticks_left-- <= 0;
    }
};

}  // namespace firmware_fixture
