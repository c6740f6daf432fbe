// The fusion of the sonar and vision VFH controllers (thesis section 5.3.3)
// and the per-cycle navigator: law, goal slowdown, and the speed options.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "nav/angles.hpp"
#include "nav/navigator.hpp"
#include "nav_scenes.hpp"

using app::nav::Controller;
using app::nav::NavInput;
using app::nav::Navigator;
using app::nav::NavigatorConfig;
using app::nav::NavOutput;
using app::nav::Steering;
using app::nav::SteerKind;

namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double degrees) { return degrees * kPi / 180.0; }

Steering steer(double theta_deg) {
    return Steering{deg(theta_deg), SteerKind::wide_valley, 0, app::nav::Valley{0, 0}, 0};
}

Navigator g_nav;

// The robot at the centre of cell (50, 50), heading east, the goal 5 m east.
NavInput input_at(double heading_deg) {
    return NavInput{{5.05, 5.05, deg(heading_deg)}, {10.05, 5.05}, nullptr, 0, nullptr, 0, false};
}

}  // namespace

TEST_GROUP(NavFusion) {
    double theta_star = -1.0;
};

TEST(NavFusion, LetsTheControllerThatDeviatesMoreTakeOver) {
    // Target 90 deg: sonar 100 (10 off), vision 60 (30 off) -> vision.
    const Controller c = app::nav::fuse_steering(steer(100.0), true, steer(60.0), true, deg(90.0), &theta_star);
    CHECK_TRUE(c == Controller::vision);
    DOUBLES_EQUAL(deg(60.0), theta_star, 1e-12);
    const Controller d = app::nav::fuse_steering(steer(50.0), true, steer(60.0), true, deg(90.0), &theta_star);
    CHECK_TRUE(d == Controller::sonar);
    DOUBLES_EQUAL(deg(50.0), theta_star, 1e-12);
}

TEST(NavFusion, MeasuresTheDeviationOnTheCircle) {
    // Target 355 deg: sonar 10 deg is 15 off (not 345), vision 330 is 25 off.
    const Controller c = app::nav::fuse_steering(steer(10.0), true, steer(330.0), true, deg(355.0), &theta_star);
    CHECK_TRUE(c == Controller::vision);
}

TEST(NavFusion, ReportsNoControllerWhenBothSteerAtTheTarget) {
    const Controller c = app::nav::fuse_steering(steer(90.0), true, steer(90.0), true, deg(90.0), &theta_star);
    CHECK_TRUE(c == Controller::none);
    DOUBLES_EQUAL(deg(90.0), theta_star, 1e-12);
}

TEST(NavFusion, NeverHandsOverToADisabledController) {
    const Controller c = app::nav::fuse_steering(steer(100.0), true, steer(10.0), false, deg(90.0), &theta_star);
    CHECK_TRUE(c == Controller::sonar);
    const Controller d = app::nav::fuse_steering(steer(100.0), false, steer(95.0), true, deg(90.0), &theta_star);
    CHECK_TRUE(d == Controller::vision);
}

TEST(NavFusion, GivesAnExactTieToSonar) {
    const Controller c = app::nav::fuse_steering(steer(100.0), true, steer(80.0), true, deg(90.0), &theta_star);
    CHECK_TRUE(c == Controller::sonar);
}

TEST_GROUP(Navigator) {
    NavigatorConfig config;
    void setup() override { g_nav.configure(config); }
    // A blue-based obstacle as the camera sees it, six points per cell, on
    // cells (55, 48..52): half a metre ahead.
    app::nav::FloorPoint points[30];
    NavInput with_vision_wall(NavInput in) {
        for (int j = 0; j < 5; ++j) {
            for (int p = 0; p < 6; ++p) {
                points[j * 6 + p] = app::nav::FloorPoint{5.51 + 0.01 * p, 4.85 + 0.1 * j};
            }
        }
        in.blue_points = points;
        in.blue_count = 30;
        in.new_frame = true;
        return in;
    }
};

