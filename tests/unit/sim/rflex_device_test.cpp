// The simulated rFLEX as the host sees it over the link: commands executed
// or counted as malformed, report streams and their bytes, the watchdog and
// the brake.
#include <CppUTest/TestHarness.h>

#include "sim_harness.hpp"

using simtest::Bytes;
using simtest::hex;

TEST_GROUP(RflexDevice){};

TEST(RflexDevice, SendsAMotSystemReportByteForByteAsComputedByHand) {
    simtest::Harness h(simtest::world_from(""));
    // SET_POS axis 0 to 0x00012345, then odometry on, period 100 ms, axis 0 only.
    Bytes set_pos = {0};
    simtest::put32(set_pos, 0);
    simtest::put32(set_pos, 0);
    simtest::put32(set_pos, 0);
    simtest::put32(set_pos, 0x00012345);
    h.send(simtest::host_frame(2, 0, 8, set_pos));
    h.send(simtest::odometry_req(100000, 1));
    h.run_us(101000);
    // Decoded at t = 1 ms, so the first report is due at 101 ms (timestamp 0x65).
    // rv 0 | timestamp 00000065 | axis 00 | position 00012345 | velocity 0 | accel 0 | torque 0.
    // XOR: 02^00^21^19 = 3A; data 65^01^23^45 = 02; 3A^02 = 38.
    const Bytes expected = hex(
        "1B 02 02 00 21 19 00 00 00 00 00 00 00 65 00 00 01 23 45 00 00 00 00 00 00 00 00 00 00 00 00 38 1B 03");
    LONGS_EQUAL(expected.size(), h.raw.size());
    MEMCMP_EQUAL(expected.data(), h.raw.data(), expected.size());
}

TEST(RflexDevice, StuffsAnOutgoing0x1BAsEscNul) {
    simtest::Harness h(simtest::world_from(""));
    Bytes set_pos = {0};
    for (int i = 0; i < 3; ++i) simtest::put32(set_pos, 0);
    simtest::put32(set_pos, 0x1B);  // the position's low byte is an ESC
    h.send(simtest::stuffed(simtest::host_frame(2, 0, 8, set_pos)));
    h.send(simtest::odometry_req(100000, 1));
    h.run_us(101000);
    // position bytes at wire offsets 15..18: 00 00 00 1B, then the stuffed 00.
    LONGS_EQUAL(35, h.raw.size());
    LONGS_EQUAL(0x1B, h.raw[18]);
    LONGS_EQUAL(0x00, h.raw[19]);
    LONGS_EQUAL(1, h.frames.size());
    LONGS_EQUAL(0x1B, h.frames[0].u32(9));
}

TEST(RflexDevice, StreamsOneReportPerAxisAtTheRequestedPeriod) {
    simtest::Harness h(simtest::world_from(""));
    h.send(hex("1B 02 02 00 22 08 00 01 86 A0 00 00 00 03 0C 1B 03"));  // fact sheet: period 100000, mask 3
    h.run_s(1.0);
    const std::vector<simtest::Decoded> mot = h.of(2, 33);
    LONGS_EQUAL(18, mot.size());  // decoded at 1 ms: reports at 101, 201, ... 901 ms, two each
    for (size_t i = 0; i < mot.size(); ++i) {
        LONGS_EQUAL(25, mot[i].frame.length);
        LONGS_EQUAL(i % 2, mot[i].frame.data[8]);  // axis 0 then 1
        LONGS_EQUAL(101 + 100 * (i / 2), mot[i].u32(4));
    }
}

TEST(RflexDevice, StopsStreamingWhenAskedForPeriodZero) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::odometry_req(100000, 3));
    h.run_s(0.5);
    const size_t before = h.of(2, 33).size();
    h.send(hex("1B 02 02 00 22 08 00 00 00 00 00 00 00 00 28 1B 03"));
    h.run_s(1.0);
    LONGS_EQUAL(before, h.of(2, 33).size());
    CHECK(before > 0);
}

TEST(RflexDevice, AnswersASysStatusRequestWithBatteryAndBrake) {
    sim::SimConfig config = simtest::quiet_config();
    config.battery_v = 24.0;
    simtest::Harness h(simtest::world_from(""), config);
    h.send(hex("1B 02 01 00 01 00 00 1B 03"));
    h.run_us(2000);
    const std::vector<simtest::Decoded> sys = h.of(1, 1);
    LONGS_EQUAL(1, sys.size());
    LONGS_EQUAL(9, sys[0].frame.length);
    LONGS_EQUAL(2280, sys[0].u32(4));  // (24.0 - 1.2) x 100
    LONGS_EQUAL(1, sys[0].frame.data[8]);  // braked at power-on
    h.send(simtest::brake_release());
    h.send(simtest::sys_status_req());
    h.run_us(2000);
    LONGS_EQUAL(0, h.of(1, 1).back().frame.data[8]);
}

