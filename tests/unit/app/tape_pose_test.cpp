// The pose from the tape lines (thesis section 4.7, eqs. 4.5-4.8) in the
// project's conventions, on hand-checked numbers.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <random>

#include "localization/tape_pose.hpp"

using app::localization::Line;
using app::localization::Pose2;
using app::localization::TapePoseError;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMcp_m = 0.27;
constexpr double kTolerance_rad = 5.0 * kPi / 180.0;

double deg(double degrees) { return degrees * kPi / 180.0; }

double wrap_2pi(double a) {
    a = std::fmod(a, 2 * kPi);
    return a < 0 ? a + 2 * kPi : a;
}

// The lines a robot at `pose` (tape frame) sees, built from the geometry
// directly: C_P = M + |MC_P| (cos psi, sin psi); the green line is y = 0,
// the red one x = 0.
void lines_seen_from(const Pose2& pose, Line* green, Line* red) {
    const double cp_x = pose.x_m + kMcp_m * std::cos(pose.theta_rad);
    const double cp_y = pose.y_m + kMcp_m * std::sin(pose.theta_rad);
    *green = Line{wrap_2pi(-kPi / 2 - pose.theta_rad), cp_y};  // towards tape -y, seen from the robot
    *red = Line{wrap_2pi(kPi - pose.theta_rad), cp_x};         // towards tape -x
}

}  // namespace

TEST_GROUP(TapePose){};

TEST(TapePose, RecoversAHandCheckedPoseFacingTheCorner) {
    // M at (1.0, 0.5) heading -135 deg: theta_G = -90 + 135 = 45 deg,
    // rho_G = 0.5 + 0.27 sin(-135) = 0.30908; theta_R = 180 + 135 = 315 deg,
    // rho_R = 1.0 + 0.27 cos(-135) = 0.80908.
    const Line green{deg(45), 0.5 - 0.27 * std::sqrt(0.5)};
    const Line red{deg(315), 1.0 - 0.27 * std::sqrt(0.5)};
    const auto result = app::localization::pose_from_tapes(green, red, kMcp_m, kTolerance_rad);
    CHECK_TRUE(result.error == TapePoseError::none);
    DOUBLES_EQUAL(1.0, result.pose.x_m, 1e-12);
    DOUBLES_EQUAL(0.5, result.pose.y_m, 1e-12);
    DOUBLES_EQUAL(deg(-135), result.pose.theta_rad, 1e-12);
}

TEST(TapePose, AgreesWithTheThesisHeadingEquation) {
    // Eq. 4.5 at the image (theta_odo = theta_offset): (pi/2 - theta_G) + pi.
    const Line green{deg(45), 0.30908};
    const Line red{deg(315), 0.80908};
    const auto result = app::localization::pose_from_tapes(green, red, kMcp_m, kTolerance_rad);
    DOUBLES_EQUAL(app::localization::wrap_pi(kPi / 2 - deg(45) + kPi), result.pose.theta_rad, 1e-12);
}

TEST(TapePose, RecoversEveryPoseInsideTheSquareFromItsLines) {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> position(0.3, 2.5);
    std::uniform_real_distribution<double> heading(-kPi, kPi);
    for (int i = 0; i < 1000; ++i) {
        const Pose2 truth{position(random), position(random), heading(random)};
        Line green{};
        Line red{};
        lines_seen_from(truth, &green, &red);
        if (green.rho_m < 0 || red.rho_m < 0) continue;  // C_P outside the square: not a valid view
        const auto result = app::localization::pose_from_tapes(green, red, kMcp_m, kTolerance_rad);
        CHECK_TRUE(result.error == TapePoseError::none);
        DOUBLES_EQUAL(truth.x_m, result.pose.x_m, 1e-9);
        DOUBLES_EQUAL(truth.y_m, result.pose.y_m, 1e-9);
        DOUBLES_EQUAL(0.0, app::localization::wrap_pi(truth.theta_rad - result.pose.theta_rad), 1e-9);
    }
}