TEST(Navigator, AimsTheLookaheadAtTheGoalSoItLeavesTheDeadEndGapAlone) {
    // The goal 3 m east, past a wall with two gaps: the nearer opens into a
    // dead end (nav_scenes.hpp). The sonar controller alone, VFH+ with VFH*.
    config.vision_enabled = false;
    config.sonar_vfh.cost_selection = true;
    config.sonar_vfh.lookahead = true;
    g_nav.configure(config);
    g_nav.sonar_grid().recenter(5.05, 5.05);
    scenes::two_gaps_one_a_dead_end(g_nav.sonar_grid(), 50, 50, 15);
    const NavInput in{{5.05, 5.05, 0.0}, {8.05, 5.05}, nullptr, 0, nullptr, 0, false};
    const double steer_deg = g_nav.step(in).sonar.theta_star_rad * 180.0 / kPi;
    CHECK_TRUE(g_nav.sonar_vfh().lookahead_found());
    CHECK_TRUE_TEXT(steer_deg > 270.0 && steer_deg < 335.0, "to the right, towards gap B");
}

TEST(Navigator, SeesTheBareFloorFromWhereTheFrameWasTaken) {
    // The robot heads east; the frame was taken facing north (turning on the
    // spot): the floor the camera saw bare lies north, 0.8-1.5 m off.
    config.camera_clears_floor = true;
    config.camera_footprint = app::nav::CameraFootprint{{{0.8, 0.5}, {0.8, -0.5}, {1.5, -0.8}, {1.5, 0.8}}};
    g_nav.configure(config);
    NavInput in = input_at(0.0);
    in.new_frame = true;
    in.has_frame_pose = true;
    in.frame_pose = app::nav::Pose2{5.05, 5.05, deg(90.0)};
    (void)g_nav.step(in);
    LONGS_EQUAL(1, g_nav.floor_grid().at(50, 61));  // 1.1 m north: seen bare
    LONGS_EQUAL(0, g_nav.floor_grid().at(61, 50));  // 1.1 m east, ahead of the robot now: not seen
}

TEST(Navigator, StepsAfterTakingTheSonarFirstAsItStepsWithTheSonarInside) {
    // Twelve cycles of a robot driving east past a wall the sonar sees
    // (its echoes 1.2 m to the left), with a camera wall ahead: one
    // navigator takes each cycle's sonar first (take_sonar()), the other
    // in its step(); the same outputs and the same grids.
    static Navigator sonar_first;
    config.camera_clears_floor = true;
    g_nav.configure(config);
    sonar_first.configure(config);
    app::nav::SonarSample samples[3];
    for (int cycle = 0; cycle < 12; ++cycle) {
        NavInput in = with_vision_wall(input_at(0.0));
        in.pose.x_m += 0.02 * cycle;
        for (int k = 0; k < 3; ++k) {
            samples[k] = app::nav::SonarSample{1.2 + 0.1 * k, in.pose.x_m, in.pose.y_m, deg(80.0 + 10.0 * k), true};
        }
        in.sonar = samples;
        in.sonar_count = 3;
        sonar_first.take_sonar(in.pose, in.sonar, in.sonar_count);
        const NavOutput a = sonar_first.step(in);
        const NavOutput b = g_nav.step(in);
        LONGS_EQUAL(b.sonar_cells_incremented, a.sonar_cells_incremented);
        DOUBLES_EQUAL(b.v_mps, a.v_mps, 0.0);
        DOUBLES_EQUAL(b.omega_radps, a.omega_radps, 0.0);
        DOUBLES_EQUAL(b.theta_star_rad, a.theta_star_rad, 0.0);
    }
    int echoed = 0;
    for (int iy = 20; iy < 80; ++iy) {
        for (int ix = 20; ix < 80; ++ix) {
            echoed += g_nav.sonar_grid().at(ix, iy) > 0 ? 1 : 0;
            if (g_nav.sonar_grid().at(ix, iy) != sonar_first.sonar_grid().at(ix, iy) ||
                g_nav.vision_grid().at(ix, iy) != sonar_first.vision_grid().at(ix, iy) ||
                g_nav.floor_grid().at(ix, iy) != sonar_first.floor_grid().at(ix, iy)) {
                FAIL("a grid cell differs");
            }
        }
    }
    CHECK(echoed > 0);  // the echoes went in
}

