// The rFLEX link on the fake serial port and the fake clock: start-up,
// pacing, the 10 Hz velocity pair, health (stale, re-init, down), bumps,
// odometry, TX back-pressure, shutdown. Expected bytes are the fact sheet's
// worked examples (section 6), written out here by hand.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <string>
#include <vector>

#include "fakes/fake_hal.hpp"
#include "hal/clock.hpp"
#include "hal/serial.hpp"
#include "rflex/rflex_link.hpp"
#include "unit/drivers/rflex_test_bytes.hpp"

using rflex_test::Bytes;
using rflex_test::hex;
using rflex_test::ReportBuilder;
using rflex_test::to_hex;

namespace {

constexpr uint64_t kTick_us = 10000;

// Fact sheet section 6, as the reference drivers send them.
const char* const kOdometryOn = "1B 02 02 00 22 08 00 01 86 A0 00 00 00 03 0C 1B 03";
const char* const kDioOn = "1B 02 05 00 00 04 00 01 86 A0 26 1B 03";
const char* const kDefaults = "1B 02 02 00 0A 00 08 1B 03";
const char* const kInitAxis0 = "1B 02 02 00 07 0E 00 00 00 00 00 00 00 C9 2C 00 00 00 00 00 EE 1B 03";
const char* const kInitAxis1 = "1B 02 02 00 07 0E 01 00 00 00 00 00 00 02 53 00 00 00 00 00 5B 1B 03";
const char* const kBrakeOff = "1B 02 02 00 0C 00 0E 1B 03";
const char* const kBrakeOn = "1B 02 02 00 0B 00 09 1B 03";
const char* const kSonarOn = "1B 02 04 04 00 0D 00 00 75 30 00 00 00 00 00 00 00 00 02 4A 1B 03";
const char* const kSonarOff = "1B 02 04 04 00 0D 00 00 00 00 00 00 00 00 00 00 00 00 00 0D 1B 03";
const char* const kIrOff = "1B 02 06 00 00 15 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 13 1B 03";
const char* const kOdometryOff = "1B 02 02 00 22 08 00 00 00 00 00 00 00 00 28 1B 03";
const char* const kDioOff = "1B 02 05 00 00 04 00 00 00 00 01 1B 03";  // 05^00^00^04 = 01
const char* const kStatusRequest = "1B 02 01 00 01 00 00 1B 03";
// v = 0.1 m/s with PL's 0.5 m/s^2 (section 6 (a), PL variant).
const char* const kTransTenth = "1B 02 02 00 07 0E 00 00 00 28 3C 00 00 C9 2C 00 00 75 30 01 BE 1B 03";
// v = 0 with 0.5 m/s^2: 0B ^C9 ^2C ^75 ^30 ^01 = AA.
const char* const kTransZero = "1B 02 02 00 07 0E 00 00 00 00 00 00 00 C9 2C 00 00 75 30 01 AA 1B 03";
const char* const kRotZero = "1B 02 02 00 07 0E 01 00 00 00 00 00 01 86 A0 00 00 88 B8 01 1C 1B 03";

std::string hx(const char* text) { return to_hex(hex(text)); }

// Splits what the link wrote into frames: the link never sends 0x1B inside a
// frame, so each frame is exactly LEN + 9 bytes from ESC STX to ESC ETX.
std::vector<std::string> split_frames(const std::string& written) {
    std::vector<std::string> frames;
    size_t i = 0;
    while (i < written.size()) {
        if (written.size() - i < 9 || uint8_t(written[i]) != 0x1B || uint8_t(written[i + 1]) != 0x02) {
            frames.push_back("<bad at " + std::to_string(i) + ">");
            return frames;
        }
        const size_t size = uint8_t(written[i + 5]) + 9u;
        if (i + size > written.size() || uint8_t(written[i + size - 2]) != 0x1B || uint8_t(written[i + size - 1]) != 0x03) {
            frames.push_back("<bad at " + std::to_string(i) + ">");
            return frames;
        }
        frames.push_back(to_hex(written.substr(i, size)));
        i += size;
    }
    return frames;
}

Bytes mot(uint8_t axis, int32_t position, int32_t velocity) {
    ReportBuilder b(2, 0x21);
    b.u32(0).u32(0).u8(axis).s32(position).s32(velocity).u32(0).u32(0);
    return b.wire();
}

Bytes sonar_report(uint8_t id, uint16_t raw) {
    ReportBuilder b(4, 2);
    b.u32(0).u32(0).u8(id).u16(raw);
    return b.wire();
}

Bytes dio(uint8_t address, uint16_t data) {
    ReportBuilder b(5, 1);
    b.u32(0).u8(address).u16(data);
    return b.wire();
}

void inject(const Bytes& bytes) { fake::serial::inject_rx(bytes.data(), bytes.size()); }

}  // namespace

