// Obstacles that move (app/nav/mover_tracker.hpp): which blue bases move,
// which way, and the way marked ahead of them for the plan and the safety
// layer.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <string>

#include "blue_counts.hpp"
#include "nav/histogram_grid.hpp"
#include "nav/mover_tracker.hpp"
#include "nav/navigator.hpp"

using app::nav::CameraFootprint;
using app::nav::FloorPoint;
using app::nav::HistogramGrid;
using app::nav::MoverTracker;
using app::nav::MoverTrackerConfig;

namespace {

constexpr double kFrame_s = 0.1;  // one frame a control cycle

// The thesis camera's view on the floor (robot frame: near row 0.77 m
// ahead, 1.2 m wide; far row 2.63 m ahead, 2.9 m wide), counterclockwise.
CameraFootprint thesis_footprint() {
    return CameraFootprint{{{0.77, 0.61}, {0.77, -0.62}, {2.63, -1.44}, {2.63, 1.43}}};
}

// The blue points a frame shows of a base of radius `radius_m` at (x, y)
// from a camera at (robot_x, robot_y) facing heading_rad: only what lies in
// its view, on a lattice as fine as the pixels there (about 0.5 % of the
// distance: 1 cm at 2 m, so cells far off hold fewer points).
FloorPoint g_points[app::nav::kMaxBluePoints];
bool in_view(double fx_m, double fy_m) {
    const CameraFootprint f = thesis_footprint();
    for (int k = 0; k < 4; ++k) {
        const FloorPoint& a = f.corners[k];
        const FloorPoint& b = f.corners[(k + 1) & 3];
        if ((b.x_m - a.x_m) * (fy_m - a.y_m) - (b.y_m - a.y_m) * (fx_m - a.x_m) < 0.0) {
            return false;
        }
    }
    return true;
}
int frame_points(double x_m, double y_m, double radius_m, double robot_x_m = 0.0, double robot_y_m = 0.0,
                 double heading_rad = 0.0) {
    const double c = std::cos(heading_rad), s = std::sin(heading_rad);
    const double spacing_m = 0.005 * std::hypot(x_m - robot_x_m, y_m - robot_y_m);
    int n = 0;
    for (double dx = -radius_m; dx <= radius_m; dx += spacing_m) {
        for (double dy = -radius_m; dy <= radius_m; dy += spacing_m) {
            const double wx = x_m + dx - robot_x_m, wy = y_m + dy - robot_y_m;
            if (dx * dx + dy * dy <= radius_m * radius_m && in_view(c * wx + s * wy, -s * wx + c * wy) &&
                n < app::nav::kMaxBluePoints) {
                g_points[n++] = FloorPoint{x_m + dx, y_m + dy};
            }
        }
    }
    return n;
}

MoverTracker g_tracker;
HistogramGrid g_grid;

MoverTrackerConfig tracker_on() {
    MoverTrackerConfig config;
    config.horizon_s = 5.0;
    return config;
}

// A person-sized base crossing 2 m ahead of a robot standing at the origin
// facing +x, at `speed_mps` along +y, for `frames` frames from y = -0.4.
void watch_a_crossing(double speed_mps, int frames) {
    for (int k = 0; k < frames; ++k) {
        const int n = frame_points(2.0, -0.4 + speed_mps * kFrame_s * k, 0.25);
        nav_test::observe_counted(g_tracker, g_points, n, kFrame_s, 0.0, 0.0, 0.0, thesis_footprint());
    }
}

const app::nav::MoverTrack* the_moving_track() {
    for (int k = 0; k < app::nav::kMaxMoverTracks; ++k) {
        const app::nav::MoverTrack& t = g_tracker.track(k);
        if (t.active && std::hypot(t.vx_mps, t.vy_mps) >= g_tracker.config().min_speed_mps) {
            return &t;
        }
    }
    return nullptr;
}

}  // namespace

TEST_GROUP(MoverTracker) {
    void setup() override {
        g_tracker.configure(tracker_on(), app::nav::VisionGridConfig{});
        g_tracker.reset();
        g_grid.configure(app::nav::GridConfig{1, 50});
        g_grid.clear();
    }
};

TEST(MoverTracker, SeesABaseCrossingTheViewAsMoving) {
    watch_a_crossing(0.4, 8);
    LONGS_EQUAL(1, g_tracker.moving_count());
}