TEST(RflexDevice, AnswersAJoystickPoll) {
    simtest::Harness h(simtest::world_from(""));
    h.send(hex("1B 02 03 00 00 00 03 1B 03"));
    h.run_us(2000);
    LONGS_EQUAL(1, h.of(3, 0).size());
    LONGS_EQUAL(13, h.of(3, 0)[0].frame.length);
}

TEST(RflexDevice, NumbersItsFramesWithAnIncreasingId) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::sys_status_req());
    h.send(simtest::sys_status_req());
    h.run_us(2000);
    LONGS_EQUAL(2, h.frames.size());
    LONGS_EQUAL(h.frames[0].frame.id + 1, h.frames[1].frame.id);
}

TEST(RflexDevice, CountsAndIgnoresAFrameWithABadChecksum) {
    simtest::Harness h(simtest::world_from(""));
    h.send(hex("1B 02 02 00 0C 00 0F 1B 03"));  // brake release, checksum 0F instead of 0E
    h.run_us(2000);
    CHECK_TRUE(h.robot.braked());
    const sim::DeviceCounters c = h.robot.counters();
    LONGS_EQUAL(1, c.bad_checksum);
    LONGS_EQUAL(1, c.frames_malformed);
    LONGS_EQUAL(0, c.brake_release);
}

TEST(RflexDevice, CountsAndIgnoresACommandWithTheWrongLengthForItsOpcode) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::host_frame(2, 0, 12, {0x00}));             // brake release carries no data
    h.send(simtest::host_frame(2, 0, 7, Bytes(13, 0x00)));     // SET_DIR needs 14
    h.send(simtest::host_frame(4, 4, 0, Bytes(4, 0x00)));      // CARMEN's "DIO off" on the sonar port
    h.run_us(2000);
    CHECK_TRUE(h.robot.braked());
    const sim::DeviceCounters c = h.robot.counters();
    LONGS_EQUAL(3, c.bad_length);
    LONGS_EQUAL(3, c.frames_malformed);
    LONGS_EQUAL(0, c.frames_ok);
}

TEST(RflexDevice, CountsAnUnknownPortOrOpcode) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::host_frame(9, 0, 0, {}));
    h.send(simtest::host_frame(2, 0, 65, {}));  // MOT_GET_NAXES: listed, not implemented
    h.run_us(2000);
    LONGS_EQUAL(2, h.robot.counters().unknown_command);
    LONGS_EQUAL(0, h.frames.size());
}

TEST(RflexDevice, CountsABadArgumentAndIgnoresTheCommand) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::brake_release());
    Bytes d = {3};  // axis 3 is unused on the B21r
    for (int i = 0; i < 3; ++i) simtest::put32(d, 1000);
    d.push_back(1);
    h.send(simtest::host_frame(2, 0, 7, d));
    Bytes e = {0};
    for (int i = 0; i < 3; ++i) simtest::put32(e, 10000);
    e.push_back(5);  // direction must be 0 or 1
    h.send(simtest::host_frame(2, 0, 7, e));
    Bytes s(13, 0);
    s[12] = 1;  // sonar mode 1 is neither on (2) nor off (0)
    h.send(simtest::host_frame(4, 4, 0, s));
    h.run_s(0.5);
    LONGS_EQUAL(3, h.robot.counters().bad_argument);
    DOUBLES_EQUAL(3.0, h.robot.true_pose().x_m, 0.0);
}

TEST(RflexDevice, CountsEveryCommandItExecutes) {
    simtest::Harness h(simtest::world_from(""));
    const char* frames[] = {
        "1B 02 02 00 22 08 00 01 86 A0 00 00 00 03 0C 1B 03",  // odometry on
        "1B 02 05 00 00 04 00 01 86 A0 26 1B 03",              // DIO on
        "1B 02 02 00 0A 00 08 1B 03",                          // MOT_SET_DEFAULTS
        "1B 02 02 00 07 0E 00 00 00 00 00 00 00 C9 2C 00 00 00 00 00 EE 1B 03",  // PL init axis 0
        "1B 02 02 00 07 0E 01 00 00 00 00 00 00 02 53 00 00 00 00 00 5B 1B 03",  // PL init axis 1
        "1B 02 02 00 0C 00 0E 1B 03",                                           // brake off
        "1B 02 04 04 00 0D 00 00 75 30 00 00 00 00 00 00 00 00 02 4A 1B 03",     // sonar on
        "1B 02 06 00 00 15 00 00 00 00 00 00 00 46 00 00 00 0A 00 00 00 14 00 00 00 96 02 DF 1B 03",  // IR on
        "1B 02 01 00 01 00 00 1B 03",                                           // SYS_STATUS
        "1B 02 02 00 0B 00 09 1B 03",                                           // brake on
    };
    for (const char* f : frames) h.send(hex(f));
    h.run_us(2000);
    const sim::DeviceCounters c = h.robot.counters();
    LONGS_EQUAL(10, c.frames_ok);
    LONGS_EQUAL(0, c.frames_malformed);
    LONGS_EQUAL(1, c.odometry_req);
    LONGS_EQUAL(1, c.dio_req);
    LONGS_EQUAL(1, c.set_defaults);
    LONGS_EQUAL(2, c.set_dir);
    LONGS_EQUAL(1, c.brake_release);
    LONGS_EQUAL(1, c.sonar_run);
    LONGS_EQUAL(1, c.ir_run);
    LONGS_EQUAL(1, c.sys_status_req);
    LONGS_EQUAL(1, c.brake_set);
    CHECK_TRUE(h.robot.braked());
}

