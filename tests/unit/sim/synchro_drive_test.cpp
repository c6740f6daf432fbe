// The synchro drive: acceleration and speed limits, exact odometry with zero
// slip, seeded slip, wrapping counters; and through RobotSim, the base that
// never turns and time slicing that does not change the result.
#include <CppUTest/TestHarness.h>

#include "sim/synchro_drive.hpp"
#include "sim_harness.hpp"

namespace {

constexpr double kDt = 0.001;
constexpr double kPi = 3.14159265358979323846;

void run_drive(sim::SynchroDrive& d, double seconds) {
    const long steps = std::lround(seconds / kDt);
    for (long i = 0; i < steps; ++i) d.commit(d.plan(kDt), false);
}

sim::SynchroDrive released(const sim::DriveConfig& config = sim::DriveConfig(), uint64_t seed = 1) {
    sim::SynchroDrive d;
    d.init(config, 0.0, 0.0, 0.0, seed);
    d.set_braked(false);
    return d;
}

}  // namespace

TEST_GROUP(SynchroDrive){};

TEST(SynchroDrive, RampsTheSpeedAtTheCommandedAcceleration) {
    sim::SynchroDrive d = released();
    d.command_translation(1.0, 0.5);
    run_drive(d, 0.5);
    DOUBLES_EQUAL(0.25, d.speed_mps(), 1e-9);
}

TEST(SynchroDrive, ClampsTheSpeedToTheRobotsTopSpeed) {
    sim::SynchroDrive d = released();
    d.command_translation(3.0, 1.0);
    run_drive(d, 3.0);
    DOUBLES_EQUAL(1.0, d.speed_mps(), 1e-9);
}

TEST(SynchroDrive, ClampsTheAccelerationToTheRobotsLimit) {
    sim::SynchroDrive d = released();
    d.command_translation(1.0, 10.0);
    run_drive(d, 0.2);
    DOUBLES_EQUAL(0.2, d.speed_mps(), 1e-9);  // 1 m/s^2, not 10
}

TEST(SynchroDrive, ClampsTheRotationRateAndAcceleration) {
    sim::SynchroDrive d = released();
    d.command_rotation(-10.0, 100.0);
    run_drive(d, 0.1);
    DOUBLES_EQUAL(-0.3, d.omega_radps(), 1e-9);  // 3 rad/s^2
    run_drive(d, 2.0);
    DOUBLES_EQUAL(-kPi / 2, d.omega_radps(), 1e-9);  // 90 deg/s
}

TEST(SynchroDrive, UsesTheDefaultAccelerationWhenTheCommandGivesNone) {
    sim::SynchroDrive d = released();
    d.command_translation(1.0, 0.0);
    run_drive(d, 0.4);
    DOUBLES_EQUAL(0.2, d.speed_mps(), 1e-9);  // 0.5 m/s^2
}

TEST(SynchroDrive, CountsExactlyOneMetreForAOneMetreStraightRun) {
    sim::SynchroDrive d = released();
    // 1 s up to 0.5 m/s (0.25 m), 1 s cruise (0.5 m), 1 s down (0.25 m).
    d.command_translation(0.5, 0.5);
    run_drive(d, 2.0);
    d.command_translation(0.0, 0.5);
    run_drive(d, 1.5);
    DOUBLES_EQUAL(1.0, d.x_m(), 1e-9);
    DOUBLES_EQUAL(0.0, d.y_m(), 1e-12);
    LONGS_EQUAL(103000, d.distance_counts());
    LONGS_EQUAL(0, d.bearing_counts());
}

TEST(SynchroDrive, CountsAQuarterTurnForANinetyDegreeTurn) {
    sim::SynchroDrive d = released();
    d.command_rotation(kPi / 4, kPi / 4);
    run_drive(d, 2.0);
    d.command_rotation(0.0, kPi / 4);
    run_drive(d, 1.5);
    DOUBLES_EQUAL(kPi / 2, d.heading_rad(), 1e-9);
    LONGS_EQUAL(54978, d.bearing_counts());  // 35000 x pi/2 = 54977.9
    LONGS_EQUAL(0, d.distance_counts());
    DOUBLES_EQUAL(0.0, d.x_m(), 1e-12);
}

TEST(SynchroDrive, DrivesAlongItsHeading) {
    sim::SynchroDrive d;
    d.init(sim::DriveConfig(), 1.0, 2.0, kPi / 2, 1);
    d.set_braked(false);
    d.command_translation(0.5, 0.5);
    run_drive(d, 2.0);
    DOUBLES_EQUAL(1.0, d.x_m(), 1e-9);
    DOUBLES_EQUAL(2.0 + 0.75, d.y_m(), 1e-9);
}