TEST(MoverTracker, MeasuresTheDirectionOfACrossingBase) {
    watch_a_crossing(0.4, 8);
    const app::nav::MoverTrack* t = the_moving_track();
    CHECK_TRUE(t != nullptr);
    // Along +y, within 20 deg; the speed low at most by half (the header).
    CHECK_TRUE_TEXT(std::fabs(std::atan2(t->vx_mps, t->vy_mps)) < 20.0 * 3.14159265 / 180.0,
                    "the velocity points along the crossing");
    CHECK_TRUE(t->vy_mps > 0.2 && t->vy_mps < 0.6);
}

TEST(MoverTracker, TakesNoCellTheVisionGridHoldsForALeadingEdge) {
    // The grid already holds every cell of the crossing's way (a wall of
    // bases the camera saw before): nothing lands on floor.
    g_grid.recenter(0.0, 0.0);
    for (int iy = -10; iy <= 10; ++iy) {
        for (int ix = 15; ix <= 25; ++ix) {
            g_grid.set(ix, iy, 1);
        }
    }
    for (int k = 0; k < 8; ++k) {
        const int n = frame_points(2.0, -0.4 + 0.04 * k, 0.25);
        nav_test::observe_counted(g_tracker, g_points, n, kFrame_s, 0.0, 0.0, 0.0, thesis_footprint(), &g_grid);
    }
    LONGS_EQUAL(0, g_tracker.moving_count());
}

TEST(MoverTracker, TakesABaseThatStaysPutAsTheRobotDrivesAtItForStatic) {
    for (int k = 0; k < 15; ++k) {
        const double robot_x = 0.05 * k;  // 0.5 m/s towards it
        const int n = frame_points(2.3, 0.1, 0.25, robot_x);
        nav_test::observe_counted(g_tracker, g_points, n, kFrame_s, robot_x, 0.0, 0.0, thesis_footprint());
    }
    LONGS_EQUAL(0, g_tracker.moving_count());
}

TEST(MoverTracker, TakesABaseThatStaysPutAsTheViewTurnsPastItForStatic) {
    // Turning at 0.5 rad/s: the base enters at the view's edge and crosses it.
    for (int k = 0; k < 20; ++k) {
        const double heading = -0.3 + 0.05 * k;
        const int n = frame_points(1.6, 1.2, 0.25, 0.0, 0.0, heading);
        nav_test::observe_counted(g_tracker, g_points, n, kFrame_s, 0.0, 0.0, heading, thesis_footprint());
    }
    LONGS_EQUAL(0, g_tracker.moving_count());
}

TEST(MoverTracker, MeasuresNoSpeedOfAStaticBaseTheViewsEdgeSweepsAcross) {
    // Driving at 0.5 m/s past a base at the view's side edge: the edge,
    // narrowing towards the robot, cuts ever more of it away, and the part
    // seen moves; the base does not.
    double fastest_mps = 0.0;
    for (int k = 0; k < 12; ++k) {
        const double robot_x = 0.05 * k;
        const int n = frame_points(2.2, 1.1, 0.25, robot_x, 0.0, 0.0);
        nav_test::observe_counted(g_tracker, g_points, n, kFrame_s, robot_x, 0.0, 0.0, thesis_footprint());
        for (int t = 0; t < app::nav::kMaxMoverTracks; ++t) {
            const app::nav::MoverTrack& track = g_tracker.track(t);
            if (track.active) {
                fastest_mps = std::fmax(fastest_mps, std::hypot(track.vx_mps, track.vy_mps));
            }
        }
    }
    // Measured: 0.03 m/s; 0.12 m/s with the centroids over the whole blob.
    CHECK_TRUE_TEXT(fastest_mps < 0.08, std::to_string(fastest_mps).c_str());
}

// A static box whose face lies on a cell border (x = 2.0 m): its points
// fill the cells behind the border, and a sliver of 5 mm shows in the next
// cell once the robot is near enough for its pixels to land there.
int box_with_sliver(bool sliver) {
    int n = 0;
    for (double x = 2.005; x < 2.3; x += 0.01) {
        for (double y = -0.195; y < 0.2; y += 0.01) {
            g_points[n++] = FloorPoint{x, y};
        }
    }
    for (double y = -0.195; y < 0.2 && sliver; y += 0.01) {
        g_points[n++] = FloorPoint{1.998, y};
    }
    return n;
}

