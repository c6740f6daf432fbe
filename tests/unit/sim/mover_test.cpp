// Obstacles that move (tools/sim/mover.hpp, robot_sim.hpp): the motion along
// the path on the virtual clock, the sonar and the camera seeing a mover
// where it is now, a mover held up by the robot, and who is blamed for a
// contact; the motion predicted ahead.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "sim/camera_render.hpp"
#include "sim/mover.hpp"
#include "sim/sim_camera_source.hpp"
#include "sim_harness.hpp"

namespace {

constexpr double kTol = 1e-9;
constexpr int kBody12 = 12;  // body sonar 12: -7.5 deg from the heading (sonar_test.cpp)

sim::Mover mover_of(const std::string& line) {
    const sim::World w = simtest::world_from(line, 1, 1, 0, 20);
    CHECK_EQUAL(1u, w.movers.size());
    return w.movers[0];
}

// Runs the robot standing still (brake on) for `seconds` of virtual time.
void stand(simtest::Harness* h, double seconds) { h->run_s(seconds); }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_GROUP(MoverPath){};

TEST(MoverPath, StartsOnTheFirstWaypoint) {
    const sim::Mover m = mover_of("mover circle 0.2 path 2 3 6 3 speed=1\n");
    const sim::MoverPoint p = sim::mover_position(m, 0.0);
    DOUBLES_EQUAL(2.0, p.x_m, kTol);
    DOUBLES_EQUAL(3.0, p.y_m, kTol);
}

TEST(MoverPath, BouncesAlongThePolylineAndBackTheSameWay) {
    // Two legs: 4 m east, then 3 m north; the cycle is 14 m.
    const sim::Mover m = mover_of("mover circle 0.2 path 2 3 6 3 6 6 speed=1\n");
    DOUBLES_EQUAL(14.0, sim::mover_cycle_m(m), kTol);
    const double s[] = {1.0, 4.0, 5.5, 7.0, 8.5, 12.0, 14.0, 15.0};
    const double x[] = {3.0, 6.0, 6.0, 6.0, 6.0, 4.0, 2.0, 3.0};
    const double y[] = {3.0, 3.0, 4.5, 6.0, 4.5, 3.0, 3.0, 3.0};
    for (int k = 0; k < 8; ++k) {
        const sim::MoverPoint p = sim::mover_position(m, s[k]);
        DOUBLES_EQUAL_TEXT(x[k], p.x_m, 1e-9, std::to_string(s[k]).c_str());
        DOUBLES_EQUAL_TEXT(y[k], p.y_m, 1e-9, std::to_string(s[k]).c_str());
    }
}

TEST(MoverPath, LoopsRoundTheClosedPolygon) {
    // A 4 m x 3 m right triangle: 4 + 3 + 5 = 12 m round.
    const sim::Mover m = mover_of("mover circle 0.2 path 2 3 6 3 6 6 speed=1 mode=loop\n");
    DOUBLES_EQUAL(12.0, sim::mover_cycle_m(m), kTol);
    const sim::MoverPoint back = sim::mover_position(m, 9.5);  // half way down the hypotenuse
    DOUBLES_EQUAL(4.0, back.x_m, kTol);
    DOUBLES_EQUAL(4.5, back.y_m, kTol);
    const sim::MoverPoint round = sim::mover_position(m, 13.0);  // once round, and 1 m on
    DOUBLES_EQUAL(3.0, round.x_m, kTol);
    DOUBLES_EQUAL(3.0, round.y_m, kTol);
}

TEST(MoverPath, GoesOnceToTheLastWaypointAndStaysThere) {
    const sim::Mover m = mover_of("mover circle 0.2 path 2 3 6 3 6 6 speed=1 mode=once\n");
    DOUBLES_EQUAL(7.0, sim::mover_cycle_m(m), kTol);
    DOUBLES_EQUAL(4.5, sim::mover_position(m, 5.5).y_m, kTol);
    const sim::MoverPoint end = sim::mover_position(m, 30.0);
    DOUBLES_EQUAL(6.0, end.x_m, kTol);
    DOUBLES_EQUAL(6.0, end.y_m, kTol);
}

TEST(MoverPath, ItsLengthsWorkedOutOnceGiveTheSamePointsBitForBit) {
    // Irregular paths in every mode (legs whose hypot() is not exact, a
    // leg of a micrometre, a loop of two waypoints), at distances round
    // many cycles.
    const char* lines[] = {
        "mover circle 0.2 path 2.1 3.3 6.7 3.05 6.2 6.9 1.4 5.55 speed=1\n",
        "mover circle 0.2 path 2.1 3.3 6.7 3.05 6.2 6.9 1.4 5.55 speed=1 mode=loop\n",
        "mover circle 0.2 path 2.1 3.3 6.7 3.05 6.2 6.9 1.4 5.55 speed=1 mode=once\n",
        "mover circle 0.2 path 2 3 2.000001 3 5.3 4.1 speed=1 mode=loop\n",
        "mover circle 0.2 path 4.4 4.4 1.3 2.9 speed=1 mode=loop\n",
    };
    int compared = 0;
    for (const char* line : lines) {
        const sim::Mover m = mover_of(line);
        const sim::MoverLengths lengths = sim::mover_lengths(m);
        CHECK_TRUE(same_bits(sim::mover_cycle_m(m), lengths.cycle_m));
        for (int step = -3; step < 4000; ++step) {
            const double travelled = 0.0137 * step;
            const sim::MoverPoint once = sim::mover_position(m, lengths, travelled);
            const sim::MoverPoint each = sim::mover_position(m, travelled);
            if (!same_bits(once.x_m, each.x_m) || !same_bits(once.y_m, each.y_m)) {
                FAIL(line);
            }
            ++compared;
        }
    }
    LONGS_EQUAL(5 * 4003, compared);
}

TEST(MoverPath, ANegativeDistanceStaysOnTheFirstWaypoint) {
    const sim::Mover m = mover_of("mover circle 0.2 path 2 3 6 3 speed=1\n");
    DOUBLES_EQUAL(2.0, sim::mover_position(m, -1.0).x_m, kTol);
}

TEST_GROUP(MoverInTheSimulator){};

TEST(MoverInTheSimulator, TravelsAtItsSpeedOnTheVirtualClock) {
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 5 5 9 5 speed=0.5\n", 1, 1, 0, 20));
    LONGS_EQUAL(1, h.robot.mover_count());
    DOUBLES_EQUAL(5.0, h.robot.mover_position(0).x_m, kTol);
    stand(&h, 2.0);
    DOUBLES_EQUAL(6.0, h.robot.mover_position(0).x_m, 1e-6);
    stand(&h, 10.0);  // 6 m more: out to 9 and 2 m back
    DOUBLES_EQUAL(7.0, h.robot.mover_position(0).x_m, 1e-6);
    DOUBLES_EQUAL(5.0, h.robot.mover_position(0).y_m, 1e-9);
}

TEST(MoverInTheSimulator, WaitsOnItsFirstWaypointForItsDelay) {
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 5 5 9 5 speed=1 delay=1.5\n", 1, 1, 0, 20));
    stand(&h, 1.5);
    DOUBLES_EQUAL(5.0, h.robot.mover_position(0).x_m, kTol);
    stand(&h, 1.0);
    DOUBLES_EQUAL(6.0, h.robot.mover_position(0).x_m, 1e-6);
}

TEST(MoverInTheSimulator, TheSameWorldMovesTheSameWayWhateverTheCallersTimeSlices) {
    const sim::World w = simtest::world_from("mover box 0.3 0.3 path 5 5 9 5 9 8 speed=0.7 mode=loop\n", 1, 1, 0, 20);
    simtest::Harness fine(w);
    simtest::Harness coarse(w);
    fine.run_us(7300000, 1000);
    coarse.run_us(7300000, 97000);
    DOUBLES_EQUAL(fine.robot.mover_position(0).x_m, coarse.robot.mover_position(0).x_m, 0.0);
    DOUBLES_EQUAL(fine.robot.mover_position(0).y_m, coarse.robot.mover_position(0).y_m, 0.0);
}

TEST(MoverInTheSimulator, TheSonarSeesAMoverWhereItIsNow) {
    // A mover crossing body sonar 12's beam (heading 7.5 deg: the axis along
    // +x from (10.25, 10)): 1.5 m ahead at t = 2 s, out of the cone before.
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 11.95 7 11.95 13 speed=1.5\n", 10, 10, 7.5, 20));
    LONGS_EQUAL(sim::kNoEchoCounts, h.robot.sonar_counts(kBody12));
    stand(&h, 2.0);
    LONGS_EQUAL(std::lround(1.5 * sim::kSonarCountsPerM), h.robot.sonar_counts(kBody12));  // 11.75 - 10.25 m
    stand(&h, 2.0);
    LONGS_EQUAL(sim::kNoEchoCounts, h.robot.sonar_counts(kBody12));  // passed, now at y = 13
}

TEST(MoverInTheSimulator, ALowMoverPassesUnderTheBodyRingAsAStaticOneWould) {
    simtest::Harness h(
        simtest::world_from("mover circle 0.2 path 11.95 7 11.95 13 speed=1.5 height=0.5\n", 10, 10, 7.5, 20));
    stand(&h, 2.0);
    LONGS_EQUAL(sim::kNoEchoCounts, h.robot.sonar_counts(kBody12));
}

TEST(MoverInTheSimulator, TheCameraSeesAMoverWhereItIsNow) {
    // A blue-based mover passing 1.4 m ahead of the camera's robot.
    const sim::World w = simtest::world_from("mover circle 0.2 path 4.4 1 4.4 5 speed=1 base=blue\n", 3, 3, 0, 6);
    sim::CameraRenderer renderer;
    char error[128] = "";
    sim::CameraRenderConfig config;
    config.light.noise_sigma_levels = 0.0;
    CHECK_TRUE_TEXT(renderer.init(w, config, error, sizeof error), error);
    CHECK(sim::Material::floor == renderer.material_at(4.4, 3.0));
    CHECK(sim::Material::blue_base == renderer.material_at(4.4, 1.0));
    simtest::Harness h(w);
    stand(&h, 2.0);
    sim::sync_movers(&renderer, h.robot);
    CHECK(sim::Material::blue_base == renderer.material_at(4.4, 3.0));
    CHECK(sim::Material::floor == renderer.material_at(4.4, 1.0));
    // And in the frame: the pixel showing (4.4, 3) is blue.
    static uint8_t rgb[160 * 120 * 3];
    CHECK_TRUE(sim::render_robot_view(&renderer, h.robot.true_pose(), rgb, sizeof rgb));
    double i = 0.0, j = 0.0;
    CHECK_TRUE(renderer.world_to_pixel(4.4, 3.0, 3.0, 3.0, 0.0, &i, &j));
    const uint8_t* px = rgb + ((std::lround(i) - 1) * 160 + (std::lround(j) - 1)) * 3;
    CHECK_TEXT(px[2] > px[0] + 40 && px[2] > px[1] + 20, "the mover's base is blue in the frame");
}

TEST(MoverInTheSimulator, AGlassMoverIsNotDrawn) {
    const sim::World w =
        simtest::world_from("mover circle 0.2 path 4.4 1 4.4 5 speed=1 base=blue surface=glass\n", 3, 3, 0, 6);
    sim::CameraRenderer renderer;
    char error[128] = "";
    CHECK_TRUE_TEXT(renderer.init(w, sim::CameraRenderConfig{}, error, sizeof error), error);
    LONGS_EQUAL(1, renderer.mover_count());
    renderer.set_mover_position(0, 4.4, 3.0);
    CHECK(sim::Material::floor == renderer.material_at(4.4, 3.0));
}

TEST(MoverInTheSimulator, AMoverThatReachesAStandingRobotWaitsAtTheContactAndStrikesIt) {
    // Coming straight at the robot from 2 m: it stops touching the skirt
    // (0.26 m + its 0.2 m), presses a panel, and it is not the robot's
    // collision; the robot's clearance falls to the contact.
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 5 3 1 3 speed=1\n", 3, 3, 0, 10));
    h.send(simtest::dio_req(100000));
    stand(&h, 3.0);
    const double gap_m = h.robot.mover_position(0).x_m - 3.0 - 0.46;
    CHECK_TEXT(gap_m >= 0.0 && gap_m < 0.0011, std::to_string(gap_m).c_str());
    LONGS_EQUAL(1, h.robot.struck());
    LONGS_EQUAL(0, h.robot.collisions());
    CHECK(h.robot.min_clearance_m() < 0.002);
    bool pressed = false;
    for (int p = 6; p < 14; ++p) pressed = pressed || h.robot.bump_mask(p) != 0;
    CHECK_TRUE(pressed);
    stand(&h, 2.0);  // still there, still one contact
    DOUBLES_EQUAL(3.46 + gap_m, h.robot.mover_position(0).x_m, 1e-9);
    LONGS_EQUAL(1, h.robot.struck());
}

TEST(MoverInTheSimulator, TheHeldUpMoverGoesOnOnceTheRobotHasMovedOffItsWay) {
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 5 3 1 3 speed=1\n", 3, 3, 90, 10));
    stand(&h, 3.0);
    const double held_x = h.robot.mover_position(0).x_m;
    h.send(simtest::brake_release());
    for (int i = 0; i < 30; ++i) {
        h.send(simtest::set_dir(0, 30900, 103000));  // 0.3 m/s north, off the mover's line
        h.run_s(0.1);
    }
    CHECK(h.robot.true_pose().y_m > 3.5);
    CHECK(h.robot.mover_position(0).x_m < held_x - 0.5);
    LONGS_EQUAL(0, h.robot.collisions());
    for (int p = 0; p < 14; ++p) LONGS_EQUAL(0, h.robot.bump_mask(p));  // released
}

TEST(MoverInTheSimulator, AMoverThatMeetsAMovingRobotIsTheRobotsCollision) {
    // The robot drives north at 0.3 m/s across the mover's line; the mover
    // comes from the east and meets its side.
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 6 3.5 1 3.5 speed=1 delay=0.5\n", 3, 2.5, 90, 10));
    h.send(simtest::brake_release());
    for (int i = 0; i < 60 && h.robot.collisions() == 0; ++i) {
        h.send(simtest::set_dir(0, 30900, 103000));
        h.run_s(0.1);
    }
    LONGS_EQUAL(1, h.robot.collisions());
    LONGS_EQUAL(0, h.robot.struck());
}

TEST(MoverInTheSimulator, ARobotAndAMoverMeetingHeadOnStopAtTheContactAsOneCollision) {
    // The mover comes west at 0.1 m/s, the robot drives east into it.
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 5 3 1 3 speed=0.1\n", 3, 3, 0, 10));
    h.send(simtest::brake_release());
    for (int i = 0; i < 60; ++i) {
        h.send(simtest::set_dir(0, 51500, 103000));  // 0.5 m/s
        h.run_s(0.1);
    }
    LONGS_EQUAL(1, h.robot.collisions());
    const double gap_m = h.robot.mover_position(0).x_m - h.robot.true_pose().x_m - 0.46;
    CHECK_TEXT(gap_m >= -1e-9 && gap_m < 0.003, std::to_string(gap_m).c_str());
}

TEST(MoverInTheSimulator, RefusesAStartInsideAMoverOnItsFirstWaypoint) {
    sim::RobotSim robot;
    char error[160] = "";
    CHECK_FALSE(robot.init(simtest::world_from("mover circle 0.2 path 3.1 3 5 3 speed=1\n"), simtest::quiet_config(),
                           error, sizeof error));
    STRCMP_CONTAINS("start (3, 3)", error);
}

// RobotSim::predict_motion(): the physics of the steps ahead on copies,
// which the simulated camera uses to draw a frame before its capture.

TEST_GROUP(MotionPrediction){};

TEST(MotionPrediction, PredictsThePoseAndTheMoversBitForBitWhenNothingMoreComesOverTheLink) {
    sim::SimConfig config = simtest::quiet_config();
    config.drive.slip_trans_m_per_sqrt_m = 0.01;  // the drive's own noise stream, copied with it
    config.drive.slip_rot_rad_per_sqrt_rad = 0.01;
    simtest::Harness h(simtest::world_from("mover circle 0.2 path 5 5 9 5 speed=0.5 delay=0.2\n", 1, 1, 0, 20), config);
    h.send(simtest::brake_release());
    h.send(simtest::set_dir(0, 20600, 103000));        // 0.2 m/s at 1 m/s^2
    h.send(simtest::set_dir(1, 10000, 100000, 35000));  // and turning
    h.run_us(150000);                                   // decoded; still speeding up
    const sim::Pose before = h.robot.true_pose();
    const uint64_t at_us = h.robot.sim_time_us() + 130000;  // past the speed's top and the mover's start
    sim::Pose predicted{};
    sim::MoverPoint mover{};
    CHECK_TRUE(h.robot.predict_motion(at_us, &predicted, &mover));
    h.run_us(130000);
    CHECK_EQUAL(at_us, h.robot.sim_time_us());
    const sim::Pose pose = h.robot.true_pose();
    CHECK(pose.x_m > before.x_m + 0.01 && pose.theta_rad != before.theta_rad);
    CHECK(h.robot.mover_position(0).x_m > 5.0);
    CHECK_TRUE(same_bits(pose.x_m, predicted.x_m));
    CHECK_TRUE(same_bits(pose.y_m, predicted.y_m));
    CHECK_TRUE(same_bits(pose.theta_rad, predicted.theta_rad));
    CHECK_TRUE(same_bits(h.robot.mover_position(0).x_m, mover.x_m));
    CHECK_TRUE(same_bits(h.robot.mover_position(0).y_m, mover.y_m));
}

TEST(MotionPrediction, PredictsTheWatchdogsHalt) {
    sim::SimConfig config = simtest::quiet_config();
    config.watchdog_s = 0.25;
    simtest::Harness h(simtest::world_from(""), config);
    h.send(simtest::brake_release());
    h.send(simtest::set_dir(0, 20600, 103000));
    h.run_us(100000);
    sim::Pose predicted{};
    CHECK_TRUE(h.robot.predict_motion(h.robot.sim_time_us() + 400000, &predicted, nullptr));
    h.run_us(400000);  // halted at 0.25 s, stopped before 0.5 s
    LONGS_EQUAL(1, h.robot.counters().watchdog_halts);
    DOUBLES_EQUAL(0.0, h.robot.drive().speed_mps(), 0.0);
    CHECK_TRUE(same_bits(h.robot.true_pose().x_m, predicted.x_m));
}

TEST(MotionPrediction, PredictsNothingWhileBytesFromTheHostWaitOrForATimeNotAhead) {
    simtest::Harness h(simtest::world_from(""));
    sim::Pose predicted{1.0, 2.0, 3.0};
    h.send(simtest::brake_release());
    CHECK_FALSE(h.robot.predict_motion(h.robot.sim_time_us() + 50000, &predicted, nullptr));
    h.run_us(1000);  // decoded (the quiet config's link has no byte rate)
    CHECK_FALSE(h.robot.predict_motion(h.robot.sim_time_us(), &predicted, nullptr));
    DOUBLES_EQUAL(1.0, predicted.x_m, 0.0);  // nothing written
    CHECK_TRUE(h.robot.predict_motion(h.robot.sim_time_us() + 50000, &predicted, nullptr));
    DOUBLES_EQUAL(3.0, predicted.x_m, 0.0);
}