TEST(TapePose, AveragesTheHeadingOfTwoSlightlyNonOrthogonalLines) {
    const Line green{deg(45), 0.3};
    const Line red{deg(316), 0.8};  // one degree off orthogonal
    const auto result = app::localization::pose_from_tapes(green, red, kMcp_m, kTolerance_rad);
    CHECK_TRUE(result.error == TapePoseError::none);
    DOUBLES_EQUAL(deg(-135.5), result.pose.theta_rad, 1e-12);
    DOUBLES_EQUAL(deg(1), result.orthogonality_error_rad, 1e-12);
}

TEST(TapePose, RefusesLinesThatAreNotOrthogonal) {
    const auto result = app::localization::pose_from_tapes(Line{deg(45), 0.3}, Line{deg(325), 0.8}, kMcp_m,
                                                           kTolerance_rad);
    CHECK_TRUE(result.error == TapePoseError::not_orthogonal);
}

TEST(TapePose, RefusesColoursInTheWrongOrder) {
    // Red 90 degrees counterclockwise of green: no pose inside the square looks like that.
    const auto result = app::localization::pose_from_tapes(Line{deg(45), 0.3}, Line{deg(135), 0.8}, kMcp_m,
                                                           kTolerance_rad);
    CHECK_TRUE(result.error == TapePoseError::swapped);
}

TEST(TapePose, RefusesAPoseOutsideTheSquare) {
    // M at x = -0.2 facing +x: C_P is 0.07 m inside, the robot centre is not.
    const Pose2 outside{-0.2, 0.5, 0.0};
    Line green{};
    Line red{};
    lines_seen_from(outside, &green, &red);
    const auto result = app::localization::pose_from_tapes(green, red, kMcp_m, kTolerance_rad);
    CHECK_TRUE(result.error == TapePoseError::outside_square);
    STRCMP_EQUAL("pose outside the tape square", app::localization::tape_pose_error_text(result.error));
}

TEST(TapePose, CarriesATapePoseIntoTheWorld) {
    // Tape frame at (0.5, 0.5) turned by 90 deg: tape +x is world +y.
    const Pose2 world = app::localization::tape_to_world(Pose2{1.0, 0.2, 0.0}, Pose2{0.5, 0.5, kPi / 2});
    DOUBLES_EQUAL(0.5 - 0.2, world.x_m, 1e-12);
    DOUBLES_EQUAL(0.5 + 1.0, world.y_m, 1e-12);
    DOUBLES_EQUAL(kPi / 2, world.theta_rad, 1e-12);
}

TEST(TapePose, CarriesOdometryIntoTheWorldWithEquationFourEight) {
    // At the fix: world heading 90 deg, odometry heading 30 deg. One metre
    // forward in odometry (along 30 deg) is one metre along world +y.
    const Pose2 world_at_fix{1.0, 1.0, kPi / 2};
    const Pose2 odometry_at_fix{0.0, 0.0, deg(30)};
    const Pose2 odometry_now{std::cos(deg(30)), std::sin(deg(30)), deg(40)};
    const Pose2 now = app::localization::carry_odometry(world_at_fix, odometry_at_fix, odometry_now);
    DOUBLES_EQUAL(1.0, now.x_m, 1e-12);
    DOUBLES_EQUAL(2.0, now.y_m, 1e-12);
    DOUBLES_EQUAL(deg(100), now.theta_rad, 1e-12);
}

TEST(TapePose, WrapsAnglesIntoMinusPiToPi) {
    DOUBLES_EQUAL(kPi, app::localization::wrap_pi(-kPi), 1e-12);
    DOUBLES_EQUAL(-kPi / 2, app::localization::wrap_pi(3 * kPi / 2), 1e-12);
    DOUBLES_EQUAL(0.1, app::localization::wrap_pi(0.1 + 4 * kPi), 1e-12);
}