double evidence_of_the_box(double min_spread_m) {
    app::nav::VisionGridConfig blue_rule;
    blue_rule.min_spread_m = min_spread_m;
    g_tracker.configure(tracker_on(), blue_rule);
    g_tracker.reset();
    nav_test::observe_counted(g_tracker, g_points, box_with_sliver(false), kFrame_s, 0.0, 0.0, 0.0, thesis_footprint());
    nav_test::observe_counted(g_tracker, g_points, box_with_sliver(true), kFrame_s, 0.0, 0.0, 0.0, thesis_footprint());
    double most = 0.0;
    for (int k = 0; k < app::nav::kMaxMoverTracks; ++k) {
        most = std::fmax(most, g_tracker.track(k).evidence);
    }
    return most;
}

TEST(MoverTracker, TakesASliverAtACellBorderForNoLeadingEdge) {
    DOUBLES_EQUAL(0.0, evidence_of_the_box(0.02), 1e-12);
}

TEST(MoverTracker, TakesTheSameSliverForALeadingEdgeWithoutTheSpreadRule) {
    CHECK_TRUE(evidence_of_the_box(0.0) > 0.0);
}

TEST(MoverTracker, MarksTheWayAheadOfAMovingBaseAndNotBehindIt) {
    watch_a_crossing(0.4, 8);
    g_grid.recenter(0.0, 0.0);
    CHECK_TRUE(g_tracker.stamp(&g_grid, 50, 0.0, 0.0, 0.36) > 0);
    const int ix = app::nav::cell_index(2.0);
    // Ahead: 1 m and 2 m along its way from where it is (y = -0.4 + 0.28).
    LONGS_EQUAL(50, g_grid.at(ix, app::nav::cell_index(0.9)));
    LONGS_EQUAL(50, g_grid.at(ix, app::nav::cell_index(1.9)));
    // Behind: where it came from, 0.5 m back.
    LONGS_EQUAL(0, g_grid.at(ix, app::nav::cell_index(-0.7)));
}

TEST(MoverTracker, LeavesTheCellsRoundTheRobotUnmarked) {
    watch_a_crossing(0.4, 8);
    g_grid.recenter(0.0, 0.0);
    // The robot stands in the way, 1 m on: its own cells stay free.
    (void)g_tracker.stamp(&g_grid, 50, 2.0, 1.0, 0.36);
    LONGS_EQUAL(0, g_grid.at(app::nav::cell_index(2.0), app::nav::cell_index(1.0)));
    LONGS_EQUAL(50, g_grid.at(app::nav::cell_index(2.0), app::nav::cell_index(1.5)));
}

TEST(MoverTracker, ForgetsATrackUnseenForTwoSeconds) {
    watch_a_crossing(0.4, 8);
    for (int k = 0; k < 19; ++k) {
        g_tracker.coast(kFrame_s);
    }
    LONGS_EQUAL(1, g_tracker.moving_count());  // 1.9 s: still carried along
    g_tracker.coast(2.0 * kFrame_s);
    LONGS_EQUAL(0, g_tracker.moving_count());
}

TEST(MoverTracker, TracksNothingWithAZeroHorizon) {
    MoverTrackerConfig config = tracker_on();
    config.horizon_s = 0.0;
    g_tracker.configure(config, app::nav::VisionGridConfig{});
    watch_a_crossing(0.4, 8);
    LONGS_EQUAL(0, g_tracker.moving_count());
}

TEST(MoverTracker, IgnoresABlobLargerThanAMover) {
    MoverTrackerConfig config = tracker_on();
    config.max_size_m = 0.4;  // the crossing base is 0.5 m across
    g_tracker.configure(config, app::nav::VisionGridConfig{});
    watch_a_crossing(0.4, 8);
    LONGS_EQUAL(0, g_tracker.moving_count());
}