TEST(Navigator, DrivesStraightAtTheGoalInFreeSpace) {
    const NavOutput out = g_nav.step(input_at(0.0));
    CHECK_TRUE(out.controller == Controller::none);
    DOUBLES_EQUAL(0.0, out.theta_target_rad, 1e-12);
    DOUBLES_EQUAL(0.0, out.omega_radps, 1e-12);
    DOUBLES_EQUAL(0.10, out.v_mps, 1e-12);
    DOUBLES_EQUAL(5.0, out.distance_to_goal_m, 1e-12);
}

TEST(Navigator, AppliesTheLawToTheTargetDirection) {
    // Heading 20 deg, target 0: omega = -1.6 x 20 deg = -0.558505 rad/s.
    const NavOutput out = g_nav.step(input_at(20.0));
    DOUBLES_EQUAL(-0.558505, out.omega_radps, 1e-6);
}

TEST(Navigator, LetsVisionTakeOverForAnObstacleOnlyTheCameraSees) {
    // Twenty frames of the same five cells: c = 20, h^_0 = 6/11 x 400 x
    // (226.27 - 50) + ... > 40,000: vision avoids, sonar sees nothing.
    NavOutput out{};
    for (int i = 0; i < 20; ++i) {
        out = g_nav.step(with_vision_wall(input_at(0.0)));
    }
    LONGS_EQUAL(20, g_nav.vision_grid().at(55, 50));
    LONGS_EQUAL(0, g_nav.sonar_grid().at(55, 50));
    CHECK_TRUE(out.controller == Controller::vision);
    CHECK_TRUE(out.sonar.kind == SteerKind::target_free);
    CHECK(std::fabs(out.vision_deviation_rad) > deg(20.0));
    DOUBLES_EQUAL(out.vision.theta_star_rad, out.theta_star_rad, 1e-12);
    // Eq. 5.2 towards vision's steering angle (more than 56 deg off: clamped).
    DOUBLES_EQUAL(app::nav::navigation_law_omega_radps(config.law, 0.0, out.theta_star_rad), out.omega_radps, 1e-12);
    CHECK(out.omega_radps > 0.0 || out.omega_radps < 0.0);
}

TEST(Navigator, IgnoresTheCameraWhenVisionIsDisabled) {
    config.vision_enabled = false;
    g_nav.configure(config);
    NavOutput out{};
    for (int i = 0; i < 20; ++i) {
        out = g_nav.step(with_vision_wall(input_at(0.0)));
    }
    CHECK_TRUE(out.controller == Controller::none);
    DOUBLES_EQUAL(0.0, out.vision_deviation_rad, 0.0);
}

TEST(Navigator, SlowsDownNearTheGoalAndStopsWithinFiveCentimetres) {
    NavInput in = input_at(0.0);
    in.goal = app::nav::Point2{5.30, 5.05};  // 0.25 m ahead: 0.05 m/s
    DOUBLES_EQUAL(0.05, g_nav.step(in).v_mps, 1e-12);
    in.goal = app::nav::Point2{5.09, 5.05};  // 4 cm: stop
    in.pose.theta_rad = deg(30.0);
    const NavOutput out = g_nav.step(in);
    CHECK_TRUE(out.arrived);
    DOUBLES_EQUAL(0.0, out.v_mps, 0.0);
    DOUBLES_EQUAL(0.0, out.omega_radps, 0.0);
}

