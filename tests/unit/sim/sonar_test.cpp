// The sonar model (cone, range, heights, smooth surfaces, nearest echo,
// misreadings, the rings' frames) and the collision test with its bump
// panels.
#include <CppUTest/TestHarness.h>

#include "sim_harness.hpp"

using simtest::Bytes;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBody12 = 12;       // body sonar 12: 172.5 - 180 = -7.5 deg from the heading
constexpr int kBody11 = 11;       // +7.5 deg
constexpr int kBase16 = 24 + 16;  // base sonar 16: 240 - 240 = 0 deg from the base's heading

// A 20 m room, so the walls lie beyond the 4 m range; the robot at (10, 10).
// Heading 7.5 deg points body sonar 12 straight along +x, from (10.25, 10).
sim::World room(const std::string& items, double heading_deg = 7.5) {
    return simtest::world_from(items, 10, 10, heading_deg, 20);
}

uint16_t reading(const sim::World& world, int sonar, const sim::SimConfig& config = simtest::quiet_config()) {
    sim::RobotSim robot;
    char error[160];
    CHECK_TRUE_TEXT(robot.init(world, config, error, sizeof error), error);
    return robot.sonar_counts(sonar);
}

}  // namespace

TEST_GROUP(Sonar){};

TEST(Sonar, ReadsAWallAtAKnownDistanceInItsCone) {
    // Face at x = 11.25: 1.00 m from the transducer = 1476 counts.
    LONGS_EQUAL(1476, reading(room("box 11.35 10 0.2 4\n"), kBody12));
}

TEST(Sonar, ReadsACircleAtItsNearestPoint) {
    LONGS_EQUAL(1845, reading(room("circle 12 10 0.5\n"), kBody12));  // 1.25 m
}

TEST(Sonar, ReportsNoEchoBeyondItsRange) {
    LONGS_EQUAL(sim::kNoEchoCounts, reading(room("box 14.6 10 0.2 4\n"), kBody12));  // 4.25 m
    LONGS_EQUAL(5756, reading(room("box 14.25 10 0.2 4\n"), kBody12));              // 3.90 m
}

TEST(Sonar, ReportsNoEchoWhenNothingIsInTheCone) {
    // A box beside the beam, 30 deg off its axis, is outside the 15 deg cone.
    LONGS_EQUAL(sim::kNoEchoCounts, reading(room("box 11.25 10.72 0.1 0.1\n"), kBody12));
}

TEST(Sonar, ReadsTheMinimumRangeForAnObstacleCloserThanIt) {
    LONGS_EQUAL(295, reading(room("box 10.45 10 0.2 4\n"), kBody12));  // 0.10 m reads 0.20 m
}

TEST(Sonar, ReportsTheNearestOfTwoObstaclesWhicheverComesFirstInTheFile) {
    LONGS_EQUAL(1476, reading(room("box 12.35 10 0.2 4\nbox 11.35 10 0.2 0.5\n"), kBody12));
    LONGS_EQUAL(1476, reading(room("box 11.35 10 0.2 0.5\nbox 12.35 10 0.2 4\n"), kBody12));
}

TEST(Sonar, TheBodyRingMissesAnObstacleLowerThanIt) {
    // Heading 0: body sonar 11 looks 0..15 deg; the base ring's sonar 16 along +x.
    const sim::World w = room("box 11.5 10 0.2 2 0 height=0.5\n", 0.0);
    LONGS_EQUAL(sim::kNoEchoCounts, reading(w, kBody11));  // 0.5 m < 0.75 m
    LONGS_EQUAL(1683, reading(w, kBase16));                 // 0.5 m > 0.30 m: 1.14 m
}

TEST(Sonar, TheBodyRingSeesTheSameObstacleWhenItIsTallEnough) {
    const sim::World w = room("box 11.5 10 0.2 2 0 height=0.8\n", 0.0);
    LONGS_EQUAL(1701, reading(w, kBody11));  // 11.4 - 10.248 = 1.152 m
}

TEST(Sonar, TheBaseRingMissesAnObstacleLowerThanIt) {
    LONGS_EQUAL(sim::kNoEchoCounts, reading(room("box 11.5 10 0.2 2 0 height=0.2\n", 0.0), kBase16));
}