TEST(MoverTracker, NeverGivesATrackSeenThisFrameToANewBlob) {
    // Sixteen bases tracked, then a seventeenth appears beside them: every
    // slot holds a base seen this frame, so it waits for a free one.
    auto frame = [](int bases) {
        int n = 0;
        for (int k = 0; k < bases; ++k) {
            const double x = 1.0 + 0.4 * (k % 5), y = -1.0 + 0.5 * (k / 5);
            for (double dx = -0.08; dx <= 0.08; dx += 0.01) {
                for (double dy = -0.08; dy <= 0.08; dy += 0.01) {
                    g_points[n++] = FloorPoint{x + dx, y + dy};
                }
            }
        }
        return n;
    };
    nav_test::observe_counted(g_tracker, g_points, frame(16), kFrame_s, 0.0, 0.0, 0.0, thesis_footprint());
    nav_test::observe_counted(g_tracker, g_points, frame(17), kFrame_s, 0.0, 0.0, 0.0, thesis_footprint());
    for (int k = 0; k < app::nav::kMaxMoverTracks; ++k) {
        const app::nav::MoverTrack& t = g_tracker.track(k);
        CHECK_TRUE(t.active);
        CHECK_FALSE(std::hypot(t.x_m - (1.0 + 0.4 * 1), t.y_m - (-1.0 + 0.5 * 3)) < 0.05);  // the seventeenth's place
    }
}

// The navigator reads the marked way: the robot at (5.05, 5.05) facing its
// goal 3 m east, a base crossing 1.5 m ahead from the right.
namespace {

app::nav::Navigator g_navigator;

app::nav::NavigatorConfig navigator_with_movers(double horizon_s) {
    app::nav::NavigatorConfig config;
    config.safety_layer = true;
    config.law.cruise_speed_mps = 1.0;
    config.camera_footprint = thesis_footprint();
    config.movers.horizon_s = horizon_s;
    return config;
}

app::nav::NavOutput drive_beside_a_crossing(double horizon_s) {
    g_navigator.configure(navigator_with_movers(horizon_s));
    app::nav::NavOutput out{};
    for (int k = 0; k < 8; ++k) {
        const int n = frame_points(6.55, 4.2 + 0.04 * k, 0.25, 5.05, 5.05, 0.0);
        app::nav::NavInput input{{5.05, 5.05, 0.0}, {8.05, 5.05}, nullptr, 0, g_points, n, true};
        out = g_navigator.step(input);
    }
    return out;
}

}  // namespace

TEST_GROUP(NavigatorMovers){};

TEST(NavigatorMovers, StopsShortOfTheWayOfABaseCrossingAhead) {
    const app::nav::NavOutput out = drive_beside_a_crossing(5.0);
    CHECK_TRUE(g_navigator.predicted_cells() > 0);
    CHECK_TRUE_TEXT(out.free_ahead_m < 1.5, std::to_string(out.free_ahead_m).c_str());
}

TEST(NavigatorMovers, DrivesOnWithTheTrackerOff) {
    // The base itself is 0.75 m right of the line: nothing mapped ahead.
    const app::nav::NavOutput out = drive_beside_a_crossing(0.0);
    LONGS_EQUAL(0, g_navigator.predicted_cells());
    CHECK_TRUE_TEXT(out.free_ahead_m >= 1.5, std::to_string(out.free_ahead_m).c_str());
}

namespace {

int active_tracks() {
    int n = 0;
    for (int k = 0; k < app::nav::kMaxMoverTracks; ++k) {
        n += g_tracker.track(k).active ? 1 : 0;
    }
    return n;
}

}  // namespace

TEST(MoverTracker, LooksForBasesOnlyInItsSquareOfSixtyFourCells) {
    // The camera's cell (0, 0): the square's corner is cell (-32, -32) and
    // its last column cell 31; the counts' square has one more, cell 32.
    FloorPoint points[6];
    for (int k = 0; k < 6; ++k) {
        points[k] = FloorPoint{3.315 + 0.01 * k, 0.05};  // cell (33, 0): beyond both
    }
    nav_test::observe_counted(g_tracker, points, 6, kFrame_s, 0.05, 0.05, 0.0, thesis_footprint());
    for (int k = 0; k < 6; ++k) {
        points[k] = FloorPoint{3.215 + 0.01 * k, 0.05};  // cell (32, 0): the counts' last column
    }
    nav_test::observe_counted(g_tracker, points, 6, kFrame_s, 0.05, 0.05, 0.0, thesis_footprint());
    LONGS_EQUAL(0, active_tracks());
    for (int k = 0; k < 6; ++k) {
        points[k] = FloorPoint{3.115 + 0.01 * k, 0.05};  // cell (31, 0): the tracker's last column
    }
    nav_test::observe_counted(g_tracker, points, 6, kFrame_s, 0.05, 0.05, 0.0, thesis_footprint());
    LONGS_EQUAL(1, active_tracks());
}