TEST_GROUP(RflexLink) {
    drv::rflex::LinkConfig config;
    drv::rflex::RflexLink* link = nullptr;
    hal::SerialPort port = hal::kNoSerialPort;
    bool robot_alive = true;  // the simulated robot streams odometry and sonar
    int32_t distance_counts = 0;
    int32_t bearing_counts = 0;
    uint64_t next_report_us = 0;

    void setup() override {
        fake::clock::reset();
        fake::serial::reset();
        (void)hal::serial_open("/dev/ttyR0", hal::SerialConfig{}, &port);
        link = new drv::rflex::RflexLink(config);
    }
    void teardown() override {
        delete link;
        fake::serial::reset();
        fake::clock::reset();
    }
    uint64_t now() const { return hal::clock_now_us(); }
    // One superloop tick: the robot's reports (every 100 ms), then poll, then 10 ms pass.
    void tick(int n = 1) {
        for (int i = 0; i < n; ++i) {
            if (robot_alive && now() >= next_report_us) {
                inject(mot(0, distance_counts, 0));
                inject(mot(1, bearing_counts, 0));
                inject(sonar_report(0x11, 1476));
                next_report_us = now() + 100000;
            }
            link->poll(now());
            fake::clock::advance_us(kTick_us);
        }
    }
    void start_until_ok() {
        link->begin(port, now());
        tick(7);  // the seven start-up frames, one per tick
        tick(10);
        STRCMP_EQUAL("ok", drv::rflex::health_name(link->health()));
        fake::serial::clear_written();
    }
    std::vector<std::string> frames() { return split_frames(fake::serial::written()); }
    bool wrote(const char* frame) {
        for (const auto& f : frames()) {
            if (f == hx(frame)) return true;
        }
        return false;
    }
};

TEST(RflexLink, StartUpSendsTheSequenceOfSectionEightInOrder) {
    robot_alive = false;
    link->begin(port, now());
    tick(7);
    const std::vector<std::string> expected = {hx(kOdometryOn), hx(kDioOn),   hx(kDefaults), hx(kInitAxis0),
                                               hx(kInitAxis1),  hx(kBrakeOff), hx(kSonarOn)};
    const auto got = frames();
    LONGS_EQUAL(expected.size(), got.size());
    for (size_t i = 0; i < expected.size(); ++i) {
        STRCMP_EQUAL(expected[i].c_str(), got[i].c_str());
    }
}

TEST(RflexLink, SendsOneFramePerTick) {
    link->begin(port, now());
    tick(1);
    LONGS_EQUAL(1, frames().size());
    tick(1);
    LONGS_EQUAL(2, frames().size());
}

TEST(RflexLink, IsInitializingUntilTheStartUpIsOutAndReportsArrive) {
    robot_alive = false;
    link->begin(port, now());
    tick(7);
    STRCMP_EQUAL("initializing", drv::rflex::health_name(link->health()));
    robot_alive = true;
    tick(2);
    STRCMP_EQUAL("ok", drv::rflex::health_name(link->health()));
}