TEST(RflexDevice, DoesNotMoveWhileTheBrakeIsOn) {
    simtest::Harness h(simtest::world_from(""));
    for (int i = 0; i < 20; ++i) {
        h.send(simtest::set_dir(0, 30000, 51500));
        h.run_s(0.1);
    }
    DOUBLES_EQUAL(3.0, h.robot.true_pose().x_m, 0.0);
    LONGS_EQUAL(20, h.robot.counters().set_dir);
}

TEST(RflexDevice, DrivesAtTheCommandedSpeedOnceTheBrakeIsReleased) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::brake_release());
    for (int i = 0; i < 10; ++i) {
        h.send(simtest::set_dir(0, 20600, 103000));  // 0.2 m/s, 1 m/s^2
        h.send(simtest::set_dir(1, 0, 100000, 35000));
        h.run_s(0.1);
    }
    DOUBLES_EQUAL(0.2, h.robot.drive().speed_mps(), 1e-9);
    DOUBLES_EQUAL(3.0 + 0.2 * 1.0 - 0.02 - 0.2 * 0.001, h.robot.true_pose().x_m, 1e-3);
}

TEST(RflexDevice, TheWatchdogHaltsTheRobotWhenVelocityCommandsStop) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::brake_release());
    h.send(simtest::set_dir(0, 20600, 103000));  // once, as ROS does (fact sheet 5)
    h.run_s(0.9);
    DOUBLES_EQUAL(0.2, h.robot.drive().speed_mps(), 1e-9);
    LONGS_EQUAL(0, h.robot.counters().watchdog_halts);
    h.run_s(0.4);  // 1.0 s after the command, plus 0.2 s to stop at 1 m/s^2
    DOUBLES_EQUAL(0.0, h.robot.drive().speed_mps(), 0.0);
    LONGS_EQUAL(1, h.robot.counters().watchdog_halts);
    const double x = h.robot.true_pose().x_m;
    h.run_s(1.0);
    DOUBLES_EQUAL(x, h.robot.true_pose().x_m, 0.0);
}

TEST(RflexDevice, TheWatchdogStaysQuietWhileCommandsKeepComing) {
    simtest::Harness h(simtest::world_from("", 1, 3));
    h.send(simtest::brake_release());
    for (int i = 0; i < 30; ++i) {
        h.send(simtest::set_dir(0, 10300, 103000));
        h.run_s(0.1);
    }
    LONGS_EQUAL(0, h.robot.counters().watchdog_halts);
    DOUBLES_EQUAL(0.1, h.robot.drive().speed_mps(), 1e-9);
}

TEST(RflexDevice, TheWatchdogCanBeConfiguredShorter) {
    sim::SimConfig config = simtest::quiet_config();
    config.watchdog_s = 0.25;
    simtest::Harness h(simtest::world_from(""), config);
    h.send(simtest::brake_release());
    h.send(simtest::set_dir(0, 20600, 103000));
    h.run_s(0.3);
    LONGS_EQUAL(1, h.robot.counters().watchdog_halts);
}

TEST(RflexDevice, SetPosResetsTheOdometryCounter) {
    simtest::Harness h(simtest::world_from(""));
    Bytes d = {1};
    for (int i = 0; i < 3; ++i) simtest::put32(d, 0);
    simtest::put32(d, static_cast<uint32_t>(-5000));
    h.send(simtest::host_frame(2, 0, 8, d));
    h.run_us(2000);
    LONGS_EQUAL(-5000, h.robot.drive().bearing_counts());
    LONGS_EQUAL(1, h.robot.counters().set_pos);
}

