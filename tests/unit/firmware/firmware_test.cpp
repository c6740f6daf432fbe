// The firmware's own rules on the fakes: the console's manual drive and
// its refusals, a stale link ending a drive for good, and the panic stop's
// bytes on the wire.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <string>

#include "fakes/fake_hal.hpp"
#include "firmware.hpp"
#include "firmware_fixture.hpp"
#include "log/log.hpp"
#include "unit/drivers/rflex_test_bytes.hpp"

using rflex_test::hex;
using rflex_test::to_hex;

namespace {

// Fact sheet section 6: BRAKE_SET; the zero pair with PL's 0.5 m/s^2.
const char* const kBrakeOn = "1B 02 02 00 0B 00 09 1B 03";
const char* const kTransZero = "1B 02 02 00 07 0E 00 00 00 00 00 00 00 C9 2C 00 00 75 30 01 AA 1B 03";
const char* const kRotZero = "1B 02 02 00 07 0E 01 00 00 00 00 00 01 86 A0 00 00 88 B8 01 1C 1B 03";

}  // namespace

TEST_GROUP(Firmware) {
    fw::Firmware* firmware = nullptr;
    firmware_fixture::Robot robot;
    char why[128] = {};

    void setup() override {
        firmware_fixture::reset_fakes();
        firmware = new fw::Firmware();
        CHECK_TRUE(firmware->start(fw::FirmwareSetup{"/dev/ttyR0", nullptr, fw::CameraKind::none, nullptr},
                                   fw::Parameters{}));
    }
    void teardown() override {
        delete firmware;
        firmware_fixture::reset_fakes();
    }
    void run_ticks(int ticks) {
        robot.ticks_left = ticks;
        firmware->run(firmware_fixture::Robot::step, &robot);
    }
    std::string written() { return to_hex(fake::serial::written()); }
};

TEST(Firmware, RefusesToDriveBeforeTheLinkIsUp) {
    CHECK_FALSE(firmware->drive(0.2, 0.0, why, sizeof why));
    STRCMP_EQUAL("link is initializing", why);
}

TEST(Firmware, DrivesOnceTheLinkIsOk) {
    run_ticks(30);
    CHECK_TRUE_TEXT(firmware->drive(0.2, 0.1, why, sizeof why), why);
    STRCMP_EQUAL("driving", fw::mission_state_name(firmware->state()));
    run_ticks(20);
    DOUBLES_EQUAL(0.2, firmware->link().commanded_v_mps(), 1e-9);
}

TEST(Firmware, RefusesASpeedBeyondTheRobotsLimitsNamingIt) {
    run_ticks(30);
    CHECK_FALSE(firmware->drive(1.5, 0.0, why, sizeof why));
    STRCMP_CONTAINS("v 1.5 m/s", why);
    CHECK_FALSE(firmware->drive(0.1, 3.0, why, sizeof why));
    STRCMP_CONTAINS("omega 3 rad/s", why);
    STRCMP_EQUAL("idle", fw::mission_state_name(firmware->state()));
}

TEST(Firmware, AStaleLinkEndsADriveForGood) {
    run_ticks(30);
    CHECK_TRUE(firmware->drive(0.2, 0.0, why, sizeof why));
    robot.alive = false;
    run_ticks(40);
    STRCMP_EQUAL("stopped", fw::mission_state_name(firmware->state()));
    STRCMP_EQUAL("link stale", firmware->stop_reason());
    robot.alive = true;  // the robot comes back: the link recovers, the robot stays still
    run_ticks(300);
    STRCMP_EQUAL("ok", drv::rflex::health_name(firmware->link().health()));
    STRCMP_EQUAL("stopped", fw::mission_state_name(firmware->state()));
    DOUBLES_EQUAL(0.0, firmware->link().commanded_v_mps(), 0.0);
}

TEST(Firmware, EstopLatchesUntilReleased) {
    run_ticks(30);
    firmware->estop("estop command");
    CHECK_FALSE(firmware->drive(0.2, 0.0, why, sizeof why));
    STRCMP_CONTAINS("latched", why);
    firmware->release();
    CHECK_TRUE_TEXT(firmware->drive(0.2, 0.0, why, sizeof why), why);
}

