// The tape frame of a world: the corner of the red and green tapes.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "sim/tape_frame.hpp"
#include "sim/world.hpp"

namespace {

sim::World world_of(const char* text) {
    sim::World world;
    sim::WorldError error{};
    CHECK_TRUE_TEXT(sim::parse_world_text("t.world", text, std::strlen(text), ".", &world, &error), error.message);
    return world;
}

}  // namespace

TEST_GROUP(TapeFrame) {
    char error[160] = {};
};

TEST(TapeFrame, PutsTheOriginAtTheCornerWithXAlongGreen) {
    const sim::World world = world_of(
        "world v1\nbounds 0 0 6 6\ntape green 0.5 0.5 3.5 0.5\ntape red 0.5 0.5 0.5 3.5\nstart 1 1 0\n");
    sim::TapeFrame frame{};
    CHECK_TRUE_TEXT(sim::tape_frame_of(world, &frame, error, sizeof error), error);
    DOUBLES_EQUAL(0.5, frame.x_m, 1e-12);
    DOUBLES_EQUAL(0.5, frame.y_m, 1e-12);
    DOUBLES_EQUAL(0.0, frame.theta_rad, 1e-12);
}

TEST(TapeFrame, FindsACornerWhereTheTapesDoNotQuiteTouch) {
    // Tapes written from their far ends, stopping short of the corner at (2, 1),
    // in a frame turned by 90 degrees: green runs up, red runs to -x.
    const sim::World world = world_of(
        "world v1\nbounds -5 -5 5 5\ntape green 2 4 2 1.1\ntape red -1 1 1.9 1\nstart 1 2 0\n");
    sim::TapeFrame frame{};
    CHECK_TRUE_TEXT(sim::tape_frame_of(world, &frame, error, sizeof error), error);
    DOUBLES_EQUAL(2.0, frame.x_m, 1e-12);
    DOUBLES_EQUAL(1.0, frame.y_m, 1e-12);
    DOUBLES_EQUAL(M_PI / 2, frame.theta_rad, 1e-12);
}

TEST(TapeFrame, RefusesAWorldWithoutARedTape) {
    const sim::World world = world_of("world v1\nbounds 0 0 6 6\ntape green 0.5 0.5 3.5 0.5\nstart 1 1 0\n");
    sim::TapeFrame frame{};
    CHECK_FALSE(sim::tape_frame_of(world, &frame, error, sizeof error));
    STRCMP_EQUAL("the world has no red tape", error);
}

TEST(TapeFrame, RefusesParallelTapes) {
    const sim::World world = world_of(
        "world v1\nbounds 0 0 6 6\ntape green 0.5 0.5 3.5 0.5\ntape red 0.5 1.5 3.5 1.5\nstart 1 1 0\n");
    sim::TapeFrame frame{};
    CHECK_FALSE(sim::tape_frame_of(world, &frame, error, sizeof error));
    STRCMP_CONTAINS("parallel", error);
}

TEST(TapeFrame, RefusesALeftHandedCorner) {
    // Red along -y from the corner: clockwise of green.
    const sim::World world = world_of(
        "world v1\nbounds -6 -6 6 6\ntape green 0.5 0.5 3.5 0.5\ntape red 0.5 0.5 0.5 -2.5\nstart 1 1 0\n");
    sim::TapeFrame frame{};
    CHECK_FALSE(sim::tape_frame_of(world, &frame, error, sizeof error));
    STRCMP_CONTAINS("left-handed", error);
}