TEST(Sonar, GetsNoEchoFromASmoothSurfaceMetAtASteepAngle) {
    // A panel at 45 deg across the beam: 45 deg incidence > 30 deg.
    LONGS_EQUAL(sim::kNoEchoCounts, reading(room("box 11.5 10 0.05 3 45 surface=smooth\n"), kBody12));
}

TEST(Sonar, GetsAnEchoFromAMatteSurfaceAtTheSameAngle) {
    CHECK(reading(room("box 11.5 10 0.05 3 45\n"), kBody12) < 2000);
}

TEST(Sonar, GetsAnEchoFromASmoothSurfaceMetSquarely) {
    LONGS_EQUAL(1476, reading(room("box 11.35 10 0.2 4 0 surface=smooth\n"), kBody12));
}

TEST(Sonar, GetsNoEchoFromTheGrazingSideOfASmoothPillar) {
    // A pillar 13 deg off the beam, 1.2 m away: only its flank is in the cone,
    // met at ~35 deg from its normal.
    LONGS_EQUAL(sim::kNoEchoCounts, reading(room("circle 11.41924 10.26994 0.2 surface=smooth\n"), kBody12));
    CHECK(reading(room("circle 11.41924 10.26994 0.2\n"), kBody12) < 1700);
}

TEST(Sonar, TreatsGlassAsSmooth) {
    LONGS_EQUAL(sim::kNoEchoCounts, reading(room("box 11.5 10 0.05 3 45 surface=glass\n"), kBody12));
    LONGS_EQUAL(1476, reading(room("box 11.35 10 0.2 4 0 surface=glass\n"), kBody12));
}

TEST(Sonar, TheSmoothIncidenceLimitIsConfigurable) {
    sim::SimConfig config = simtest::quiet_config();
    config.sonar_smooth_max_incidence_deg = 50.0;
    CHECK(reading(room("box 11.5 10 0.05 3 45 surface=smooth\n"), kBody12, config) < 2000);
}

TEST(Sonar, ANarrowerConeMissesWhatAWideOneSees) {
    const sim::World w = room("box 11.25 10.2 0.1 0.1\n");  // ~10 deg off the axis
    sim::SimConfig narrow = simtest::quiet_config();
    narrow.sonar_cone_deg = 10.0;
    sim::SimConfig wide = simtest::quiet_config();
    wide.sonar_cone_deg = 30.0;
    LONGS_EQUAL(sim::kNoEchoCounts, reading(w, kBody12, narrow));
    CHECK(reading(w, kBody12, wide) < 1600);
}

TEST(Sonar, NumbersTheRingsAsBanksAndSlots) {
    LONGS_EQUAL(0, sim::RobotSim::sonar_id(0));
    LONGS_EQUAL(19, sim::RobotSim::sonar_id(7));
    LONGS_EQUAL(83, sim::RobotSim::sonar_id(23));
    LONGS_EQUAL(96, sim::RobotSim::sonar_id(24));
    LONGS_EQUAL(114, sim::RobotSim::sonar_id(29));
    LONGS_EQUAL(210, sim::RobotSim::sonar_id(47));
}

TEST(Sonar, TheBodyRingTurnsWithTheEnclosureAndTheBaseRingDoesNot) {
    // Walls 1 m beyond both rings along +x and along +y.
    simtest::Harness h(room("box 11.35 10 0.2 6\nbox 10 11.35 6 0.2\n"));
    CHECK(h.robot.sonar_counts(kBody12) == 1476);
    h.send(simtest::brake_release());
    for (int i = 0; i < 20; ++i) {  // a quarter turn: pi/4 rad/s for 2 s with pi/4 rad/s^2 ramps
        h.send(simtest::set_dir(1, 27489, 27489, 35000));
        h.run_s(0.1);
    }
    h.send(simtest::set_dir(1, 0, 27489, 35000));
    h.run_s(1.5);
    DOUBLES_EQUAL(7.5 * kPi / 180 + kPi / 2, h.robot.true_pose().theta_rad, 0.005);
    // Body sonar 12 now looks along +y at the other wall; base sonar 16 still along 7.5 deg.
    const int body = h.robot.sonar_counts(kBody12);
    CHECK(body >= 1470 && body <= 1482);
    const int base = h.robot.sonar_counts(kBase16);
    // The +x wall, seen at the edge of the cone pointing 7.5 deg: 11.25 - 10.258 = 0.992 m.
    CHECK_TEXT(base >= 1462 && base <= 1467, std::to_string(base).c_str());
}