TEST(Navigator, StopsWhenEverySectorIsBlocked) {
    // A ring of c = 50 at radius 0.5 m around the robot.
    for (int i = -5; i <= 5; ++i) {
        for (int j = -5; j <= 5; ++j) {
            const double r = std::hypot(i, j);
            if (r > 4.5 && r < 5.5) {
                g_nav.sonar_grid().set(50 + i, 50 + j, 50);
            }
        }
    }
    g_nav.sonar_grid().recenter(5.05, 5.05);
    const NavOutput out = g_nav.step(input_at(0.0));
    CHECK_TRUE(out.blocked);
    CHECK_TRUE(out.sonar.kind == SteerKind::blocked);
    DOUBLES_EQUAL(0.0, out.v_mps, 0.0);
    DOUBLES_EQUAL(0.0, out.omega_radps, 0.0);
}

TEST(Navigator, FeedsSonarReadingsIntoTheSonarGridOnly) {
    const app::nav::SonarSample reading{1.0, 5.05, 5.05, deg(90.0), true};  // echo cell (50, 60)
    NavInput in = input_at(0.0);
    in.sonar = &reading;
    in.sonar_count = 1;
    const NavOutput out = g_nav.step(in);
    LONGS_EQUAL(1, out.sonar_cells_incremented);
    LONGS_EQUAL(1, g_nav.sonar_grid().at(50, 60));
    LONGS_EQUAL(0, g_nav.vision_grid().at(50, 60));
}

TEST(Navigator, KeepsCruiseSpeedNearAnObstacleByDefault) {
    // c = 15 at (5, 0): h^ on the heading = 21,633.6, a ratio of 0.30905 to 70,000.
    g_nav.sonar_grid().recenter(5.05, 5.05);
    g_nav.sonar_grid().set(55, 50, 15);
    DOUBLES_EQUAL(0.10, g_nav.step(input_at(0.0)).v_mps, 1e-12);
}

TEST(Navigator, SlowsNearAnObstacleWhenTheOptionIsOn) {
    // v = 0.10 x (1 - 21,633.65 / 70,000) = 0.069095 m/s.
    config.slow_near_obstacles = true;
    g_nav.configure(config);
    g_nav.sonar_grid().recenter(5.05, 5.05);
    g_nav.sonar_grid().set(55, 50, 15);
    DOUBLES_EQUAL(0.069095, g_nav.step(input_at(0.0)).v_mps, 1e-6);
}

TEST(Navigator, KeepsCruiseSpeedWhileTurningByDefault) {
    DOUBLES_EQUAL(0.10, g_nav.step(input_at(10.0)).v_mps, 1e-12);
}

TEST(Navigator, SlowsWhileTurningWhenTheOptionIsOn) {
    // Heading 10 deg: omega = -0.279253, v = 0.10 x (1 - 0.279253 / 1.57) = 0.082213;
    // heading 90 deg: omega clamped to -1.57, v floored at 0.2 x 0.10.
    config.slow_when_turning = true;
    g_nav.configure(config);
    DOUBLES_EQUAL(0.082213, g_nav.step(input_at(10.0)).v_mps, 1e-6);
    DOUBLES_EQUAL(0.02, g_nav.step(input_at(90.0)).v_mps, 1e-12);
}

// ---- One mask from both controllers (issue 8 item 3) ----


namespace {
app::nav::HistogramGrid g_sonar_grid;
app::nav::HistogramGrid g_vision_grid;
app::nav::Vfh g_sonar_vfh;
app::nav::Vfh g_vision_vfh;
}  // namespace

// The robot at (5.05, 5.05) heading east; each grid with its own
// controller (sonar threshold 70,000, vision 40,000).
TEST_GROUP(NavDensityFusion) {
    Steering fused{};
    void setup() override {
        for (app::nav::HistogramGrid* grid : {&g_sonar_grid, &g_vision_grid}) {
            grid->configure(app::nav::GridConfig{});
            grid->clear();
            grid->recenter(5.05, 5.05);
        }
        g_sonar_vfh.configure(app::nav::VfhConfig{});
        app::nav::VfhConfig vision;
        vision.threshold = 40000.0;
        g_vision_vfh.configure(vision);
    }
    Controller fuse(double target_deg) {
        (void)g_sonar_vfh.update(g_sonar_grid, 5.05, 5.05, 0.0, deg(target_deg));
        (void)g_vision_vfh.update(g_vision_grid, 5.05, 5.05, 0.0, deg(target_deg));
        return app::nav::fuse_densities(g_sonar_vfh, g_vision_vfh, deg(target_deg), 0.0, -1.0, false, &fused);
    }
};