TEST(RflexLink, SendsTheVelocityPairEveryHundredMilliseconds) {
    start_until_ok();
    link->command_velocity(0.1, 0.0);
    std::vector<uint64_t> translation_us, rotation_us;
    for (int i = 0; i < 40; ++i) {
        const size_t before = fake::serial::written().size();
        const uint64_t t = now();
        tick();
        const auto sent = split_frames(fake::serial::written().substr(before));
        for (const auto& f : sent) {
            if (f == hx(kTransTenth)) translation_us.push_back(t);
            if (f == hx(kRotZero)) rotation_us.push_back(t);
        }
        CHECK(sent.size() <= 1);  // pacing: one frame per tick
    }
    LONGS_EQUAL(4, translation_us.size());
    LONGS_EQUAL(4, rotation_us.size());
    for (size_t i = 1; i < translation_us.size(); ++i) {
        LONGS_EQUAL(100000, translation_us[i] - translation_us[i - 1]);
    }
    LONGS_EQUAL(10000, rotation_us[0] - translation_us[0]);
}

TEST(RflexLink, SendsExplicitZerosToStop) {
    start_until_ok();
    link->command_velocity(0.1, 0.0);
    tick(10);
    fake::serial::clear_written();
    link->stop();
    tick(2);
    const auto got = frames();
    LONGS_EQUAL(2, got.size());
    STRCMP_EQUAL(hx(kTransZero).c_str(), got[0].c_str());
    STRCMP_EQUAL(hx(kRotZero).c_str(), got[1].c_str());
    STRCMP_EQUAL("stop", link->stop_reason());
}

TEST(RflexLink, KeepsSendingZerosWhenNothingIsCommanded) {
    start_until_ok();
    tick(20);
    int zeros = 0;
    for (const auto& f : frames()) zeros += f == hx(kTransZero);
    LONGS_EQUAL(2, zeros);
}

TEST(RflexLink, AsksForSystemStatusAboutOncePerSecond) {
    start_until_ok();
    tick(300);
    int requests = 0;
    for (const auto& f : frames()) requests += f == hx(kStatusRequest);
    LONGS_EQUAL(3, requests);
}

TEST(RflexLink, ClampsCommandsToTheConfiguredLimits) {
    start_until_ok();
    link->command_velocity(5.0, -10.0);
    DOUBLES_EQUAL(1.0, link->commanded_v_mps(), 1e-12);
    DOUBLES_EQUAL(-drv::rflex::kPi / 2, link->commanded_omega_radps(), 1e-12);
}

TEST(RflexLink, GoesStaleWhenOdometryIsOlderThan300Milliseconds) {
    start_until_ok();
    link->command_velocity(0.3, 0.1);
    robot_alive = false;
    tick(30);  // the last report was at most 100 ms before
    STRCMP_EQUAL("stale", drv::rflex::health_name(link->health()));
    DOUBLES_EQUAL(0.0, link->commanded_v_mps(), 0.0);
    DOUBLES_EQUAL(0.0, link->commanded_omega_radps(), 0.0);
    STRCMP_EQUAL("link stale: no odometry", link->stop_reason());
    LONGS_EQUAL(1, link->counters().stale_events);
}

TEST(RflexLink, CommandsZeroNoLaterThan300MillisecondsAfterTheLastOdometry) {
    start_until_ok();
    link->command_velocity(0.3, 0.0);
    tick(10);  // a report pair arrives in these ticks
    robot_alive = false;
    const uint64_t last_report_us = link->odometry().stamp_us;
    // Every poll up to 290 ms of silence leaves it ok; the poll at 300 ms commands zero.
    while (now() - last_report_us <= 300000) {
        STRCMP_EQUAL("ok", drv::rflex::health_name(link->health()));
        tick();
    }
    STRCMP_EQUAL("stale", drv::rflex::health_name(link->health()));
    LONGS_EQUAL(300000, now() - kTick_us - last_report_us);  // the poll that found it was at exactly 300 ms
    DOUBLES_EQUAL(0.0, link->commanded_v_mps(), 0.0);
}