TEST(Sonar, ALongEchoDelayIsNeededForFarEchoes) {
    simtest::Harness h(room("box 11.35 10 0.2 4\n"));
    h.send(simtest::sonar_run(true, 3000));  // PL's default 3 ms: sound goes 0.51 m and back
    h.run_s(0.2);
    const std::vector<simtest::Decoded> reports = h.of(4, 2);
    CHECK(!reports.empty());
    for (const simtest::Decoded& r : reports) {
        for (size_t at = 8; at + 2 < r.frame.length; at += 3) {
            LONGS_EQUAL(sim::kNoEchoCounts, r.u16(at + 1));
        }
    }
}

TEST(Sonar, ReportsTheModelsRangeInTheSonarReport) {
    simtest::Harness h(room("box 11.35 10 0.2 4\n"));
    h.send(simtest::sonar_run(true));
    h.run_s(0.2);
    // Body sonar 12 is bank 3 slot 0 (id 48): fired in group 0.
    bool seen = false;
    for (const simtest::Decoded& r : h.of(4, 2)) {
        for (size_t at = 8; at + 2 < r.frame.length; at += 3) {
            if (r.frame.data[at] == 48) {
                LONGS_EQUAL(1476, r.u16(at + 1));
                seen = true;
            }
        }
    }
    CHECK_TRUE(seen);
}

TEST(Sonar, MisreadsAtRoughlyTheConfiguredRateReproduciblyForASeed) {
    auto misreadings = [](uint64_t seed) {
        sim::SimConfig config = simtest::quiet_config();
        config.sonar_misreading_rate = 0.1;
        config.seed = seed;
        simtest::Harness h(room(""), config);  // nothing in range: every true reading is no echo
        h.send(simtest::sonar_run(true));
        h.run_s(12.0);
        std::vector<int> wrong;
        int total = 0;
        for (const simtest::Decoded& r : h.of(4, 2)) {
            for (size_t at = 8; at + 2 < r.frame.length; at += 3) {
                ++total;
                if (r.u16(at + 1) != sim::kNoEchoCounts) wrong.push_back(r.u16(at + 1));
            }
        }
        CHECK(total > 4000);
        const double rate = static_cast<double>(wrong.size()) / total;
        CHECK(rate > 0.08 && rate < 0.12);
        return wrong;
    };
    const std::vector<int> a = misreadings(5), b = misreadings(5), c = misreadings(6);
    CHECK(a == b);
    CHECK(a != c);
}

// ---- collisions and bump panels ----------------------------------------------------

TEST_GROUP(Bumps){};

TEST(Bumps, AContactPressesTheBodyPanelByItsBearingFromTheHeadingAndTheBasePanelByTheBase) {
    // Start heading 0; turn the enclosure a quarter turn; then drive +y into
    // a pillar placed so the contact lies at 110 deg in the world: 20 deg
    // left of the heading (body panel 2, 0x42, zone 2) and 110 deg from the
    // base (base panel 1, 0x47, zone 2).
    const double bearing = 110.0 * kPi / 180;
    const double cx = 10.0 + 0.46 * std::cos(bearing);
    const double contact_y = 12.0 - 0.46 * std::sin(bearing);
    char item[64];
    std::snprintf(item, sizeof item, "circle %.6f 12 0.2\n", cx);
    simtest::Harness h(simtest::world_from(item, 10, 10, 0, 20));
    h.send(simtest::dio_req(100000));
    h.send(simtest::brake_release());
    for (int i = 0; i < 20; ++i) {
        h.send(simtest::set_dir(1, 27489, 27489, 35000));
        h.run_s(0.1);
    }
    h.send(simtest::set_dir(1, 0, 27489, 35000));
    h.run_s(1.5);
    LONGS_EQUAL(0, h.robot.collisions());
    for (int i = 0; i < 80; ++i) {
        h.send(simtest::set_dir(0, 30900, 103000));  // 0.3 m/s
        h.send(simtest::set_dir(1, 0, 27489, 35000));
        h.run_s(0.1);
    }
    LONGS_EQUAL(1, h.robot.collisions());
    DOUBLES_EQUAL(contact_y, h.robot.true_pose().y_m, 0.003);  // stopped at the contact, not through it
    CHECK(h.robot.min_clearance_m() >= 0.0);
    CHECK(h.robot.min_clearance_m() < 0.002);
    bool body = false, base = false;
    for (const simtest::Decoded& d : h.of(5, 1)) {
        if (d.frame.data[4] == 0x42 && d.u16(5) == 0x04) body = true;
        if (d.frame.data[4] == 0x47 && d.u16(5) == 0x04) base = true;
    }
    CHECK_TRUE(body);
    CHECK_TRUE(base);
    LONGS_EQUAL(0x04, h.robot.bump_mask(2));
    LONGS_EQUAL(0x04, h.robot.bump_mask(6 + 1));
}

