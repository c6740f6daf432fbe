// The simulator's clearance query with a memory (sim::NearestMemo) against
// Geometry::nearest() itself, along random walks through random worlds.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sim/geometry.hpp"
#include "sim/world.hpp"
#include "support/rng.hpp"

namespace {

using Rng = support::Xorshift64;

// A 10 x 10 m room (its walls are primitives too) with boxes at any yaw and cylinders.
bool random_world(Rng& rng, sim::World* world) {
    std::string text = "world v1\nbounds 0 0 10 10\nstart 5 5 0\n";
    char line[128];
    for (int k = 0; k < 5; ++k) {
        std::snprintf(line, sizeof line, "box %.3f %.3f %.3f %.3f %.1f\n", 0.5 + 9.0 * rng.uniform(),
                      0.5 + 9.0 * rng.uniform(), 0.1 + 0.8 * rng.uniform(), 0.1 + 0.8 * rng.uniform(),
                      360.0 * rng.uniform());
        text += line;
        std::snprintf(line, sizeof line, "circle %.3f %.3f %.3f\n", 0.5 + 9.0 * rng.uniform(), 0.5 + 9.0 * rng.uniform(),
                      0.05 + 0.4 * rng.uniform());
        text += line;
    }
    sim::WorldError error;
    return sim::parse_world_text("t.world", text.c_str(), text.size(), nullptr, world, &error);
}

// A walk's next point: steps of up to 2 mm (a 1 ms step at up to 2 m/s)
// inside the room, and the cap shrinking as the robot's smallest clearance
// does.
void walk_step(Rng& rng, int step, double* x, double* y, double* heading, double* cap) {
    *heading += 0.05 * (rng.uniform() - 0.5);
    const double stride = 0.002 * rng.uniform();
    *x = std::fmin(9.9, std::fmax(0.1, *x + stride * std::cos(*heading)));
    *y = std::fmin(9.9, std::fmax(0.1, *y + stride * std::sin(*heading)));
    if (step % 500 == 0) {
        *cap = std::fmax(0.27, *cap - 0.02);
    }
}

// The same answer: distance and found, and (when found) the point and the
// height, bit for bit. Whether it was found.
bool check_same_clearance(const sim::Clearance& expected, const sim::Clearance& got) {
    CHECK_EQUAL(expected.found, got.found);
    DOUBLES_EQUAL(expected.distance_m, got.distance_m, 0.0);
    if (expected.found) {
        DOUBLES_EQUAL(expected.point_x_m, got.point_x_m, 0.0);
        DOUBLES_EQUAL(expected.point_y_m, got.point_y_m, 0.0);
        DOUBLES_EQUAL(expected.height_m, got.height_m, 0.0);
    }
    return expected.found;
}

}  // namespace

TEST_GROUP(NearestMemo){};

TEST(NearestMemo, AnswersEveryQueryOfAWalkAsTheSearchItselfWouldWithASearchNowAndThen) {
    // A walk (walk_step()) with some jumps; every answer the search's
    // (check_same_clearance()).
    Rng rng{0x1234567887654321ull};
    size_t queries = 0, searches = 0, found = 0, not_found = 0;
    for (int world_index = 0; world_index < 6; ++world_index) {
        sim::World world;
        CHECK_TRUE(random_world(rng, &world));
        sim::Geometry geometry;
        geometry.init(world);
        sim::NearestMemo memo;
        double x = 5.0, y = 5.0, heading = 0.0, cap = 0.8;
        const size_t searches_before = memo.searches();
        for (int step = 0; step < 20000; ++step) {
            if (step % 3000 == 2999) {
                x = 10.0 * rng.uniform();  // a jump, anywhere (inside a box too)
                y = 10.0 * rng.uniform();
            }
            walk_step(rng, step, &x, &y, &heading, &cap);
            ++queries;
            if (check_same_clearance(geometry.nearest(x, y, cap), memo.nearest(geometry, x, y, cap))) {
                ++found;
            } else {
                ++not_found;
            }
        }
        searches += memo.searches() - searches_before;
    }
    // Both kinds of answer were checked, and both were mostly answered
    // without a search: fewer searches than a tenth of either kind.
    CHECK_TRUE(found > 1000);
    CHECK_TRUE(not_found > 1000);
    CHECK_TRUE(queries == found + not_found);
    CHECK_TRUE(searches * 10 < found);
    CHECK_TRUE(searches * 10 < not_found);
}