TEST(RflexLink, SendsZerosThenTheStartUpSequenceAgainWhenStale) {
    start_until_ok();
    link->command_velocity(0.3, 0.0);
    robot_alive = false;
    size_t before = 0;
    for (int i = 0; i < 60 && link->health() == drv::rflex::Health::ok; ++i) {
        before = fake::serial::written().size();
        tick();
    }
    tick(8);  // with the tick that found it stale: 9 frames
    const auto got = split_frames(fake::serial::written().substr(before));
    LONGS_EQUAL(9, got.size());
    STRCMP_EQUAL(hx(kTransZero).c_str(), got[0].c_str());
    STRCMP_EQUAL(hx(kRotZero).c_str(), got[1].c_str());
    STRCMP_EQUAL(hx(kOdometryOn).c_str(), got[2].c_str());
    STRCMP_EQUAL(hx(kSonarOn).c_str(), got[8].c_str());
}

TEST(RflexLink, IgnoresMotionCommandsWhileStale) {
    start_until_ok();
    robot_alive = false;
    tick(40);
    link->command_velocity(0.3, 0.0);
    DOUBLES_EQUAL(0.0, link->commanded_v_mps(), 0.0);
}

TEST(RflexLink, StaysStaleWhenReportsReturnBeforeTheReinitIsOut) {
    start_until_ok();
    robot_alive = false;
    for (int i = 0; i < 60 && link->health() == drv::rflex::Health::ok; ++i) tick();
    robot_alive = true;
    next_report_us = 0;
    tick(3);  // reports arrive, but the re-init (9 frames) is not out yet
    STRCMP_EQUAL("stale", drv::rflex::health_name(link->health()));
}

TEST(RflexLink, RecoversOnlyAfterTheReinitAndFreshReports) {
    start_until_ok();
    robot_alive = false;
    for (int i = 0; i < 60 && link->health() == drv::rflex::Health::ok; ++i) tick();
    tick(12);  // the re-init is out; the robot is still silent
    STRCMP_EQUAL("stale", drv::rflex::health_name(link->health()));
    robot_alive = true;
    next_report_us = 0;
    tick(2);
    STRCMP_EQUAL("ok", drv::rflex::health_name(link->health()));
    link->command_velocity(0.1, 0.0);
    DOUBLES_EQUAL(0.1, link->commanded_v_mps(), 1e-12);
}

TEST(RflexLink, RetriesTheReinitWhileTheRobotStaysSilent) {
    start_until_ok();
    robot_alive = false;
    tick(300);
    CHECK(link->counters().reinits >= 3);
    STRCMP_EQUAL("stale", drv::rflex::health_name(link->health()));
}

TEST(RflexLink, GoesStaleWhenSonarReportsStop) {
    start_until_ok();
    for (int i = 0; i < 300; ++i) {  // odometry keeps coming, sonar does not
        if (i % 10 == 0) {
            inject(mot(0, 0, 0));
            inject(mot(1, 0, 0));
        }
        link->poll(now());
        fake::clock::advance_us(kTick_us);
    }
    STRCMP_EQUAL("stale", drv::rflex::health_name(link->health()));
    STRCMP_EQUAL("link stale: no sonar", link->stop_reason());
}

TEST(RflexLink, ABumpStopsAtOnceAndNamesThePanel) {
    start_until_ok();
    link->command_velocity(0.1, 0.0);
    tick(3);
    fake::serial::clear_written();
    inject(dio(0x42, 0x0005));
    tick(1);
    const auto got = frames();
    LONGS_EQUAL(1, got.size());
    STRCMP_EQUAL(hx(kTransZero).c_str(), got[0].c_str());
    LONGS_EQUAL(1 << 2, link->bumps().pressed_panels);
    LONGS_EQUAL(0x5, link->bumps().zones[2]);
    STRCMP_CONTAINS("panel 2", link->stop_reason());
}