TEST(Bumps, ALowObstacleOnlyPressesABasePanel) {
    simtest::Harness h(simtest::world_from("box 4 3 0.2 2 0 height=0.3\n", 3, 3, 0));
    h.send(simtest::dio_req(100000));
    h.send(simtest::brake_release());
    for (int i = 0; i < 40; ++i) {
        h.send(simtest::set_dir(0, 30900, 103000));
        h.run_s(0.1);
    }
    LONGS_EQUAL(1, h.robot.collisions());
    for (int p = 0; p < 6; ++p) LONGS_EQUAL(0, h.robot.bump_mask(p));
    // Dead ahead of the base is the boundary of panels 3 and 4 (0x49/0x4A).
    CHECK(h.robot.bump_mask(6 + 3) != 0 || h.robot.bump_mask(6 + 4) != 0);
}

TEST(Bumps, BackingAwayReleasesThePanelWithAZeroReport) {
    simtest::Harness h(simtest::world_from("box 4 3 0.2 2\n", 3, 3, 0));
    h.send(simtest::dio_req(100000));
    h.send(simtest::brake_release());
    for (int i = 0; i < 40; ++i) {
        h.send(simtest::set_dir(0, 30900, 103000));
        h.run_s(0.1);
    }
    for (int i = 0; i < 10; ++i) {
        h.send(simtest::set_dir(0, -30900, 103000));
        h.run_s(0.1);
    }
    for (int p = 0; p < 14; ++p) LONGS_EQUAL(0, h.robot.bump_mask(p));
    const std::vector<simtest::Decoded> dio = h.of(5, 1);
    CHECK(dio.size() >= 4);  // body and base pressed, then both released
    LONGS_EQUAL(0, dio.back().u16(5));
    LONGS_EQUAL(1, h.robot.collisions());
}

TEST(Bumps, CountsEachDistinctCollisionOnce) {
    simtest::Harness h(simtest::world_from("box 4 3 0.2 2\n", 3, 3, 0));
    h.send(simtest::brake_release());
    for (int round = 0; round < 3; ++round) {
        for (int i = 0; i < 30; ++i) {
            h.send(simtest::set_dir(0, 30900, 103000));
            h.run_s(0.1);
        }
        for (int i = 0; i < 10; ++i) {
            h.send(simtest::set_dir(0, -30900, 103000));
            h.run_s(0.1);
        }
    }
    LONGS_EQUAL(3, h.robot.collisions());
}

TEST(Bumps, TracksTheSmallestClearanceSoFar) {
    simtest::Harness h(simtest::world_from("box 5 3 0.2 2\n", 3, 3, 0));
    DOUBLES_EQUAL(4.9 - 3 - 0.26, h.robot.min_clearance_m(), 1e-9);
    h.send(simtest::brake_release());
    for (int i = 0; i < 10; ++i) {
        h.send(simtest::set_dir(0, 51500, 51500));  // 0.5 m/s
        h.run_s(0.1);
    }
    h.send(simtest::set_dir(0, -51500, 51500));
    h.run_s(2.0);
    const double closest = h.robot.min_clearance_m();
    // 0.25 m speeding up, 0.25 m slowing down: 0.5 m nearer.
    DOUBLES_EQUAL(4.9 - 3 - 0.26 - 0.5, closest, 0.01);
    h.run_s(1.0);
    DOUBLES_EQUAL(closest, h.robot.min_clearance_m(), 0.0);  // backing away does not raise it
}

TEST(Bumps, RefusesAStartInsideAnObstacle) {
    sim::RobotSim robot;
    char error[160] = "";
    CHECK_FALSE(robot.init(simtest::world_from("circle 3.1 3 0.2\n"), simtest::quiet_config(), error, sizeof error));
    STRCMP_CONTAINS("start (3, 3)", error);
}