TEST(SynchroDrive, DoesNotMoveWhileBraked) {
    sim::SynchroDrive d;
    d.init(sim::DriveConfig(), 0.0, 0.0, 0.0, 1);  // braked at power-on
    d.command_translation(0.5, 0.5);
    d.command_rotation(0.5, 1.0);
    run_drive(d, 1.0);
    DOUBLES_EQUAL(0.0, d.x_m(), 0.0);
    DOUBLES_EQUAL(0.0, d.heading_rad(), 0.0);
    LONGS_EQUAL(0, d.distance_counts());
}

TEST(SynchroDrive, ABlockedStepStallsTheWheelsButStillTurns) {
    sim::SynchroDrive d = released();
    d.command_translation(0.5, 1.0);
    d.command_rotation(0.5, 1.0);
    run_drive(d, 0.1);
    const double x = d.x_m();
    const double heading = d.heading_rad();
    const int32_t counts = d.distance_counts();
    d.commit(d.plan(kDt), true);
    DOUBLES_EQUAL(x, d.x_m(), 0.0);
    CHECK(d.heading_rad() > heading);
    LONGS_EQUAL(counts, d.distance_counts());
    DOUBLES_EQUAL(0.0, d.speed_mps(), 0.0);
}

TEST(SynchroDrive, WrapsTheOdometryCounterAtThirtyTwoBits) {
    sim::SynchroDrive d = released();
    d.set_counts(0, 2147483000);
    d.command_translation(0.1, 1.0);
    run_drive(d, 0.2);  // about 1.5 mm = ~150 counts... and more: passes INT32_MAX
    run_drive(d, 0.1);
    CHECK(d.distance_counts() < 0);  // wrapped to the negative side
}

TEST(SynchroDrive, SlipNoiseIsDeterministicForASeedAndDiffersBetweenSeeds) {
    sim::DriveConfig noisy;
    noisy.slip_trans_m_per_sqrt_m = 0.01;
    noisy.slip_rot_rad_per_sqrt_rad = 0.01;
    noisy.slip_drift_rad_per_sqrt_m = 0.01;
    auto drive = [&](uint64_t seed) {
        sim::SynchroDrive d = released(noisy, seed);
        d.command_translation(0.5, 0.5);
        d.command_rotation(0.3, 1.0);
        run_drive(d, 3.0);
        return d;
    };
    const sim::SynchroDrive a = drive(7), b = drive(7), c = drive(8);
    DOUBLES_EQUAL(a.x_m(), b.x_m(), 0.0);
    DOUBLES_EQUAL(a.heading_rad(), b.heading_rad(), 0.0);
    CHECK(a.x_m() != c.x_m());
    // Odometry reports the wheels, which the noise does not change.
    LONGS_EQUAL(a.distance_counts(), c.distance_counts());
}

TEST(SynchroDrive, SlipMakesTheTruePoseDepartFromTheOdometry) {
    sim::DriveConfig noisy;
    noisy.slip_trans_m_per_sqrt_m = 0.02;
    sim::SynchroDrive d = released(noisy, 3);
    d.command_translation(0.5, 0.5);
    run_drive(d, 4.0);
    const double odometry_m = d.distance_counts() / 103000.0;
    CHECK(std::fabs(d.x_m() - odometry_m) > 1e-5);
    CHECK(std::fabs(d.x_m() - odometry_m) < 0.1);  // 0.02 m/sqrt(m) over 1.75 m: a few cm at most
}

// ---- through the facade ----------------------------------------------------------

TEST_GROUP(SimKinematics){};

TEST(SimKinematics, TheBaseKeepsItsHeadingWhileTheEnclosureTurns) {
    simtest::Harness h(simtest::world_from("", 3, 3, 30));
    h.send(simtest::brake_release());
    h.send(simtest::set_dir(1, 17500, 100000));  // 0.5 rad/s
    h.run_s(1.0);
    CHECK(h.robot.true_pose().theta_rad > 30 * kPi / 180 + 0.3);
    DOUBLES_EQUAL(30 * kPi / 180, h.robot.base_heading_rad(), 1e-12);
}

TEST(SimKinematics, ResultsDoNotDependOnHowTheCallerSlicesTime) {
    auto drive = [](uint64_t slice_us) {
        simtest::Harness h(simtest::world_from(""));
        h.send(simtest::brake_release());
        h.send(simtest::set_dir(0, 30000, 51500));
        h.send(simtest::set_dir(1, 10000, 100000));
        h.run_us(2000000, slice_us);
        return h.robot.true_pose();
    };
    const sim::Pose a = drive(1000), b = drive(333), c = drive(20000);
    DOUBLES_EQUAL(a.x_m, b.x_m, 0.0);
    DOUBLES_EQUAL(a.x_m, c.x_m, 0.0);
    DOUBLES_EQUAL(a.theta_rad, c.theta_rad, 0.0);
    CHECK(a.x_m > 3.2);
}