TEST(RflexLink, RefusesForwardMotionWhileABumpIsPressed) {
    start_until_ok();
    inject(dio(0x47, 0x0001));
    tick(1);
    link->command_velocity(0.2, 0.3);
    DOUBLES_EQUAL(0.0, link->commanded_v_mps(), 0.0);
    DOUBLES_EQUAL(0.3, link->commanded_omega_radps(), 1e-12);
    STRCMP_EQUAL("bump: forward refused", link->stop_reason());
}

TEST(RflexLink, AllowsBackingAwayFromABump) {
    start_until_ok();
    inject(dio(0x40, 0x0008));
    tick(1);
    link->command_velocity(-0.1, 0.0);
    DOUBLES_EQUAL(-0.1, link->commanded_v_mps(), 1e-12);
}

TEST(RflexLink, AcceptsForwardMotionAgainOnceTheBumpIsReleased) {
    start_until_ok();
    inject(dio(0x40, 0x0008));
    tick(1);
    inject(dio(0x40, 0x0000));
    tick(1);
    LONGS_EQUAL(0, link->bumps().pressed_panels);
    link->command_velocity(0.2, 0.0);
    DOUBLES_EQUAL(0.2, link->commanded_v_mps(), 1e-12);
}

TEST(RflexLink, AHangUpTakesTheLinkDown) {
    start_until_ok();
    link->command_velocity(0.1, 0.0);
    fake::serial::hang_up();
    tick(1);
    STRCMP_EQUAL("down", drv::rflex::health_name(link->health()));
    DOUBLES_EQUAL(0.0, link->commanded_v_mps(), 0.0);
    STRCMP_EQUAL("link down: hang-up", link->stop_reason());
    LONGS_EQUAL(1, link->counters().serial_errors);
}

TEST(RflexLink, AReadErrorTakesTheLinkDown) {
    start_until_ok();
    fake::serial::inject_read_status(hal::Status::error, 5);
    tick(1);
    STRCMP_EQUAL("down", drv::rflex::health_name(link->health()));
    STRCMP_EQUAL("link down: serial error", link->stop_reason());
}

TEST(RflexLink, TheFirstOdometryPairSetsTheReference) {
    distance_counts = 500000;
    bearing_counts = -12345;
    start_until_ok();
    const auto& o = link->odometry();
    CHECK_TRUE(o.valid);
    DOUBLES_EQUAL(0.0, o.x_m, 0.0);
    DOUBLES_EQUAL(0.0, o.y_m, 0.0);
    DOUBLES_EQUAL(0.0, o.theta_rad, 0.0);
}

TEST(RflexLink, IntegratesOneMetreStraightAhead) {
    start_until_ok();
    distance_counts += 103000;
    tick(10);
    DOUBLES_EQUAL(1.0, link->odometry().x_m, 1e-9);
    DOUBLES_EQUAL(0.0, link->odometry().y_m, 1e-9);
}

TEST(RflexLink, IntegratesAQuarterTurnInPlace) {
    start_until_ok();
    bearing_counts += 54978;  // 35000 x pi/2 = 54977.9
    tick(10);
    DOUBLES_EQUAL(drv::rflex::kPi / 2, link->odometry().theta_rad, 1e-5);
    DOUBLES_EQUAL(0.0, link->odometry().x_m, 1e-12);
}

TEST(RflexLink, UsesTheMidpointHeadingOnAnArc) {
    // One step of 1 m while turning 90 deg: heading pi/4 for the step, so
    // x = y = cos(45 deg) = 0.70711 (the first-heading rule would give x = 1).
    start_until_ok();
    distance_counts += 103000;
    bearing_counts += 54978;
    tick(10);
    DOUBLES_EQUAL(0.707107, link->odometry().x_m, 1e-5);
    DOUBLES_EQUAL(0.707107, link->odometry().y_m, 1e-5);
    DOUBLES_EQUAL(drv::rflex::kPi / 2, link->odometry().theta_rad, 1e-5);
}