// Every command that moves the robot asks the link first: drive (above),
// localize (it revolves the robot) and go.
TEST(Firmware, RefusesToLocalizeBeforeTheLinkIsUp) {
    CHECK_FALSE(firmware->localize(why, sizeof why));
    STRCMP_EQUAL("link is initializing", why);
    STRCMP_EQUAL("idle", fw::mission_state_name(firmware->state()));
}

TEST(Firmware, RefusesToLocalizeWhileAnEmergencyStopIsLatched) {
    run_ticks(30);
    firmware->estop("estop command");
    CHECK_FALSE(firmware->localize(why, sizeof why));
    STRCMP_CONTAINS("emergency stop is latched", why);
}

TEST(Firmware, RefusesToGoBeforeTheLinkIsUp) {
    firmware->set_pose(app::localization::Pose2{1.0, 2.0, 0.0});
    firmware->set_goal(3.0, 2.0);
    CHECK_FALSE(firmware->go(why, sizeof why));
    STRCMP_EQUAL("link is initializing", why);
    CHECK_FALSE(firmware->state() == fw::MissionState::navigating);
}

TEST(Firmware, RefusesToGoWhileAnEmergencyStopIsLatchedAndGoesOnceReleased) {
    run_ticks(30);
    firmware->set_pose(app::localization::Pose2{1.0, 2.0, 0.0});
    firmware->set_goal(3.0, 2.0);
    firmware->estop("estop command");
    CHECK_FALSE(firmware->go(why, sizeof why));
    STRCMP_CONTAINS("emergency stop is latched", why);
    firmware->release();
    CHECK_TRUE_TEXT(firmware->go(why, sizeof why), why);
    STRCMP_EQUAL("navigating", fw::mission_state_name(firmware->state()));
}

TEST(Firmware, PanicStopWritesTheZeroPairAndTheBrakeAtOnce) {
    run_ticks(30);
    fake::serial::clear_written();
    firmware->panic_stop();  // no tick follows
    STRCMP_EQUAL((to_hex(hex(kTransZero)) + " " + to_hex(hex(kRotZero)) + " " + to_hex(hex(kBrakeOn))).c_str(),
                 written().c_str());
}

TEST(Firmware, StatusReportsTheContractKeys) {
    run_ticks(30);
    char line[512];
    firmware->format_status(line, sizeof line);
    for (const char* key : {"state=", " x=", " y=", " theta=", " goal_x=", " goal_y=", " v=", " omega=",
                            " controller=", " battery_v=", " link=ok", " reason="}) {
        STRCMP_CONTAINS(key, line);
    }
}

TEST(Firmware, ReopensAVanishedLinkOnceASecondAndStartsItAgain) {
    run_ticks(30);
    fake::serial::hang_up();
    fake::serial::fail_next_open(ENODEV);  // the first reopen, at once, finds no device
    run_ticks(5);
    STRCMP_EQUAL("down", drv::rflex::health_name(firmware->link().health()));
    run_ticks(90);  // no second attempt within the second
    STRCMP_EQUAL("down", drv::rflex::health_name(firmware->link().health()));
    run_ticks(100);  // the attempt a second later opens it; begin() runs, reports flow
    STRCMP_EQUAL("ok", drv::rflex::health_name(firmware->link().health()));
    CHECK_TRUE(firmware->link().counters().reinits >= 2);
}

TEST(Firmware, RefusesToSetAStartUpParameterAtRunTime) {
    char why_text[160];
    CHECK_FALSE(firmware->set_parameter("camera.theta_deg", "30", why_text, sizeof why_text));
    STRCMP_EQUAL("camera.theta_deg is read at start-up only: put it in the --config file", why_text);
    DOUBLES_EQUAL(40.0, firmware->parameters().camera.theta_deg, 0.0);
}

TEST(Firmware, BuildsTheLinkFromItsParameters) {
    fw::Parameters parameters;
    parameters.rflex.max_v_mps = 0.5;
    fw::Firmware other;
    fake::serial::reset();
    CHECK_TRUE(other.start(fw::FirmwareSetup{"/dev/ttyR1", nullptr, fw::CameraKind::none, nullptr}, parameters));
    DOUBLES_EQUAL(0.5, other.link().config().max_v_mps, 0.0);
}
