// The motion and the navigation law (thesis eqs. 5.2-5.4) and the speed
// profile of section 5.5, on hand-checked numbers.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "nav/angles.hpp"
#include "nav/law.hpp"

using app::nav::LawConfig;
using app::nav::Point2;
using app::nav::Pose2;

namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double degrees) { return degrees * kPi / 180.0; }

}  // namespace

TEST_GROUP(NavLaw) {
    LawConfig config;
};

TEST(NavLaw, UsesTheThesisConstantsByDefault) {
    DOUBLES_EQUAL(1.6, config.k_w_per_s, 0.0);
    DOUBLES_EQUAL(0.10, config.cruise_speed_mps, 0.0);
    DOUBLES_EQUAL(0.50, config.slowdown_radius_m, 0.0);
    DOUBLES_EQUAL(0.05, config.stop_radius_m, 0.0);
}

TEST(NavLaw, TargetDirectionOfEq53TakesPhiPlusPiWhenPhiIsNotAboveTheHeading) {
    // The first experiment's start (section 5.5): (5.19, 2.67), 209.67 deg.
    // phi = atan2(2.67, 5.19) = 27.2236 deg <= 209.67, so theta_t* = 207.2236 deg.
    const double phi = std::atan2(2.67, 5.19);
    DOUBLES_EQUAL(27.2236, phi * 180.0 / kPi, 1e-4);
    DOUBLES_EQUAL(phi + kPi, app::nav::thesis_target_direction_rad(5.19, 2.67, deg(209.67)), 1e-12);
}

TEST(NavLaw, TargetDirectionOfEq53TakesPhiMinusPiWhenPhiIsAboveTheHeading) {
    // Robot at (1, 1) heading 10 deg: phi = 45 deg > 10 deg, theta_t* = -135 deg.
    DOUBLES_EQUAL(deg(-135.0), app::nav::thesis_target_direction_rad(1.0, 1.0, deg(10.0)), 1e-12);
}

TEST(NavLaw, Atan2TargetDirectionEqualsEq53ModuloTwoPiForAGoalAtTheOrigin) {
    const Point2 origin{0.0, 0.0};
    const double xs[] = {5.19, -2.0, -0.5, 3.0, 0.7};
    const double ys[] = {2.67, 1.5, -4.0, -0.1, 2.0};
    const double headings[] = {209.67, 0.0, 359.0, 90.0, 181.0};
    for (int i = 0; i < 5; ++i) {
        const Pose2 pose{xs[i], ys[i], deg(headings[i])};
        const double thesis = app::nav::thesis_target_direction_rad(xs[i], ys[i], deg(headings[i]));
        DOUBLES_EQUAL(app::nav::wrap_2pi(thesis), app::nav::target_direction_rad(pose, origin), 1e-12);
    }
}

TEST(NavLaw, TargetDirectionPointsFromTheRobotToTheGoal) {
    // From (1, 1) to (1, 0): straight down, 270 deg.
    DOUBLES_EQUAL(deg(270.0), app::nav::target_direction_rad(Pose2{1.0, 1.0, 0.0}, Point2{1.0, 0.0}), 1e-12);
}

TEST(NavLaw, TurnsTowardsTheSteeringAngleWithGainKw) {
    // Eq. 5.2: theta = 10 deg, theta* = 30 deg: omega = 1.6 x 20 deg = 0.558505 rad/s.
    DOUBLES_EQUAL(1.6 * deg(20.0), app::nav::navigation_law_omega_radps(config, deg(10.0), deg(30.0)), 1e-12);
    DOUBLES_EQUAL(0.558505, app::nav::navigation_law_omega_radps(config, deg(10.0), deg(30.0)), 1e-6);
}

TEST(NavLaw, TakesTheShortWayAcrossZeroDegrees) {
    // theta = 359 deg, theta* = 1 deg: a 2 deg turn to the left, +0.055851 rad/s,
    // not -1.6 x 358 deg.
    DOUBLES_EQUAL(1.6 * deg(2.0), app::nav::navigation_law_omega_radps(config, deg(359.0), deg(1.0)), 1e-12);
    DOUBLES_EQUAL(-1.6 * deg(2.0), app::nav::navigation_law_omega_radps(config, deg(1.0), deg(359.0)), 1e-12);
    DOUBLES_EQUAL(1.6 * deg(2.0), app::nav::navigation_law_omega_radps(config, deg(-1.0), deg(361.0)), 1e-12);
}

TEST(NavLaw, ClampsOmegaToTheConfiguredMaximum) {
    // theta = 0, theta* = 170 deg: -1.6 x -170 deg = 4.747 rad/s, clamped to 1.57.
    DOUBLES_EQUAL(1.57, app::nav::navigation_law_omega_radps(config, 0.0, deg(170.0)), 1e-12);
    DOUBLES_EQUAL(-1.57, app::nav::navigation_law_omega_radps(config, deg(170.0), 0.0), 1e-12);
    config.max_omega_radps = 0.3;
    DOUBLES_EQUAL(0.3, app::nav::navigation_law_omega_radps(config, 0.0, deg(20.0)), 1e-12);
}

TEST(NavLaw, DrivesAtCruiseSpeedOutsideTheSlowdownCircle) {
    DOUBLES_EQUAL(0.10, app::nav::goal_speed_mps(config, 3.0), 1e-12);
    DOUBLES_EQUAL(0.10, app::nav::goal_speed_mps(config, 0.50), 1e-12);
}

TEST(NavLaw, SlowsInProportionToTheDistanceInsideHalfAMetre) {
    // 0.25 m: 0.10 x 0.25 / 0.5 = 0.05 m/s; 0.06 m: 0.012 m/s.
    DOUBLES_EQUAL(0.05, app::nav::goal_speed_mps(config, 0.25), 1e-12);
    DOUBLES_EQUAL(0.012, app::nav::goal_speed_mps(config, 0.06), 1e-12);
}

TEST(NavLaw, StopsCloserThanFiveCentimetres) {
    DOUBLES_EQUAL(0.0, app::nav::goal_speed_mps(config, 0.049), 0.0);
    CHECK_TRUE(app::nav::goal_reached(config, 0.049));
    CHECK_FALSE(app::nav::goal_reached(config, 0.051));
    CHECK(app::nav::goal_speed_mps(config, 0.051) > 0.0);
}

TEST(NavLaw, WrapsAnglesIntoTheirRanges) {
    DOUBLES_EQUAL(deg(350.0), app::nav::wrap_2pi(deg(-10.0)), 1e-12);
    DOUBLES_EQUAL(0.0, app::nav::wrap_2pi(-1e-18), 0.0);
    DOUBLES_EQUAL(deg(-170.0), app::nav::wrap_pi(deg(190.0)), 1e-12);
    DOUBLES_EQUAL(kPi, app::nav::wrap_pi(-kPi), 1e-12);
}