TEST(RflexLink, HandlesTheWrapOfThe32BitDistanceCounter) {
    distance_counts = 2147483000;
    start_until_ok();
    distance_counts = int32_t(uint32_t(2147483000) + 103000u);  // wraps negative
    tick(10);
    DOUBLES_EQUAL(1.0, link->odometry().x_m, 1e-9);
}

TEST(RflexLink, DiscardsAnImplausibleOdometryStep) {
    start_until_ok();
    distance_counts += 103000 * 60;  // 60 m in 100 ms
    tick(10);
    DOUBLES_EQUAL(0.0, link->odometry().x_m, 0.0);
    LONGS_EQUAL(1, link->counters().odometry_jumps);
}

TEST(RflexLink, ReportsTheVelocitiesOfTheMotionReports) {
    start_until_ok();
    inject(mot(0, 0, 20600));
    inject(mot(1, 0, -17500));
    tick(1);
    DOUBLES_EQUAL(0.2, link->odometry().v_mps, 1e-12);
    DOUBLES_EQUAL(-0.5, link->odometry().omega_radps, 1e-12);
}

TEST(RflexLink, KeepsSonarReadingsWithTheirValidity) {
    start_until_ok();
    inject(sonar_report(0x60, 100));  // base sonar 24 at 0.068 m: too close
    tick(1);
    DOUBLES_EQUAL(1.0, link->sonar(5).range_m, 1e-12);  // id 0x11 from the robot's stream
    CHECK_TRUE(link->sonar(5).valid);
    CHECK(link->sonar(5).stamp_us > 0);
    CHECK_FALSE(link->sonar(24).valid);
    LONGS_EQUAL(100, link->sonar(24).raw);
}

TEST(RflexLink, ReadsBatteryAndBrakeFromSystemStatus) {
    start_until_ok();
    ReportBuilder b(1, 1);
    b.u32(0).u32(2280).u8(0);
    inject(b.wire());
    tick(1);
    DOUBLES_EQUAL(24.0, link->battery_v(), 1e-9);
    CHECK_FALSE(link->brake_engaged());
}

TEST(RflexLink, DropsFramesWithABadChecksumAndCountsThem) {
    start_until_ok();
    Bytes bad = dio(0x42, 0x0001);
    bad[bad.size() - 3] ^= 0xFF;
    inject(bad);
    tick(1);
    LONGS_EQUAL(0, link->bumps().pressed_panels);
    LONGS_EQUAL(1, link->counters().checksum_errors);
}

TEST(RflexLink, CountsNudgedVelocities) {
    start_until_ok();
    link->command_velocity(10267.0 / 103000.0, 0.0);  // 0x281B counts
    tick(10);
    CHECK(link->counters().nudges >= 1);
    for (const auto& f : frames()) CHECK(f.find("28 1B") == std::string::npos);
}

TEST(RflexLink, KeepsBytesAWriteWouldBlockForTheNextTick) {
    robot_alive = false;
    fake::serial::set_write_capacity(0);
    link->begin(port, now());
    tick(2);
    LONGS_EQUAL(0, fake::serial::written().size());
    CHECK(link->counters().tx_would_block >= 1);
    CHECK(link->tx_pending_bytes() > 0);
    fake::serial::set_write_capacity(SIZE_MAX);
    tick(1);
    const auto got = frames();
    LONGS_EQUAL(3, got.size());
    STRCMP_EQUAL(hx(kOdometryOn).c_str(), got[0].c_str());
    STRCMP_EQUAL(hx(kDioOn).c_str(), got[1].c_str());
    STRCMP_EQUAL(hx(kDefaults).c_str(), got[2].c_str());
}