TEST(NearestMemo, AnswersAWorldWithMoversAsTheSearchOfTheWholeWorldWouldWithTheMemoForItsStandingPart) {
    // nearest_with_movers(): the movers (a box and a cylinder) go somewhere
    // new every step, near the walk or anywhere; the standing primitives
    // through the memo. Distance, found, and (when found) the point and the
    // height, bit for bit, against Geometry::nearest() of the whole world.
    Rng rng{0xC0FFEE1234ull};
    size_t found = 0, not_found = 0, by_mover = 0;
    for (int world_index = 0; world_index < 4; ++world_index) {
        sim::World world;
        CHECK_TRUE(random_world(rng, &world));
        const std::string movers =
            "world v1\nbounds 0 0 10 10\nstart 5 5 0\n"
            "mover box 0.4 0.9 path 1 1 9 9 speed=0.5 mode=once height=1.0 base=blue\n"
            "mover circle 0.25 path 9 1 1 9 speed=0.5 mode=once height=0.3 base=blue\n";
        sim::World with_movers;
        sim::WorldError error;
        CHECK_TRUE(sim::parse_world_text("m.world", movers.c_str(), movers.size(), nullptr, &with_movers, &error));
        world.movers = with_movers.movers;
        sim::Geometry geometry;
        geometry.init(world);
        LONGS_EQUAL(2, geometry.mover_count());
        sim::NearestMemo standing;
        double x = 5.0, y = 5.0, heading = 0.0, cap = 0.8;
        for (int step = 0; step < 20000; ++step) {
            walk_step(rng, step, &x, &y, &heading, &cap);
            for (size_t k = 0; k < geometry.mover_count(); ++k) {
                const bool near = rng.uniform() < 0.5;
                geometry.set_mover_position(k, near ? x - 0.8 + 1.6 * rng.uniform() : 10.0 * rng.uniform(),
                                            near ? y - 0.8 + 1.6 * rng.uniform() : 10.0 * rng.uniform());
            }
            const sim::Clearance got = sim::nearest_with_movers(geometry, &standing, x, y, cap);
            if (check_same_clearance(geometry.nearest(x, y, cap), got)) {
                ++found;
                const double own = geometry.mover_clearance(0, x, y).distance_m;
                const double other = geometry.mover_clearance(1, x, y).distance_m;
                by_mover += got.distance_m == own || got.distance_m == other ? 1 : 0;
            } else {
                ++not_found;
            }
        }
    }
    // Answers of every kind: a mover the nearest, a standing primitive, nothing.
    CHECK_TRUE(by_mover > 1000);
    CHECK_TRUE(found - by_mover > 1000);
    CHECK_TRUE(not_found > 1000);
}

TEST_GROUP(ConeTrig){};

TEST(ConeTrig, ACastWithTheConesTrigonometryGivenReadsAsOneThatWorksItOut) {
    // RobotSim works out each cone's trigonometry once (cone_trig) and
    // passes it to every cast: the same ranges, bit for bit, for sonar and
    // IR cones (smooth surfaces' incidence rule on and off) from random
    // places and headings in random worlds, some readings an echo, some none.
    Rng rng{0x0DDBA11ull};
    int echoes = 0, silent = 0;
    for (int world_index = 0; world_index < 4; ++world_index) {
        sim::World world;
        CHECK_TRUE(random_world(rng, &world));
        sim::Geometry geometry;
        geometry.init(world);
        const sim::ConeParams cones[2] = {{0.5 * 15.0 * 3.14159265358979323846 / 180.0, 0.15, 4.0, 0.7, false, true},
                                          {0.1, 0.0, 0.5, 3.14159265358979323846, true, false}};
        for (int k = 0; k < 2000; ++k) {
            const double x = 0.3 + 9.4 * rng.uniform(), y = 0.3 + 9.4 * rng.uniform();
            geometry.gather(x, y, 4.5);
            const sim::SensorMount mount{0.25, 6.283185307179586 * rng.uniform(), 0.3};
            const sim::ConeParams& cone = cones[k % 2];
            const double heading = 6.283185307179586 * rng.uniform();
            const double expected = geometry.cast(mount, heading, cone);
            const sim::ConeTrig by_hand{std::tan(cone.half_angle_rad), std::cos(cone.half_angle_rad),
                                        std::sin(cone.half_angle_rad), std::cos(cone.smooth_max_incidence_rad)};
            const double got = geometry.cast(mount, heading, cone, by_hand);
            const sim::ConeTrig trig = sim::cone_trig(cone);
            DOUBLES_EQUAL(by_hand.tan_half, trig.tan_half, 0.0);
            DOUBLES_EQUAL(by_hand.cos_incidence_min, trig.cos_incidence_min, 0.0);
            DOUBLES_EQUAL(expected, got, 0.0);
            ++(expected >= 0.0 ? echoes : silent);
        }
    }
    CHECK_TRUE(echoes >= 1000);
    CHECK_TRUE(silent >= 100);
}
