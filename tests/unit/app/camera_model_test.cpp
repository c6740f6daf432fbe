// The thesis' camera model (section 3.3) on its own numbers, and the round
// trip pixel -> floor -> pixel that the simulated camera relies on.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "vision/camera_model.hpp"

using app::vision::FloorPoint;
using app::vision::ThesisCamera;

TEST_GROUP(ThesisCamera) {
    ThesisCamera camera;
};

TEST(ThesisCamera, MapsRowSixtyToTheImageCentre113cmAheadOfCp) {
    // The thesis: "row 60 maps to 113 cm" (|OC_P|, eq. 3.19 with OP = 0).
    DOUBLES_EQUAL(113.0, camera.row_distance_cm(60), 1e-9);
}

TEST(ThesisCamera, SeesTheBottomRow124cmWide) {
    // |G1 G2| = 124 cm is the width of the bottom row's floor line.
    DOUBLES_EQUAL(124.0, camera.row_width_cm(120), 1e-9);
}

TEST(ThesisCamera, PutsTheBottomRowAtHandCheckedDistances) {
    // OP = 64 (60 - 120) / 60 = -64 cm; OP_R = 160 (-64) / (160 cos 40 + 64 sin 40)
    // = -10240 / (122.5671 + 41.1384) = -62.5514 cm; i_C = 113 - 62.5514 = 50.4486 cm.
    DOUBLES_EQUAL(50.4486, camera.row_distance_cm(120), 1e-4);
    DOUBLES_EQUAL(62.5514, camera.of_cm(), 1e-4);
}

TEST(ThesisCamera, PutsTheTopRowAtHandCheckedDistances) {
    // OP = 64 * 59 / 60 = 62.9333 cm; OP_R = 160 * 62.9333 / (122.5671 - 40.4529)
    // = 122.6265 cm; i_C = 235.6265 cm; width = 124 + 2 (62.5514 + 122.6265) tan 24.
    DOUBLES_EQUAL(235.6265, camera.row_distance_cm(1), 1e-3);
    DOUBLES_EQUAL(124.0 + 2.0 * (62.5514 + 122.6265) * std::tan(24.0 * M_PI / 180.0), camera.row_width_cm(1), 1e-3);
}

TEST(ThesisCamera, PlacesFloorPointsInTheRobotFrameWithImageRightOnTheRobotsRight) {
    const FloorPoint centre = camera.pixel_to_floor(60, 80);
    DOUBLES_EQUAL(0.27 + 1.13, centre.x_m, 1e-9);  // C_P is 27 cm ahead of M
    DOUBLES_EQUAL(0.0, centre.y_m, 1e-12);
    const FloorPoint right = camera.pixel_to_floor(120, 160);
    DOUBLES_EQUAL(-0.62, right.y_m, 1e-9);  // 124 cm / 160 * 80 to the right
    const FloorPoint left = camera.pixel_to_floor(120, 1);
    CHECK(left.y_m > 0.0);
}

TEST(ThesisCamera, SeesFartherUpTheImage) {
    for (int i = 2; i <= 120; ++i) {
        CHECK(camera.row_distance_cm(i - 1) > camera.row_distance_cm(i));
    }
}

TEST(ThesisCamera, RoundTripsEveryPixelThroughTheFloor) {
    for (double i = 1.0; i <= 120.0; i += 0.5) {
        for (double j = 1.0; j <= 160.0; j += 0.5) {
            double back_i = 0.0;
            double back_j = 0.0;
            CHECK_TRUE(camera.floor_to_pixel(camera.pixel_to_floor(i, j), &back_i, &back_j));
            DOUBLES_EQUAL(i, back_i, 1e-9);
            DOUBLES_EQUAL(j, back_j, 1e-9);
        }
    }
}

TEST(ThesisCamera, ReportsFloorPointsOutsideTheViewAsNotSeen) {
    double i = 0.0;
    double j = 0.0;
    CHECK_FALSE(camera.floor_to_pixel(FloorPoint{0.2, 0.0}, &i, &j));   // under the robot
    CHECK_FALSE(camera.floor_to_pixel(FloorPoint{5.0, 0.0}, &i, &j));   // beyond the top row
    CHECK_FALSE(camera.floor_to_pixel(FloorPoint{1.4, 2.0}, &i, &j));   // far to the left
    CHECK_FALSE(camera.floor_to_pixel(FloorPoint{-3.0, 0.0}, &i, &j));  // behind
}

TEST(ThesisCamera, FollowsItsParameters) {
    app::vision::ThesisCameraParams params;
    params.ocp_cm = 100.0;
    params.mcp_cm = 30.0;
    const ThesisCamera other(params);
    DOUBLES_EQUAL(1.30, other.pixel_to_floor(60, 80).x_m, 1e-9);
}
