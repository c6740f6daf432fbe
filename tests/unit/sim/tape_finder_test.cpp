// The localization pipeline (thesis sections 4.2-4.7) on frames of the
// simulated camera: the pose it finds against the truth, and its refusals.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "localization/tape_finder.hpp"
#include "sim/camera_render.hpp"
#include "sim/tape_frame.hpp"
#include "sim/world.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

// A 6x6 m room with the tape corner at (0.5, 0.5): green along +x, red along +y.
const char kWorld[] =
    "world v1\nbounds 0 0 6 6\ntape green 0.5 0.5 3.5 0.5\ntape red 0.5 0.5 0.5 3.5\nstart 1.5 1.5 225\n";

double deg(double d) { return d * kPi / 180.0; }

// Built once, before the tests run: the world and the renderer allocate at
// init, and allocations made outside a test are not the leak check's business.
struct Scene {
    sim::World world;
    sim::TapeFrame frame{};
    bool ready = false;
    Scene() {
        sim::WorldError error{};
        char why[128];
        ready = sim::parse_world_text("t.world", kWorld, std::strlen(kWorld), ".", &world, &error) &&
                sim::tape_frame_of(world, &frame, why, sizeof why) &&
                renderer.init(world, sim::CameraRenderConfig{}, why, sizeof why);
    }
    sim::CameraRenderer renderer;
};

// Large: static, not on the test's stack.
app::localization::TapeFinder g_finder;
app::vision::FrameImage g_frame;
Scene g_scene;

}  // namespace

TEST_GROUP(TapeFinder) {
    sim::TapeFrame& frame = g_scene.frame;
    sim::CameraRenderer& g_renderer = g_scene.renderer;

    void setup() override {
        CHECK_TRUE(g_scene.ready);
        CHECK_TRUE(g_finder.configure(app::localization::TapeFinderConfig{}));
    }
    // Renders the view from a pose given in the tape frame.
    app::localization::TapeFinderResult look_from(double x_m, double y_m, double heading_rad) {
        g_renderer.render(frame.x_m + x_m, frame.y_m + y_m, heading_rad, g_frame.view());
        return g_finder.find(g_frame.view());
    }
};

// Single frames are held to the 95th-percentile targets (1.5 cm,
// 0.5 degrees); the medians are the localization benchmark's to measure.
TEST(TapeFinder, FindsThePoseFacingTheCornerWithinTheTargets) {
    const double heading = deg(-135);
    const auto result = look_from(0.9, 0.8, heading);
    CHECK_TRUE_TEXT(result.found, result.reason);
    DOUBLES_EQUAL(0.9, result.pose.x_m, 0.015);
    DOUBLES_EQUAL(0.8, result.pose.y_m, 0.015);
    DOUBLES_EQUAL(heading, result.pose.theta_rad, deg(0.5));
}

TEST(TapeFinder, BuildsItsTopViewTableOnlyWhenAskedAndFindsTheSamePoseAfterASkip) {
    // A firmware without a camera configures the finder without the table
    // (firmware.cpp); configured again with it, the finder is as before.
    CHECK_TRUE(g_finder.configure(app::localization::TapeFinderConfig{}, app::localization::TapeFinder::TopView::skip));
    CHECK_FALSE(g_finder.has_topview_table());
    CHECK_TRUE(g_finder.configure(app::localization::TapeFinderConfig{}));
    CHECK_TRUE(g_finder.has_topview_table());
    const auto after_skip = look_from(0.9, 0.8, deg(-135));
    static app::localization::TapeFinder fresh;
    CHECK_TRUE(fresh.configure(app::localization::TapeFinderConfig{}));
    g_renderer.render(frame.x_m + 0.9, frame.y_m + 0.8, deg(-135), g_frame.view());
    const auto from_fresh = fresh.find(g_frame.view());
    CHECK_TRUE(after_skip.found && from_fresh.found);
    DOUBLES_EQUAL(from_fresh.pose.x_m, after_skip.pose.x_m, 0.0);
    DOUBLES_EQUAL(from_fresh.pose.y_m, after_skip.pose.y_m, 0.0);
    DOUBLES_EQUAL(from_fresh.pose.theta_rad, after_skip.pose.theta_rad, 0.0);
}

TEST(TapeFinder, FindsThePoseFromAnotherAngle) {
    const double heading = deg(-110);
    const auto result = look_from(0.7, 1.2, heading);
    CHECK_TRUE_TEXT(result.found, result.reason);
    DOUBLES_EQUAL(0.7, result.pose.x_m, 0.015);
    DOUBLES_EQUAL(1.2, result.pose.y_m, 0.015);
    DOUBLES_EQUAL(heading, result.pose.theta_rad, deg(0.5));
}

TEST(TapeFinder, NamesTheLinesByTheirColours) {
    const auto result = look_from(0.9, 0.8, deg(-135));
    CHECK_TRUE_TEXT(result.found, result.reason);
    // Seen from there, the green tape (tape y = 0) lies towards robot-frame
    // angle -90 - (-135) = 45 deg, the red one towards 315 deg.
    DOUBLES_EQUAL(deg(45), result.green.theta_rad, deg(1));
    DOUBLES_EQUAL(deg(315), result.red.theta_rad, deg(1));
}

TEST(TapeFinder, SaysSoWhenNoTapeIsInView) {
    const auto result = look_from(1.5, 1.5, deg(45));  // facing away from the corner
    CHECK_FALSE(result.found);
    STRCMP_EQUAL("no tape in view", result.reason);
}

TEST(TapeFinder, SaysSoWhenOnlyOneTapeIsInView) {
    const auto result = look_from(2.5, 1.2, deg(-90));  // looking down at the green tape only
    CHECK_FALSE(result.found);
    STRCMP_EQUAL("only the green tape in view", result.reason);
}

TEST(TapeFinder, RejectsAnEmptyFrame) {
    memset(g_frame.pixels, 0, sizeof g_frame.pixels);
    const auto result = g_finder.find(g_frame.view());
    CHECK_FALSE(result.found);
    STRCMP_EQUAL("no tape in view", result.reason);
}

TEST(TapeFinder, RejectsASaturatedFrame) {
    memset(g_frame.pixels, 255, sizeof g_frame.pixels);
    CHECK_FALSE(g_finder.find(g_frame.view()).found);
}