TEST(RflexLink, SendsTheRestOfAFrameAfterAShortWrite) {
    robot_alive = false;
    fake::serial::set_write_capacity(5);
    link->begin(port, now());
    tick(4);  // 20 bytes written of the 4 frames queued meanwhile
    LONGS_EQUAL(20, fake::serial::written().size());
    fake::serial::set_write_capacity(SIZE_MAX);
    tick(1);
    const auto got = frames();
    LONGS_EQUAL(5, got.size());
    STRCMP_EQUAL(hx(kOdometryOn).c_str(), got[0].c_str());
    STRCMP_EQUAL(hx(kDioOn).c_str(), got[1].c_str());
}

TEST(RflexLink, AFullTxRingDropsWholeFramesAndCountsThem) {
    start_until_ok();
    fake::serial::set_write_capacity(0);
    tick(400);
    CHECK(link->counters().tx_dropped_frames > 0);
    CHECK(link->tx_pending_bytes() <= drv::rflex::RflexLink::kTxRing_bytes);
    fake::serial::set_write_capacity(SIZE_MAX);
    tick(1);
    for (const auto& f : frames()) CHECK(f[0] != '<');  // every frame whole
    CHECK(frames().size() > 5);
}

TEST(RflexLink, ShutdownSendsTheSequenceOfSectionEightAndFinishes) {
    start_until_ok();
    link->command_velocity(0.1, 0.0);
    link->begin_shutdown(now());
    CHECK_FALSE(link->shutdown_done());
    tick(8);
    const std::vector<std::string> expected = {hx(kTransZero), hx(kRotZero),     hx(kSonarOff), hx(kIrOff),
                                               hx(kOdometryOff), hx(kDioOff), hx(kDefaults), hx(kBrakeOn)};
    const auto got = frames();
    LONGS_EQUAL(expected.size(), got.size());
    for (size_t i = 0; i < expected.size(); ++i) {
        STRCMP_EQUAL(expected[i].c_str(), got[i].c_str());
    }
    CHECK_TRUE(link->shutdown_done());
    tick(20);
    LONGS_EQUAL(expected.size(), frames().size());  // nothing more after it
}

TEST(RflexLink, ShutdownFinishesAfterItsTimeoutWhenThePortNeverDrains) {
    start_until_ok();
    fake::serial::set_write_capacity(0);
    link->begin_shutdown(now());
    tick(50);
    CHECK_FALSE(link->shutdown_done());
    tick(60);
    CHECK_TRUE(link->shutdown_done());
}

TEST(RflexLink, EstopSendsZerosThenTheBrakeAndRefusesMotion) {
    start_until_ok();
    link->command_velocity(0.1, 0.0);
    tick(3);
    fake::serial::clear_written();
    link->estop();
    tick(3);
    const auto got = frames();
    LONGS_EQUAL(3, got.size());
    STRCMP_EQUAL(hx(kTransZero).c_str(), got[0].c_str());
    STRCMP_EQUAL(hx(kRotZero).c_str(), got[1].c_str());
    STRCMP_EQUAL(hx(kBrakeOn).c_str(), got[2].c_str());
    link->command_velocity(0.1, 0.0);
    DOUBLES_EQUAL(0.0, link->commanded_v_mps(), 0.0);
    STRCMP_EQUAL("estop", link->stop_reason());
}

TEST(RflexLink, ClearingTheEstopReleasesTheBrakeAndAcceptsMotion) {
    start_until_ok();
    link->estop();
    tick(5);
    fake::serial::clear_written();
    link->clear_estop();
    tick(1);
    CHECK_TRUE(wrote(kBrakeOff));
    link->command_velocity(0.1, 0.0);
    DOUBLES_EQUAL(0.1, link->commanded_v_mps(), 1e-12);
}

TEST(RflexLink, AnEstopDuringStartUpKeepsTheBrakeOn) {
    robot_alive = false;
    link->begin(port, now());
    tick(2);
    link->estop();
    tick(10);
    CHECK_FALSE(wrote(kBrakeOff));
    CHECK_TRUE(wrote(kBrakeOn));
}
