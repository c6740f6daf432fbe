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

}  // namespace

TEST_GROUP(NearestMemo){};

TEST(NearestMemo, AnswersEveryQueryOfAWalkAsTheSearchItselfWouldWithASearchNowAndThen) {
    // Steps of up to 2 mm (a 1 ms step at up to 2 m/s), some jumps, and the
    // cap shrinking as the robot's smallest clearance does; distance, found,
    // and (when found) the point and the height, bit for bit.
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
            heading += 0.05 * (rng.uniform() - 0.5);
            const double stride = 0.002 * rng.uniform();
            x = std::fmin(9.9, std::fmax(0.1, x + stride * std::cos(heading)));
            y = std::fmin(9.9, std::fmax(0.1, y + stride * std::sin(heading)));
            if (step % 500 == 0) {
                cap = std::fmax(0.27, cap - 0.02);
            }
            const sim::Clearance expected = geometry.nearest(x, y, cap);
            const sim::Clearance got = memo.nearest(geometry, x, y, cap);
            ++queries;
            CHECK_EQUAL(expected.found, got.found);
            DOUBLES_EQUAL(expected.distance_m, got.distance_m, 0.0);
            if (expected.found) {
                ++found;
                DOUBLES_EQUAL(expected.point_x_m, got.point_x_m, 0.0);
                DOUBLES_EQUAL(expected.point_y_m, got.point_y_m, 0.0);
                DOUBLES_EQUAL(expected.height_m, got.height_m, 0.0);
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