TEST(NavDensityFusion, BlocksASectorEitherSensorBlocks) {
    g_sonar_grid.set(55, 50, 50);   // 0.5 m ahead: the sonar blocks 340-25 deg
    g_vision_grid.set(50, 55, 50);  // 0.5 m left: the camera (its lower threshold) blocks 65-120 deg
    (void)fuse(0.0);
    // The thesis' nearest valley on the union: 25 deg is the near border, but
    // only 25-65 deg lies between the two (8 sectors: narrow), so its middle.
    CHECK_TRUE(fused.kind == SteerKind::narrow_valley);
    DOUBLES_EQUAL(deg(45.0), fused.theta_star_rad, 1e-12);
}

TEST(NavDensityFusion, NamesTheSensorThatBlocksTheTarget) {
    g_vision_grid.set(55, 50, 50);
    CHECK_TRUE(fuse(0.0) == Controller::vision);
    g_vision_grid.set(55, 50, 0);
    g_sonar_grid.set(55, 50, 50);
    CHECK_TRUE(fuse(0.0) == Controller::sonar);
}

TEST(NavDensityFusion, NamesNoControllerWhenTheTargetIsFree) {
    g_sonar_grid.set(55, 50, 50);
    CHECK_TRUE(fuse(180.0) == Controller::none);
    CHECK_TRUE(fused.kind == SteerKind::target_free);
}

TEST(NavDensityFusion, NormalisesEachDensityByItsOwnThreshold) {
    // c = 20 at 0.3 m: h^ = 6/11 x 400 x 196.27 = 42,823 in sector 0, over
    // vision's 40,000 and under the sonar's 70,000.
    g_vision_grid.set(53, 50, 20);
    g_sonar_grid.set(53, 50, 20);
    CHECK_TRUE(fuse(0.0) == Controller::vision);
}

TEST_GROUP(NavFramePose) {};

TEST(NavFramePose, CarriesTheOdometrysPoseAlongItsSpeedsToTheFramesTime) {
    const app::nav::Pose2 at = app::nav::frame_pose(app::nav::Pose2{1.0, 2.0, 0.5}, 1.0, 1.5, 0.04);
    DOUBLES_EQUAL(1.0 + 0.04 * std::cos(0.5), at.x_m, 1e-12);
    DOUBLES_EQUAL(2.0 + 0.04 * std::sin(0.5), at.y_m, 1e-12);
    DOUBLES_EQUAL(0.5 + 1.5 * 0.04, at.theta_rad, 1e-12);
}

TEST(NavFramePose, GoesBackForAFrameOlderThanTheOdometry) {
    const app::nav::Pose2 at = app::nav::frame_pose(app::nav::Pose2{1.0, 2.0, 0.0}, 0.5, -1.0, -0.03);
    DOUBLES_EQUAL(1.0 - 0.015, at.x_m, 1e-12);
    DOUBLES_EQUAL(2.0, at.y_m, 1e-12);
    DOUBLES_EQUAL(0.03, at.theta_rad, 1e-12);
}

TEST(NavFramePose, TakesAStaleStampAsAFifthOfASecond) {
    const app::nav::Pose2 late = app::nav::frame_pose(app::nav::Pose2{0.0, 0.0, 0.0}, 1.0, 1.0, 5.0);
    DOUBLES_EQUAL(0.2, late.x_m, 1e-12);
    DOUBLES_EQUAL(0.2, late.theta_rad, 1e-12);
    const app::nav::Pose2 early = app::nav::frame_pose(app::nav::Pose2{0.0, 0.0, 0.0}, 1.0, 1.0, -5.0);
    DOUBLES_EQUAL(-0.2, early.x_m, 1e-12);
    DOUBLES_EQUAL(-0.2, early.theta_rad, 1e-12);
}