TEST(RflexDevice, ReportsTheHomeIndexWhenTheEnclosurePassesIt) {
    sim::SimConfig config = simtest::quiet_config();
    config.home_offset_rad = -1.0;  // home is 1 rad counter-clockwise of the power-on heading
    simtest::Harness h(simtest::world_from(""), config);
    h.send(simtest::dio_req(100000));
    h.send(simtest::brake_release());
    for (int i = 0; i < 8; ++i) {  // 0.5 rad/s for 2.4 s: past 1 rad
        h.send(simtest::set_dir(1, 17500, 100000, 35000));
        h.run_s(0.3);
    }
    const std::vector<simtest::Decoded> dio = h.of(5, 1);
    LONGS_EQUAL(1, dio.size());
    LONGS_EQUAL(0x31, dio[0].frame.data[4]);
}

TEST(RflexDevice, SendsSonarReportsForEachFiringGroupEveryEchoDelay) {
    simtest::Harness h(simtest::world_from(""));
    h.send(hex("1B 02 04 04 00 0D 00 00 75 30 00 00 00 00 00 00 00 00 02 4A 1B 03"));
    h.run_us(241000);
    const std::vector<simtest::Decoded> sonar = h.of(4, 2);
    LONGS_EQUAL(8, sonar.size());  // one every 30 ms, from 31 ms to 241 ms
    const size_t records[4] = {14, 14, 14, 6};  // 6 body + 8 base, ..., 6 body only
    for (size_t i = 0; i < sonar.size(); ++i) {
        LONGS_EQUAL(8 + 3 * records[i % 4], sonar[i].frame.length);
        LONGS_EQUAL(31 + 30 * i, sonar[i].u32(4));
    }
    // Group 0: body ids 0, 16, 32, 48, 64, 80; base 96, 112, ..., 208.
    LONGS_EQUAL(0, sonar[0].frame.data[8]);
    LONGS_EQUAL(16, sonar[0].frame.data[11]);
    LONGS_EQUAL(96, sonar[0].frame.data[8 + 3 * 6]);
    LONGS_EQUAL(208, sonar[0].frame.data[8 + 3 * 13]);
    // Group 3: slot 3 of the body banks.
    LONGS_EQUAL(3, sonar[3].frame.data[8]);
    LONGS_EQUAL(83, sonar[3].frame.data[8 + 3 * 5]);
}

TEST(RflexDevice, StopsTheSonarWhenTurnedOff) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::sonar_run(true));
    h.run_s(0.2);
    h.send(simtest::sonar_run(false));
    h.run_us(1000);
    const size_t n = h.of(4, 2).size();
    h.run_s(0.5);
    LONGS_EQUAL(n, h.of(4, 2).size());
}

TEST(RflexDevice, SendsIrReportsWhileTheIrIsOn) {
    simtest::Harness h(simtest::world_from("box 3.7 3 0.2 2\n"));  // face 0.35 m ahead
    h.send(hex("1B 02 06 00 00 15 00 00 00 00 00 00 00 46 00 00 00 0A 00 00 00 14 00 00 00 96 02 DF 1B 03"));
    h.run_s(0.35);
    const std::vector<simtest::Decoded> ir = h.of(6, 1);
    LONGS_EQUAL(3, ir.size());
    LONGS_EQUAL(79, ir[0].frame.length);
    LONGS_EQUAL(6, ir[0].frame.data[0]);
    // IR 12 looks 7.5 deg right of ahead: bank 3, sensor 0 (offset 11 + 13 x 3 in the frame).
    const uint8_t raw = ir[0].frame.data[5 + 13 * 3];
    CHECK(raw > 90 && raw < 130);  // sqrt(4000 / ~0.35 m) = 107
    LONGS_EQUAL(0, ir[0].frame.data[5 + 13 * 0]);  // IR 0 looks backwards at nothing within 0.8 m
}

TEST(RflexDevice, LimitsTheOutgoingByteRateToTheLink) {
    sim::SimConfig config = simtest::quiet_config();
    config.link_bytes_per_s = 11520;
    simtest::Harness h(simtest::world_from(""), config);
    for (int i = 0; i < 40; ++i) h.send(simtest::sys_status_req());  // 40 x 18 = 720 bytes of replies
    h.run_s(0.03);
    // 30 ms at 11.5 bytes/ms: at most ~345 bytes, and the inbound line limits it too.
    CHECK(h.raw.size() <= 350);
    CHECK(h.raw.size() > 100);
    h.run_s(0.2);
    LONGS_EQUAL(40, h.of(1, 1).size());
}

TEST(RflexDevice, DropsWholeFramesWhenTheHostDoesNotRead) {
    simtest::Harness h(simtest::world_from(""));
    h.send(simtest::odometry_req(1000, 3));  // 2 x 34 bytes every millisecond
    for (int i = 0; i < 300; ++i) h.robot.advance_to(h.now_us += 1000);  // nobody reads
    const sim::DeviceCounters c = h.robot.counters();
    CHECK(c.tx_overflow_frames > 300);
    h.drain();
    LONGS_EQUAL(0, h.bad_frames);  // what was kept is whole frames
    CHECK(h.frames.size() >= 200);
}
