// The global plan on the robot's own grids (issue 8 item 4), the cone
// clearing of the sonar model (item 1) and the navigator's safety layer
// (item 2).
#include <CppUTest/TestHarness.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "blue_counts.hpp"
#include "nav/histogram_grid.hpp"
#include "nav/navigator.hpp"
#include "nav/planner.hpp"
#include "support/rng.hpp"

using app::nav::HistogramGrid;
using app::nav::kCellSize_m;
using app::nav::kUnreached;
using app::nav::Planner;
using app::nav::PlannerConfig;

namespace {

constexpr double kPi = 3.14159265358979323846;

HistogramGrid g_sonar;
HistogramGrid g_vision;
Planner g_planner;

// A wall of sonar cells along x = wall_ix from iy0 to iy1 (inclusive),
// clipped to the window; kBottom and kTop are the window's edges.
constexpr int kBottom = -1000;
constexpr int kTop = 1000;
void sonar_wall(int wall_ix, int iy0, int iy1) {
    const int lo = iy0 > g_sonar.origin_iy() ? iy0 : g_sonar.origin_iy();
    const int hi = iy1 < g_sonar.origin_iy() + 127 ? iy1 : g_sonar.origin_iy() + 127;
    for (int iy = lo; iy <= hi; ++iy) {
        g_sonar.set(wall_ix, iy, 15);
    }
}

// Both grids centred on the robot at (x, y), as the navigator does.
void centre_on(double x_m, double y_m) {
    g_sonar.recenter(x_m, y_m);
    g_vision.recenter(x_m, y_m);
}

}  // namespace

TEST_GROUP(NavPlanner) {
    void setup() override {
        g_sonar.clear();
        g_vision.clear();
        (void)g_planner.use_avx2(true);  // the defaults, which a test may have changed
        g_planner.skip_repeated_searches(true);
        g_planner.configure(PlannerConfig{});
        centre_on(5.05, 5.05);
    }
};

TEST(NavPlanner, PlansStraightToTheGoalOnAnEmptyGrid) {
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    double x = 0.0, y = 0.0;
    CHECK_TRUE(g_planner.waypoint(5.05, 5.05, &x, &y));
    DOUBLES_EQUAL(5.05 + PlannerConfig{}.lookahead_m, x, kCellSize_m);
    DOUBLES_EQUAL(5.05, y, 1e-9);
    // Straight steps of 10 per 10 cm: 3 m is 300.
    LONGS_EQUAL(300, g_planner.cost_to_goal(50, 50));
}

TEST(NavPlanner, GoesAroundAWallThroughItsOpening) {
    // A wall 1 m ahead from y = 3.0 to 7.0 m, an opening at y = 7.0 .. 8.0.
    sonar_wall(60, kBottom, 69);
    sonar_wall(60, 80, kTop);
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    double x = 0.0, y = 0.0;
    CHECK_TRUE(g_planner.waypoint(5.05, 5.05, &x, &y));
    CHECK_TRUE(y > 5.3);  // heads up, towards the opening
    CHECK_TRUE(g_planner.cost_to_goal(50, 50) > 600);
}

TEST(NavPlanner, KeepsTheRobotsRadiusOffEveryObstacleCell) {
    sonar_wall(60, kBottom, kTop);
    g_sonar.set(60, 50, 15);
    CHECK_TRUE(g_planner.occupied(60, 50) == false);  // nothing planned yet
    (void)g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05);
    CHECK_TRUE(g_planner.occupied(60, 50));
    // Cells whose centre is within the lethal radius are never reached.
    const int lethal_cells = static_cast<int>(PlannerConfig{}.lethal_radius_m / kCellSize_m);
    LONGS_EQUAL(kUnreached, g_planner.cost_to_goal(60 - lethal_cells, 50));
}

TEST(NavPlanner, FindsNoPathThroughAClosedWall) {
    sonar_wall(60, kBottom, kTop);
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    double x = 0.0, y = 0.0;
    CHECK_FALSE(g_planner.waypoint(5.05, 5.05, &x, &y));
}

TEST(NavPlanner, PassesAGapOfTwoRobotDiametersButNotOfOne) {
    // Wall cells at iy <= 44 and iy >= 56: 1.1 m between their edges, what
    // a 1.04 m gap between real surfaces becomes on 10 cm cells.
    sonar_wall(60, kBottom, 44);
    sonar_wall(60, 56, kTop);
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    // Half a metre: closed.
    g_sonar.clear();
    centre_on(5.05, 5.05);
    sonar_wall(60, kBottom, 47);
    sonar_wall(60, 53, kTop);
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
}

TEST(NavPlanner, UsesTheCameraGridAsWellAsTheSonars) {
    for (int iy = g_vision.origin_iy(); iy < g_vision.origin_iy() + 128; ++iy) {
        g_vision.set(60, iy, 2);
    }
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, false, 5.05, 5.05, 8.05, 5.05));
}

TEST(NavPlanner, IgnoresCellsBelowTheOccupiedCertainty) {
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        g_sonar.set(60, iy, PlannerConfig{}.sonar_occupied - 1);
    }
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
}

TEST(NavPlanner, PlansTowardsAGoalOutsideTheWindow) {
    // 20 m east: the window reaches 6.4 m; the plan heads east all the same.
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 25.05, 5.05));
    double x = 0.0, y = 0.0;
    CHECK_TRUE(g_planner.waypoint(5.05, 5.05, &x, &y));
    CHECK_TRUE(x > 5.5);
    DOUBLES_EQUAL(5.05, y, 1e-9);
}

TEST(NavPlanner, AReconfigurationAfterAPlanClearsWhatThePlanLeftAndOnlyASecondInARowSkipsIt) {
    // configure() skips its fills when no plan ran since the last one; a
    // plan's costs, marks and map must all be gone after the next.
    sonar_wall(60, 40, 60);
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    CHECK_TRUE(g_planner.occupied(60, 50));
    CHECK_TRUE(g_planner.cost_to_goal(50, 50) != kUnreached);
    g_planner.configure(PlannerConfig{});
    g_planner.configure(PlannerConfig{});  // nothing to clear: skipped
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        for (int ix = g_sonar.origin_ix(); ix < g_sonar.origin_ix() + 128; ++ix) {
            CHECK_FALSE(g_planner.occupied(ix, iy));
            CHECK_EQUAL(kUnreached, g_planner.cost_to_goal(ix, iy));
            CHECK_EQUAL(0, g_planner.cell_cost(ix, iy));
        }
    }
    // And it plans as a planner configured once does.
    static Planner fresh;
    fresh.configure(PlannerConfig{});
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    CHECK_TRUE(fresh.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    double x = 0.0, y = 0.0, fresh_x = 0.0, fresh_y = 0.0;
    CHECK_TRUE(g_planner.waypoint(5.05, 5.05, &x, &y));
    CHECK_TRUE(fresh.waypoint(5.05, 5.05, &fresh_x, &fresh_y));
    DOUBLES_EQUAL(fresh_x, x, 0.0);
    DOUBLES_EQUAL(fresh_y, y, 0.0);
}

namespace {

// The plan of the wall with an opening (GoesAroundAWallThroughItsOpening),
// asked for until its cost map stops changing: the second plan's map has
// the first's path in it (the hysteresis), the third's the second's, the same.
void plan_round_the_wall_three_times() {
    sonar_wall(60, kBottom, 69);
    sonar_wall(60, 80, kTop);
    for (int k = 0; k < 3; ++k) {
        CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    }
}

}  // namespace

TEST(NavPlanner, DoesNotRunASearchThatWouldRepeatTheLastOne) {
    plan_round_the_wall_three_times();
    LONGS_EQUAL(1, g_planner.searches_repeated());
    // (What it leaves is a run search's: see
    // LeavesWhatARunSearchWouldWhereItSkipsARepeatOnRandomGrids.)
}

TEST(NavPlanner, SearchesAgainWhenTheCostsInTheRegionChange) {
    plan_round_the_wall_three_times();
    const uint32_t before = g_planner.cost_to_goal(50, 50);
    // The opening's lower wall cell moved beside the way up: both cells'
    // bands change the costs round them.
    g_sonar.set(60, 68, 0);
    g_sonar.set(56, 60, 15);
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    LONGS_EQUAL(1, g_planner.searches_repeated());
    CHECK_TRUE(g_planner.cost_to_goal(50, 50) != before);
}

TEST(NavPlanner, SearchesAgainWhenTheRobotHasMovedACell) {
    plan_round_the_wall_three_times();
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.15, 5.05, 8.05, 5.05));
    LONGS_EQUAL(1, g_planner.searches_repeated());
}

TEST(NavPlanner, ForgetsTheLastSearchOnAReconfiguration) {
    // A failed plan leaves no path, so the next one's map is the same: but
    // the reconfiguration cleared the costs the search left behind the wall.
    sonar_wall(60, kBottom, kTop);
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    const uint32_t behind_the_wall = g_planner.cost_to_goal(75, 50);
    CHECK_TRUE(behind_the_wall != kUnreached);
    g_planner.configure(PlannerConfig{});
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    LONGS_EQUAL(0, g_planner.searches_repeated());
    LONGS_EQUAL(behind_the_wall, g_planner.cost_to_goal(75, 50));
}

TEST(NavPlanner, StartsFromANearbyCellWhenTheRobotStandsInsideAnInflatedObstacle) {
    g_sonar.set(52, 50, 15);  // 0.2 m ahead of the robot: its cell is impassable
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 3.05, 5.05));
    double x = 0.0, y = 0.0;
    CHECK_TRUE(g_planner.waypoint(5.05, 5.05, &x, &y));
    CHECK_TRUE(x < 5.05);  // away from the obstacle, towards the goal behind
}

TEST_GROUP(NavSonarCone) {
    app::nav::SonarGridConfig config;
    void setup() override {
        g_sonar.clear();
        g_sonar.recenter(5.05, 5.05);
        config.clear_cone = true;
    }
    void teardown() override { g_sonar.configure(app::nav::GridConfig{}); }
    // A reading from (5.05, 5.05) along +x.
    int read(double range_m) {
        const app::nav::SonarSample sample{range_m, 5.05, 5.05, 0.0, true};
        return app::nav::add_sonar_readings(g_sonar, config, &sample, 1);
    }
};

TEST(NavSonarCone, ClearsCellsOffTheAxisInsideTheCone) {
    // A cell 0.1 m off the axis 1.5 m out (3.8 deg, inside 7.5) clears.
    g_sonar.set(65, 51, 10);
    read(2.0);
    LONGS_EQUAL(9, g_sonar.at(65, 51));
}

TEST(NavSonarCone, LeavesCellsOutsideTheConeAlone) {
    g_sonar.set(55, 53, 10);  // 0.5 m out, 0.3 m off the axis: 31 deg
    read(2.0);
    LONGS_EQUAL(10, g_sonar.at(55, 53));
}

TEST(NavSonarCone, LeavesTheEchosCellAndWhatLiesBeyondIt) {
    g_sonar.set(75, 50, 10);  // 2.5 m: beyond a 2 m echo
    read(2.0);
    LONGS_EQUAL(10, g_sonar.at(75, 50));
    LONGS_EQUAL(1, g_sonar.at(70, 50));  // the echo's cell: incremented, not cleared
}

namespace {

app::nav::Navigator g_navigator;

app::nav::NavigatorConfig safety_config() {
    app::nav::NavigatorConfig config;
    config.safety_layer = true;
    return config;
}

// The robot at (5.05, 5.05) heading `heading_deg`, the goal 3 m east.
app::nav::NavOutput step_at(double heading_deg) {
    const app::nav::NavInput input{{5.05, 5.05, heading_deg * kPi / 180.0}, {8.05, 5.05}, nullptr, 0, nullptr, 0,
                                   false};
    return g_navigator.step(input);
}

}  // namespace

TEST_GROUP(NavSafetyLayer) {
    void setup() override { g_navigator.configure(safety_config()); }
};

namespace {
// Driving east at 1 m/s, then the way is behind the robot: a turn on the spot.
app::nav::NavigatorConfig fast_config(double turn_only_below_mps) {
    app::nav::NavigatorConfig config = safety_config();
    config.law.cruise_speed_mps = 1.0;
    config.turn_only_below_mps = turn_only_below_mps;
    return config;
}
}  // namespace

TEST(NavSafetyLayer, ATurnOnTheSpotWaitsWhileTheBaseMayStillCoastFasterThanTheLimit) {
    g_navigator.configure(fast_config(0.6));
    CHECK_TRUE(step_at(0.0).v_mps > 0.9);
    const app::nav::NavOutput braking = step_at(180.0);
    DOUBLES_EQUAL(0.0, braking.v_mps, 0.0);
    DOUBLES_EQUAL(0.0, braking.omega_radps, 0.0);  // braking straight
    int cycles = 1;
    while (step_at(180.0).omega_radps == 0.0 && cycles < 100) {
        ++cycles;
    }
    // From 1 m/s to 0.6 at 0.3 m/s^2 (brake_decel_mps2), 0.03 m/s a cycle.
    CHECK_TRUE(cycles >= 12 && cycles <= 14);
}

TEST(NavSafetyLayer, ATurnOnTheSpotStartsAtOnceWithoutTheLimit) {
    g_navigator.configure(fast_config(0.0));
    CHECK_TRUE(step_at(0.0).v_mps > 0.9);
    CHECK_TRUE(step_at(180.0).omega_radps != 0.0);
}

TEST(NavSafetyLayer, DrivesAtTheCruiseSpeedWhenTheWayAheadIsClear) {
    const app::nav::NavOutput out = step_at(0.0);
    DOUBLES_EQUAL(0.10, out.v_mps, 1e-9);
    DOUBLES_EQUAL(2.0, out.free_ahead_m, 1e-9);
}

TEST(NavSafetyLayer, StopsShortOfAnObstacleTheMapHoldsDeadAhead) {
    g_navigator.vision_grid().recenter(5.05, 5.05);
    g_navigator.vision_grid().set(54, 50, 10);  // centre 0.4 m ahead: the body has 4 cm left
    const app::nav::NavOutput out = step_at(0.0);
    DOUBLES_EQUAL(0.4 - app::nav::NavigatorConfig{}.safety_radius_m, out.free_ahead_m, 1e-9);
    DOUBLES_EQUAL(0.0, out.v_mps, 1e-6);
}

TEST(NavSafetyLayer, SlowsSoThatItCanStopBeforeTheObstacle) {
    app::nav::NavigatorConfig config = safety_config();
    config.law.cruise_speed_mps = 1.0;
    g_navigator.configure(config);
    g_navigator.sonar_grid().recenter(5.05, 5.05);
    g_navigator.sonar_grid().set(60, 50, 10);  // 1.0 m ahead
    const app::nav::NavOutput out = step_at(0.0);
    const double room_m = 1.0 - config.safety_radius_m - config.min_clearance_m;
    DOUBLES_EQUAL(std::sqrt(2.0 * config.brake_decel_mps2 * room_m), out.v_mps, 1e-9);
}

TEST(NavSafetyLayer, TurnsOnTheSpotWhenFarOffTheSteeringAngle) {
    const app::nav::NavOutput out = step_at(90.0);  // the goal is 90 deg to the right
    DOUBLES_EQUAL(0.0, out.v_mps, 1e-12);
    CHECK_TRUE(out.omega_radps < 0.0);
}

TEST(NavSafetyLayer, IgnoresObstaclesBesideThePathBeyondTheRobotsWidth) {
    g_navigator.vision_grid().recenter(5.05, 5.05);
    g_navigator.vision_grid().set(55, 55, 10);  // 0.5 m ahead, 0.5 m to the left
    const app::nav::NavOutput out = step_at(0.0);
    DOUBLES_EQUAL(2.0, out.free_ahead_m, 1e-9);
}

namespace {

// The safety layer's free distance for one obstacle cell (navigator.cpp's
// free_along_m), written out again.
double reference_free_along_m(double ox, double oy, double c, double s, double reach_m) {
    const double along = ox * c + oy * s;
    const double across = std::fabs(-ox * s + oy * c);
    if (along <= 0.0 || across >= reach_m) return 2.0;
    const double distance_m = std::sqrt(ox * ox + oy * oy);
    if (distance_m < reach_m && distance_m - across < 0.02) return 2.0;
    return std::fmax(0.0, along - std::sqrt(reach_m * reach_m - across * across));
}

}  // namespace

TEST(NavSafetyLayer, MeasuresTheWayAheadAsACellByCellLookAtBothGridsWouldOnRandomGrids) {
    // The clearance ahead reads whole storage rows of marks: against every
    // cell of the active window looked at with at(), on random clutter of
    // both grids round random poses, windows at any offset in the storage,
    // each sensor on and off.
    support::Xorshift64 rng{0xC0FFEEull};
    int with_obstacle = 0;
    for (int trial = 0; trial < 200; ++trial) {
        app::nav::NavigatorConfig config = safety_config();
        config.sonar_enabled = trial % 4 != 1;
        config.vision_enabled = trial % 4 != 2;
        g_navigator.configure(config);
        const double x = -30.0 + 0.01 * rng.below(6000), y = -30.0 + 0.01 * rng.below(6000);
        const double heading = 2.0 * kPi * rng.below(3600) / 3600.0;
        HistogramGrid& sonar = g_navigator.sonar_grid();
        HistogramGrid& vision = g_navigator.vision_grid();
        sonar.recenter(x, y);
        vision.recenter(x, y);
        const int rx = app::nav::cell_index(x), ry = app::nav::cell_index(y);
        const int cells = 2 + rng.below(40);
        for (int k = 0; k < cells; ++k) {
            const int ix = rx - 18 + rng.below(37), iy = ry - 18 + rng.below(37);
            if (rng.below(2) == 0) {
                sonar.set(ix, iy, static_cast<uint8_t>(rng.below(8)));
            } else {
                vision.set(ix, iy, static_cast<uint8_t>(rng.below(4)));
            }
        }
        const app::nav::NavInput input{{x, y, heading}, {x + 3.0, y}, nullptr, 0, nullptr, 0, false};
        const double c = std::cos(heading), s = std::sin(heading);
        double nearest2 = 4.0, free_m = 2.0;
        for (int iy = ry - 16; iy <= ry + 16; ++iy) {
            for (int ix = rx - 16; ix <= rx + 16; ++ix) {
                const bool obstacle = (config.sonar_enabled && sonar.at(ix, iy) >= config.planner.sonar_occupied) ||
                                      (config.vision_enabled && vision.at(ix, iy) >= config.planner.vision_occupied);
                if (!obstacle) continue;
                const double ox = app::nav::cell_centre_m(ix) - x, oy = app::nav::cell_centre_m(iy) - y;
                nearest2 = std::fmin(nearest2, ox * ox + oy * oy);
                free_m = std::fmin(free_m, reference_free_along_m(ox, oy, c, s, config.safety_radius_m));
            }
        }
        with_obstacle += nearest2 < 4.0 ? 1 : 0;
        const app::nav::NavOutput out = g_navigator.step(input);
        DOUBLES_EQUAL(std::sqrt(nearest2), out.nearest_obstacle_m, 0.0);
        DOUBLES_EQUAL(free_m, out.free_ahead_m, 0.0);
    }
    CHECK_TRUE(with_obstacle >= 100);
}

TEST(NavPlanner, KeepsToItsLastWayWhenAnotherBecomesAsGood) {
    // A wall ahead with two 1 m openings equally far up and down.
    sonar_wall(60, kBottom, 30);
    sonar_wall(60, 41, 59);
    sonar_wall(60, 70, kTop);
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    double x = 0.0, y_first = 0.0, y_again = 0.0;
    CHECK_TRUE(g_planner.waypoint(5.05, 5.05, &x, &y_first));
    // The robot a cell towards the other side: without hysteresis the other
    // opening would now be nearer; the plan keeps the first.
    const double nudge_m = y_first > 5.05 ? -0.1 : 0.1;
    centre_on(5.05, 5.05 + nudge_m);
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05 + nudge_m, 8.05, 5.05 + nudge_m));
    CHECK_TRUE(g_planner.waypoint(5.05, 5.05 + nudge_m, &x, &y_again));
    CHECK_TRUE((y_first > 5.05) == (y_again > 5.05 + nudge_m));
}

TEST(NavPlanner, ARelaxedPlanCrossesSonarCellsButNotTheCameras) {
    // Below the certainty that makes a sonar cell solid even then.
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        g_sonar.set(60, iy, PlannerConfig{}.relaxed_sonar_solid - 1);
    }
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, true));
    for (int iy = g_vision.origin_iy(); iy < g_vision.origin_iy() + 128; ++iy) {
        g_vision.set(61, iy, 5);
    }
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, true));
}

namespace {
// A sonar wall across the window at column 65 (x 6.5 m), solid (held at
// relaxed_sonar_solid) except rows from_iy..to_iy, held just below it: the
// only way from the robot at (5.05, 5.05) to the goal at (8.05, 5.05) is a
// relaxed one through those rows.
void solid_wall_crossable_in(int from_iy, int to_iy) {
    const uint8_t solid = PlannerConfig{}.relaxed_sonar_solid;
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        g_sonar.set(65, iy, iy >= from_iy && iy <= to_iy ? static_cast<uint8_t>(solid - 1) : solid);
    }
}
}  // namespace

TEST(NavPlanner, TheThreeTriesRelaxedPlanCrossesWhereTheRegionRoundTheRobotAndTheGoalReaches) {
    solid_wall_crossable_in(40, 60);  // y 4.0-6.1 m: beside the robot and the goal
    const Planner::Outcome outcome =
        g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, nullptr, false);
    CHECK_TRUE(outcome.planned);
    CHECK_TRUE(outcome.relaxed);
}

TEST(NavPlanner, TheThreeTriesRelaxedPlanDoesNotLookBeyondTheRegionRoundTheRobotAndTheGoal) {
    // y 9.5-10.5 m: the relaxed plan's region reaches 1.5 m beyond the
    // robot and the goal (y 5.05); the whole window, 6.4 m.
    solid_wall_crossable_in(95, 105);
    const Planner::Outcome outcome =
        g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, nullptr, false);
    CHECK_FALSE(outcome.planned);
    // A relaxed plan asked for the whole window finds that way.
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, true, nullptr, true));
}

namespace {
// Both planners have a waypoint for the robot at (5.05, 5.05), the same to the bit.
void same_waypoint_from_the_robot(const Planner& expected, const Planner& actual) {
    double ax = 0.0, ay = 0.0, bx = 0.0, by = 0.0;
    CHECK_TRUE(expected.waypoint(5.05, 5.05, &bx, &by));
    CHECK_TRUE(actual.waypoint(5.05, 5.05, &ax, &ay));
    DOUBLES_EQUAL(bx, ax, 0.0);
    DOUBLES_EQUAL(by, ay, 0.0);
}
}  // namespace

TEST(NavPlanner, TheThreeTriesAfterARegionTryThatFoundNoWayAskFirstAndSearchOnlyTheWholeWindowAgain) {
    // A sonar wall across the window at x 6.5 m, open at y 9.5-10.5 m: 4.5 m
    // beyond the robot and the goal (y 5.05), outside the region's 3 m, so
    // the region's try finds no way and the whole window's finds that one.
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        g_sonar.set(65, iy, iy >= 95 && iy <= 105 ? 0 : 15);
    }
    const Planner::Outcome first =
        g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, nullptr, false);
    CHECK_TRUE(first.planned);
    CHECK_FALSE(first.relaxed);
    LONGS_EQUAL(0, g_planner.searches_repeated());
    // Again on the same grids: the region's try asks first (no search) and
    // the whole window's search is the last one run, repeated, so skipped;
    // had the region's search run again between them, nothing would repeat.
    const Planner::Outcome second =
        g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, nullptr, false);
    CHECK_TRUE(second.planned);
    CHECK_FALSE(second.relaxed);
    LONGS_EQUAL(1, g_planner.searches_repeated());
    // The same plan as the region's and the whole window's plan() calls give.
    static Planner two_calls;
    two_calls.configure(PlannerConfig{});
    CHECK_FALSE(two_calls.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    CHECK_TRUE(two_calls.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, false, nullptr, true));
    same_waypoint_from_the_robot(two_calls, g_planner);
    LONGS_EQUAL(two_calls.cost_to_goal(60, 50), g_planner.cost_to_goal(60, 50));
}

TEST(NavPlanner, TheThreeTriesAskingFirstPlanAsTheRegionsOwnPlanWithTheHysteresisOfTheLastPath) {
    // Two planners remember the same path round a wall; then, the wall a
    // cell longer, one plans by the three tries told the last plan failed
    // (the region's try asks first, on the whole window's map without the
    // hysteresis), the other by the region's plan(): the same costs in
    // every cell, the same waypoint (the hysteresis of the path kept).
    static Planner region_alone;
    region_alone.configure(PlannerConfig{});
    sonar_wall(60, 44, 60);
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    CHECK_TRUE(region_alone.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    sonar_wall(60, 43, 61);
    const Planner::Outcome outcome =
        g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, nullptr, true);
    CHECK_TRUE(outcome.planned);
    CHECK_FALSE(outcome.relaxed);
    CHECK_TRUE(region_alone.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05));
    int reached = 0;
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        for (int ix = g_sonar.origin_ix(); ix < g_sonar.origin_ix() + 128; ++ix) {
            if (region_alone.cost_to_goal(ix, iy) != g_planner.cost_to_goal(ix, iy)) {
                FAIL("a cell's cost to the goal differs from the region's own plan's");
            }
            reached += g_planner.cost_to_goal(ix, iy) != kUnreached ? 1 : 0;
        }
    }
    CHECK(reached > 100);
    same_waypoint_from_the_robot(region_alone, g_planner);
    // Off the path a cell costs the hysteresis more: the map searched was the region's own.
    LONGS_EQUAL(region_alone.cell_cost(50, 30), g_planner.cell_cost(50, 30));
    CHECK(g_planner.cell_cost(50, 30) > 0);
}

TEST(NavPlanner, TheRelaxedPlansRegionIsNarrowerThanTheStrictTries) {
    // y 6.7-7.9 m: the way's cells (y 7.0-7.6, the rows the solid ones'
    // lethal discs leave) lie 2-2.5 m beyond the robot and the goal (y
    // 5.05): inside the strict tries' 3 m, outside the relaxed plan's 1.5 m.
    solid_wall_crossable_in(67, 79);
    CHECK_FALSE(g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, nullptr, false)
                    .planned);
    PlannerConfig as_wide;
    as_wide.relaxed_region_margin_m = as_wide.region_margin_m;
    g_planner.configure(as_wide);
    const Planner::Outcome outcome =
        g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, nullptr, false);
    CHECK_TRUE(outcome.planned);
    CHECK_TRUE(outcome.relaxed);
}

TEST(NavPlanner, ARelaxedPlanWithTheFloorGridCrossesOnlyWhatTheCameraSawBare) {
    static HistogramGrid floor;
    floor.clear();
    floor.recenter(5.05, 5.05);
    sonar_wall(60, kBottom, kTop);
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, true, &floor));
    for (int iy = 40; iy <= 60; ++iy) {
        floor.set(60, iy, PlannerConfig{}.relaxed_floor_frames);
    }
    CHECK_TRUE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, true, &floor));
}

namespace {
// A floor grid round the robot that the camera has not looked at anywhere.
HistogramGrid& unseen_floor() {
    static HistogramGrid floor;
    floor.clear();
    floor.recenter(5.05, 5.05);
    return floor;
}

// A sonar wall 1 m ahead across the window at `certainty`, its floor counted
// `bare_frames` by the camera everywhere; the look rule below 8.
bool relaxed_plan_through_a_wall(uint8_t certainty, uint8_t bare_frames) {
    HistogramGrid& floor = unseen_floor();
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        g_sonar.set(60, iy, certainty);
        floor.set(60, iy, bare_frames);
    }
    PlannerConfig config;
    config.relaxed_unseen_below = 8;
    g_planner.configure(config);
    return g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, true, &floor);
}
}  // namespace

TEST(NavPlanner, ARelaxedPlanGoesToLookAtAWeaklyHeldSonarCellTheCameraHasNotSeen) {
    CHECK_TRUE(relaxed_plan_through_a_wall(7, 0));
}

TEST(NavPlanner, ARelaxedPlanKeepsASonarCellTwoNearEchoesHoldThoughTheCameraHasNotSeenIt) {
    CHECK_FALSE(relaxed_plan_through_a_wall(8, 0));
}

TEST(NavPlanner, ARelaxedPlanKeepsAWeaklyHeldSonarCellTheCameraLookedAtTooFewTimes) {
    CHECK_FALSE(relaxed_plan_through_a_wall(7, PlannerConfig{}.relaxed_floor_frames - 1));
}

TEST(NavPlanner, ARelaxedPlanWithoutTheCameraHasNothingToGoAndLookWith) {
    (void)relaxed_plan_through_a_wall(7, 0);
    HistogramGrid& floor = unseen_floor();
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, false, 5.05, 5.05, 8.05, 5.05, true, &floor));
}

TEST(NavPlanner, AStrictPlanKeepsAWeaklyHeldSonarCellTheCameraHasNotSeen) {
    (void)relaxed_plan_through_a_wall(7, 0);
    HistogramGrid& floor = unseen_floor();
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, false, &floor));
}

TEST(NavPlanner, ARelaxedPlanKeepsEveryUnseenSonarCellWithTheLookRuleOff) {
    (void)relaxed_plan_through_a_wall(7, 0);
    HistogramGrid& floor = unseen_floor();
    g_planner.configure(PlannerConfig{});
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, true, &floor));
}

namespace {
// A wall 1 m ahead: sonar cells up to iy 45, camera (blue) cells from
// `blue_from` up; in the gap between, a sonar cell at (60, 50) that the
// camera saw bare `bare_frames` times. The smear rule on (3 frames, 3 cells).
bool plans_through_the_smeared_gap(int blue_from, uint8_t bare_frames) {
    HistogramGrid& floor = unseen_floor();
    sonar_wall(60, kBottom, 45);
    for (int iy = blue_from; iy < g_vision.origin_iy() + 128; ++iy) {
        g_vision.set(60, iy, 10);
    }
    g_sonar.set(60, 50, 15);
    floor.set(60, 50, bare_frames);
    PlannerConfig config;
    config.smear_floor_frames = 3;
    config.smear_reach_cells = 3;
    g_planner.configure(config);
    return g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, false, &floor);
}
}  // namespace

TEST(NavPlanner, TakesASonarCellSeenBareBesideABlueBaseForItsSmear) {
    CHECK_TRUE(plans_through_the_smeared_gap(53, 3));  // the blue 3 cells off
}

TEST(NavPlanner, KeepsASonarCellTheCameraSawBareTooFewTimes) {
    CHECK_FALSE(plans_through_the_smeared_gap(53, 2));
}

TEST(NavPlanner, KeepsASonarCellSeenBareWithNoBlueBaseNearIt) {
    CHECK_FALSE(plans_through_the_smeared_gap(54, 3));  // the blue 4 cells off
}

TEST(NavPlanner, KeepsASonarCellSeenBareWhenTheSmearRuleIsOff) {
    (void)plans_through_the_smeared_gap(53, 3);
    HistogramGrid& floor = unseen_floor();
    floor.set(60, 50, 3);
    g_planner.configure(PlannerConfig{});
    CHECK_FALSE(g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, false, &floor));
}

namespace {
// The sonar grid at 40 in a box round the robot (every cone of the tests
// below inside it), and a copy in `before`.
void fill_round_the_robot(HistogramGrid* before) {
    g_sonar.clear();
    g_sonar.recenter(5.05, 5.05);
    for (int iy = -15; iy < 115; ++iy) {
        for (int ix = -15; ix < 115; ++ix) {
            g_sonar.set(ix, iy, 40);
        }
    }
    *before = g_sonar;
}

// Checks every cell of the box after one reading against the reference: a
// centre nearer than the range less a cell and inside the half-angle is one
// lower than `before`, the echo's own cell one increment higher. Returns how
// many centres lie within a micrometre of the arc or an edge.
int check_against_the_reference_cone(const HistogramGrid& before, const app::nav::SonarSample& sample,
                                     const app::nav::SonarGridConfig& config) {
    const double reach_m = sample.range_m - kCellSize_m;
    const double c = std::cos(sample.axis_rad), s = std::sin(sample.axis_rad);
    const double cos_half = std::cos(config.cone_half_angle_rad);
    const int hit_ix = app::nav::cell_index(sample.sensor_x_m + sample.range_m * c);
    const int hit_iy = app::nav::cell_index(sample.sensor_y_m + sample.range_m * s);
    int boundary_cases = 0;
    for (int iy = 0; iy < 100; ++iy) {
        for (int ix = 0; ix < 100; ++ix) {
            const double ox = app::nav::cell_centre_m(ix) - sample.sensor_x_m;
            const double oy = app::nav::cell_centre_m(iy) - sample.sensor_y_m;
            const double d2 = ox * ox + oy * oy, along = ox * c + oy * s;
            const bool in_cone = reach_m > 0.0 && !(d2 > reach_m * reach_m || along <= 0.0 ||
                                                    along * along < cos_half * cos_half * d2);
            const double d = std::sqrt(d2);
            if (d > 0.0 && (std::fabs(d - reach_m) < 1e-6 || std::fabs(along / d - cos_half) < 1e-9)) {
                ++boundary_cases;
            }
            int value = before.at(ix, iy) - (in_cone ? 1 : 0);
            if (ix == hit_ix && iy == hit_iy) value += g_sonar.config().increment;  // the echo's own cell
            LONGS_EQUAL(value, g_sonar.at(ix, iy));
        }
    }
    return boundary_cases;
}
}  // namespace

TEST(NavSonarCone, ClearsExactlyTheCellsATestOfItsWholeBoundingBoxFindsOnRandomReadings) {
    // The reference tests every cell of a box round the cone with the same
    // test: centre nearer than the range less a cell, inside the half-angle.
    static HistogramGrid expected;
    support::Xorshift64Star rng{0x2545F4914F6CDD1Dull};
    auto uniform = [&rng]() { return rng.uniform(); };
    config.clear_amount = 1;
    for (int k = 0; k < 400; ++k) {
        fill_round_the_robot(&expected);
        // Axes at any angle, the four axis-aligned ones among them.
        const double axis = k < 4 ? k * kPi / 2.0 : 2.0 * kPi * uniform();
        const app::nav::SonarSample sample{0.25 + 3.7 * uniform(), 4.0 + 2.0 * uniform(), 4.0 + 2.0 * uniform(), axis,
                                           true};
        (void)app::nav::add_sonar_readings(g_sonar, config, &sample, 1);
        (void)check_against_the_reference_cone(expected, sample, config);
    }
}

TEST(NavSonarCone, ClearsExactlyTheCellsATestOfItsWholeBoundingBoxFindsForConesAlongTheColumns) {
    // Axes within 45 deg of +-y, which clear_cone clears column by column
    // (those with an edge near a row or a column aside, which it clears by
    // rows): the same cells as the reference's test of every cell.
    static HistogramGrid expected;
    support::Xorshift64Star rng{0x94D049BB133111EBull};
    auto uniform = [&rng]() { return rng.uniform(); };
    config.clear_amount = 1;
    for (int k = 0; k < 400; ++k) {
        fill_round_the_robot(&expected);
        const double axis = (k % 2 == 0 ? kPi / 2.0 : -kPi / 2.0) + (uniform() - 0.5) * (kPi / 2.0);
        const app::nav::SonarSample sample{0.25 + 3.7 * uniform(), 4.0 + 2.0 * uniform(), 4.0 + 2.0 * uniform(), axis,
                                           true};
        (void)app::nav::add_sonar_readings(g_sonar, config, &sample, 1);
        (void)check_against_the_reference_cone(expected, sample, config);
    }
}

TEST(NavSonarCone, ClearsExactlyTheCellsATestOfItsWholeBoundingBoxFindsWhereCellCentresLieOnTheConesEdges) {
    // Sensors on cell centres and corners, axes at multiples of 7.5 deg (an
    // edge along the columns, or through a line of centres), ranges of
    // whole cells (the reach's arc through centres): the cells whose test is
    // decided by rounding, which clear_cone tests one by one. Not an edge
    // along the rows (axes 7.5, 172.5, 187.5, 352.5 deg): through a row of
    // centres, the test's answers along it are rounding's, not one run,
    // there and in the first written cone alike (clear_cone then walks the
    // widened interval as that did).
    static HistogramGrid expected;
    support::Xorshift64 rng{0x9E3779B97F4A7C15ull};
    config.clear_amount = 1;
    int boundary_cases = 0;
    for (int k = 0; k < 300; ++k) {
        fill_round_the_robot(&expected);
        int step = rng.below(48);  // multiples of 7.5 deg
        if (step == 1 || step == 23 || step == 25 || step == 47) {
            step = 0;  // an edge along the rows
        }
        const double axis = (kPi / 24.0) * static_cast<double>(step);
        const double offset = rng.below(2) == 0 ? 0.05 : 0.0;                  // a centre or a corner
        const double x = 0.1 * (40 + rng.below(20)) + offset, y = 0.1 * (40 + rng.below(20)) + offset;
        const double range = 0.1 * (3 + rng.below(36));
        const app::nav::SonarSample sample{range, x, y, axis, true};
        (void)app::nav::add_sonar_readings(g_sonar, config, &sample, 1);
        boundary_cases += check_against_the_reference_cone(expected, sample, config);
    }
    CHECK_TRUE(boundary_cases >= 100);
}

TEST(NavSonarCone, ClearsTheSameCellsWithItsRowsInAvx2LanesAsOneByOne) {
    // Random readings and the boundary cases above (sensors on centres and
    // corners, axes at multiples of 7.5 deg, ranges of whole cells), round
    // the origin (cones across negative coordinates, where a cell's index
    // steps down from the truncation), each into two grids alike: the rows
    // met four at a time and one by one.
    if (!hal::cpu_has_avx2()) {
        UT_PRINT("no AVX2 on this CPU: the rows are met one by one alone");
        return;
    }
    static HistogramGrid before, one_by_one;
    support::Xorshift64 rng{0xD1B54A32D192ED03ull};
    app::nav::SonarGridConfig by_rows = config;
    by_rows.cone_lanes = false;
    config.clear_amount = by_rows.clear_amount = 1;
    int differing = 0, cleared = 0;
    for (int k = 0; k < 600; ++k) {
        g_sonar.recenter(0.05, 0.05);
        for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
            for (int ix = g_sonar.origin_ix(); ix < g_sonar.origin_ix() + 128; ++ix) {
                g_sonar.set(ix, iy, 40);
            }
        }
        before = g_sonar;
        one_by_one = g_sonar;
        const bool boundary = k % 2 == 1;
        const double axis = boundary ? (kPi / 24.0) * rng.below(48) : 2.0 * kPi * rng.uniform();
        const double offset = rng.below(2) == 0 ? 0.05 : 0.0;
        const double x = boundary ? 0.1 * (rng.below(20) - 10) + offset : 2.0 * rng.uniform() - 1.0;
        const double y = boundary ? 0.1 * (rng.below(20) - 10) + offset : 2.0 * rng.uniform() - 1.0;
        const double range = boundary ? 0.1 * (3 + rng.below(36)) : 0.25 + 3.7 * rng.uniform();
        const app::nav::SonarSample sample{range, x, y, axis, true};
        (void)app::nav::add_sonar_readings(g_sonar, config, &sample, 1);
        (void)app::nav::add_sonar_readings(one_by_one, by_rows, &sample, 1);
        for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
            for (int ix = g_sonar.origin_ix(); ix < g_sonar.origin_ix() + 128; ++ix) {
                differing += g_sonar.at(ix, iy) != one_by_one.at(ix, iy) ? 1 : 0;
                cleared += g_sonar.at(ix, iy) < before.at(ix, iy) ? 1 : 0;
            }
        }
    }
    LONGS_EQUAL(0, differing);
    CHECK_TRUE(cleared > 10000);
}

TEST(NavSonarCone, ASilentSonarClearsItsConeOutToTheNoEchoRangeWhenTheOptionIsOn) {
    config.clear_on_no_echo = true;
    config.no_echo_clear_range_m = 1.0;
    g_sonar.set(58, 50, 10);  // 0.8 m out
    g_sonar.set(62, 50, 10);  // 1.2 m out: beyond the range
    app::nav::SonarSample silent{0.0, 5.05, 5.05, 0.0, false, true};
    (void)app::nav::add_sonar_readings(g_sonar, config, &silent, 1);
    LONGS_EQUAL(9, g_sonar.at(58, 50));
    LONGS_EQUAL(10, g_sonar.at(62, 50));
    config.clear_on_no_echo = false;
    (void)app::nav::add_sonar_readings(g_sonar, config, &silent, 1);
    LONGS_EQUAL(9, g_sonar.at(58, 50));
}

TEST(NavSonarCone, AFarEchoAddsLessThanANearOneWhenWeighedByRange) {
    config.weigh_by_range = true;
    config.far_range_m = 1.2;
    config.far_increment = 1;
    g_sonar.configure(app::nav::GridConfig{4, 15});
    (void)read(2.0);  // first: the nearer echo's cone would clear the cell at 1 m
    (void)read(1.0);
    LONGS_EQUAL(4, g_sonar.at(60, 50));
    LONGS_EQUAL(1, g_sonar.at(70, 50));
}

TEST_GROUP(NavCameraFloor) {
    app::nav::VisionGridUpdater updater;
    app::nav::VisionGridConfig config;
    app::nav::CameraFootprint footprint{{{0.8, 0.5}, {0.8, -0.5}, {1.5, -0.8}, {1.5, 0.8}}};
    void setup() override {
        g_vision.clear();
        g_vision.recenter(5.05, 5.05);
        g_sonar.clear();  // stands in for the floor grid
        g_sonar.recenter(5.05, 5.05);
    }
};

TEST(NavCameraFloor, ClearsTheCameraGridWhereTheFloorInViewIsBare) {
    g_vision.set(61, 50, 5);  // 1.1 m ahead, in view, no blue this frame
    (void)nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, nullptr, 0);
    CHECK_TRUE(updater.clear_floor(g_vision, g_sonar, config, footprint, 5.05, 5.05, 0.0) > 0);
    LONGS_EQUAL(4, g_vision.at(61, 50));
    LONGS_EQUAL(1, g_sonar.at(61, 50));
}

TEST(NavCameraFloor, LeavesCellsOutsideTheViewAlone) {
    g_vision.set(45, 50, 5);  // behind the robot
    (void)nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, nullptr, 0);
    (void)updater.clear_floor(g_vision, g_sonar, config, footprint, 5.05, 5.05, 0.0);
    LONGS_EQUAL(5, g_vision.at(45, 50));
}

TEST(NavCameraFloor, ResetsTheFloorCountOfACellWithBlueInIt) {
    static app::nav::FloorPoint blue[6];
    for (auto& p : blue) {
        p = app::nav::FloorPoint{6.15, 5.05};
    }
    g_sonar.set(61, 50, 7);
    (void)nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, blue, 6);
    (void)updater.clear_floor(g_vision, g_sonar, config, footprint, 5.05, 5.05, 0.0);
    LONGS_EQUAL(0, g_sonar.at(61, 50));
    LONGS_EQUAL(1, g_vision.at(61, 50));
}

// The spread option: ten blue points down the cell (6.1-6.2, 5.0-5.1), all
// within `depth_m` of its low x edge, as a base whose edge lies on the
// border shows when the projection errs by a centimetre.
namespace {
void see_strip(app::nav::VisionGridUpdater& updater, const app::nav::VisionGridConfig& config, double depth_m) {
    static app::nav::FloorPoint blue[10];
    for (int k = 0; k < 10; ++k) {
        blue[k] = app::nav::FloorPoint{6.1005 + depth_m * k / 9.0, 5.0005 + 0.0099 * k};
    }
    (void)nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, blue, 10);
}
}  // namespace

TEST(NavCameraFloor, ASliverOfBlueAlongACellsBorderIsNoBlueCellWithTheSpreadOption) {
    config.min_spread_m = 0.02;
    see_strip(updater, config, 0.01);
    LONGS_EQUAL(0, g_vision.at(61, 50));
    // The same points without the option: the thesis' rule counts them.
    config.min_spread_m = 0.0;
    see_strip(updater, config, 0.01);
    LONGS_EQUAL(1, g_vision.at(61, 50));
}

TEST(NavCameraFloor, BlueSpreadOverACellIsABlueCellWithTheSpreadOption) {
    config.min_spread_m = 0.02;
    see_strip(updater, config, 0.03);
    LONGS_EQUAL(1, g_vision.at(61, 50));
}

TEST(NavCameraFloor, ASliverCellSeenInViewCountsAsBareFloorWithTheSpreadOption) {
    config.min_spread_m = 0.02;
    g_vision.set(61, 50, 5);
    see_strip(updater, config, 0.01);
    (void)updater.clear_floor(g_vision, g_sonar, config, footprint, 5.05, 5.05, 0.0);
    LONGS_EQUAL(4, g_vision.at(61, 50));
    LONGS_EQUAL(1, g_sonar.at(61, 50));
}

// The camera's doubt beside a partly seen blue base: six blue points put a
// cell at 0.9 m ahead, just inside the footprint's near edge (0.8 m).
namespace {
void see_blue_at(app::nav::VisionGridUpdater& updater, const app::nav::VisionGridConfig& config,
                 const app::nav::CameraFootprint& footprint, double x_m, double y_m) {
    static app::nav::FloorPoint blue[6];
    for (auto& p : blue) {
        p = app::nav::FloorPoint{x_m, y_m};
    }
    (void)nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, blue, 6);
    (void)updater.clear_floor(g_vision, g_sonar, config, footprint, 5.05, 5.05, 0.0);
}
constexpr double kDoubt_m = 0.3;
constexpr uint8_t kDoubtLevel = 2;
constexpr double kRobotRadius_m = 0.26;
}  // namespace

TEST(NavCameraFloor, MarksUnseenCellsBesideABlueCellAtTheViewsEdgeAsObstacles) {
    see_blue_at(updater, config, footprint, 5.95, 5.05);  // cell (59, 50), in view
    CHECK_TRUE(updater.mark_doubt_beside_blue(g_vision, g_sonar, nullptr, config, footprint, kDoubt_m, kDoubtLevel, 5.05,
                                              5.05, 0.0, kRobotRadius_m) > 0);
    LONGS_EQUAL(kDoubtLevel, g_vision.at(58, 50));  // 0.8 m ahead: out of view
    LONGS_EQUAL(kDoubtLevel, g_vision.at(56, 50));  // 0.3 m from the blue cell
    LONGS_EQUAL(0, g_vision.at(55, 50));            // 0.4 m: beyond the doubt
}

TEST(NavCameraFloor, DoubtsTheUnseenCellsWithinTheRadiusADiscOfCells) {
    see_blue_at(updater, config, footprint, 5.95, 5.05);  // cell (59, 50); the view begins at cell 59
    (void)updater.mark_doubt_beside_blue(g_vision, g_sonar, nullptr, config, footprint, kDoubt_m, kDoubtLevel, 5.05, 5.05, 0.0,
                                         kRobotRadius_m);
    LONGS_EQUAL(kDoubtLevel, g_vision.at(57, 52));  // 2 and 2 cells off: 8 <= 9 (0.3 m is 3 cells)
    LONGS_EQUAL(kDoubtLevel, g_vision.at(56, 50));  // 3 and 0: 9
    LONGS_EQUAL(0, g_vision.at(56, 51));            // 3 and 1: 10, outside the disc
    LONGS_EQUAL(0, g_vision.at(57, 53));            // 2 and 3: 13
}

TEST(NavCameraFloor, DoesNotDoubtACellTheCameraHasSeenBare) {
    g_sonar.set(58, 50, 1);  // the floor grid: seen bare once
    see_blue_at(updater, config, footprint, 5.95, 5.05);
    (void)updater.mark_doubt_beside_blue(g_vision, g_sonar, nullptr, config, footprint, kDoubt_m, kDoubtLevel, 5.05, 5.05, 0.0,
                                         kRobotRadius_m);
    LONGS_EQUAL(0, g_vision.at(58, 50));
}

TEST(NavCameraFloor, LeavesTheCellsInViewThisFrameAsTheCameraSawThem) {
    static app::nav::FloorPoint blue[12];  // two neighbouring blue cells in view, (59, 50) and (60, 50)
    for (int k = 0; k < 12; ++k) {
        blue[k] = app::nav::FloorPoint{k < 6 ? 5.95 : 6.05, 5.05};
    }
    (void)nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, blue, 12);
    (void)updater.clear_floor(g_vision, g_sonar, config, footprint, 5.05, 5.05, 0.0);
    (void)updater.mark_doubt_beside_blue(g_vision, g_sonar, nullptr, config, footprint, kDoubt_m, kDoubtLevel, 5.05, 5.05, 0.0,
                                         kRobotRadius_m);
    LONGS_EQUAL(1, g_vision.at(60, 50));  // one frame's blue, not raised to the doubt's level
}

TEST(NavCameraFloor, DoesNotDoubtCellsBeyondTheViewsFarEdge) {
    // Cell (64, 57): 1.4 m ahead, 0.7 m left, just inside the view's left
    // edge (0.76 m there); the far edge is 1.5 m ahead.
    see_blue_at(updater, config, footprint, 6.45, 5.75);
    (void)updater.mark_doubt_beside_blue(g_vision, g_sonar, nullptr, config, footprint, kDoubt_m, kDoubtLevel, 5.05, 5.05, 0.0,
                                         kRobotRadius_m);
    LONGS_EQUAL(0, g_vision.at(66, 57));            // 1.6 m ahead: seen before the robot can get there
    LONGS_EQUAL(kDoubtLevel, g_vision.at(64, 59));  // 0.9 m left: beside the view
}

TEST(NavCameraFloor, DoesNotDoubtBesideABlueCellTheSonarEchoesFrom) {
    static HistogramGrid sonar;  // a tall blue obstacle: the ring maps it
    sonar.clear();
    sonar.recenter(5.05, 5.05);
    sonar.set(60, 51, 1);  // next to the blue cell (59, 50)
    see_blue_at(updater, config, footprint, 5.95, 5.05);
    (void)updater.mark_doubt_beside_blue(g_vision, g_sonar, &sonar, config, footprint, kDoubt_m, kDoubtLevel, 5.05,
                                         5.05, 0.0, kRobotRadius_m);
    LONGS_EQUAL(0, g_vision.at(58, 50));
}

TEST(NavCameraFloor, NeverDoubtsTheCellsTheRobotStandsOn) {
    see_blue_at(updater, config, footprint, 5.35, 5.05);  // cell (53, 50), 0.3 m ahead, below the view
    (void)updater.mark_doubt_beside_blue(g_vision, g_sonar, nullptr, config, footprint, kDoubt_m, kDoubtLevel, 5.05, 5.05, 0.0,
                                         kRobotRadius_m);
    LONGS_EQUAL(0, g_vision.at(51, 50));            // 0.1 m from the robot's centre
    LONGS_EQUAL(kDoubtLevel, g_vision.at(54, 50));  // 0.4 m: beside the blue, unseen
}

// The doubt behind a short blue base: a blue cell at (6.45, 5.05), cell
// (64, 50), 1.4 m ahead and in view; the cells behind it on the camera's ray
// (+x) are beyond the view's far edge (1.5 m). A beam from the robot along
// +x with its echo at 3 m passes over it: a base below the ring.
namespace {
constexpr double kDepth_m = 0.25;
HistogramGrid& empty_sonar() {
    static HistogramGrid sonar;
    sonar.clear();
    sonar.recenter(5.05, 5.05);
    return sonar;
}
int doubt_behind(app::nav::VisionGridUpdater& updater, const HistogramGrid& sonar, double echo_m, double axis_rad,
                 double keep_clear_m = kRobotRadius_m, double round_m = 0.0) {
    const app::nav::SonarSample beam{echo_m, 5.05, 5.05, axis_rad, true};
    return updater.mark_doubt_behind_short_blue(g_vision, g_sonar, sonar, &beam, 1, kDepth_m, round_m, kDoubtLevel,
                                                5.05, 5.05, keep_clear_m);
}
}  // namespace

namespace {

// One frame through add_frame(), clear_floor(), mark_doubt_beside_blue()
// and mark_doubt_behind_short_blue() into its own grids, from counts of
// the points made the given way.
struct FramePath {
    app::nav::VisionGridUpdater updater;
    HistogramGrid vision, floor;
    app::nav::BlueCellCounts counts;
    void start() {
        vision.clear();
        vision.recenter(5.05, 5.05);
        floor.clear();
        floor.recenter(5.05, 5.05);
    }
    int frame(const app::nav::VisionGridConfig& config, const app::nav::CameraFootprint& footprint,
               const app::nav::BlueCellCounts::Wanted& wanted, double x_m, double y_m, double heading_rad,
               const app::nav::FloorPoint* points, int count, const app::nav::SonarSample* beams, int beam_count,
               const HistogramGrid& sonar) {
        counts.count(x_m, y_m, points, count, wanted);
        const int blue = updater.add_frame(vision, config, counts);
        (void)updater.clear_floor(vision, floor, config, footprint, x_m, y_m, heading_rad);
        (void)updater.mark_doubt_beside_blue(vision, floor, nullptr, config, footprint, 0.3, 2, x_m, y_m, heading_rad,
                                             0.26);
        (void)updater.mark_doubt_behind_short_blue(vision, floor, sonar, beams, beam_count, 0.25, 0.1, 2, x_m, y_m,
                                                   0.26);
        return blue;
    }
};

}  // namespace

TEST(NavCameraFloor, LooksForBlueCellsOnlyInThePointsBoxAndLeavesTheGridsAsTheWholeWindowsLookDoes) {
    // The same frames counted with the points' box (the navigator's way
    // with the tracker: places and point cells) and without (the window
    // alone: every cell looked at); the spread rule off, as it must be for
    // a count without places.
    static FramePath with_box, whole_window;
    with_box.start();
    whole_window.start();
    config.min_spread_m = 0.0;
    const app::nav::BlueCellCounts::Wanted box_wanted{};
    const app::nav::BlueCellCounts::Wanted window_wanted{config.window_cells, false, false};
    support::Xorshift64 random{2026};
    static app::nav::FloorPoint points[400];
    int blue_cells = 0;
    for (int frame = 0; frame < 300; ++frame) {
        const double x = 5.05 + 0.4 * (random.uniform() - 0.5), y = 5.05 + 0.4 * (random.uniform() - 0.5);
        const double heading = 6.283 * random.uniform();
        // Clusters of 4-15 points a few centimetres across, anywhere in the
        // window (3.3 m) and a little beyond: the box's edges are theirs.
        int count = 0;
        const int clusters = 1 + random.below(8);
        for (int c = 0; c < clusters; ++c) {
            const double cx = x + 3.6 * (random.uniform() - 0.5), cy = y + 3.6 * (random.uniform() - 0.5);
            const int n = 4 + random.below(12);
            for (int k = 0; k < n && count < 400; ++k) {
                points[count++] =
                    app::nav::FloorPoint{cx + 0.06 * random.uniform(), cy + 0.06 * random.uniform()};
            }
        }
        app::nav::SonarSample beams[3];
        for (app::nav::SonarSample& beam : beams) {
            beam = app::nav::SonarSample{0.5 + 3.0 * random.uniform(), x, y, 6.283 * random.uniform(), true};
        }
        blue_cells += with_box.frame(config, footprint, box_wanted, x, y, heading, points, count, beams, 3, empty_sonar());
        whole_window.frame(config, footprint, window_wanted, x, y, heading, points, count, beams, 3, empty_sonar());
        for (int iy = 20; iy < 80; ++iy) {
            for (int ix = 20; ix < 80; ++ix) {
                if (with_box.vision.at(ix, iy) != whole_window.vision.at(ix, iy) ||
                    with_box.floor.at(ix, iy) != whole_window.floor.at(ix, iy)) {
                    FAIL("the grids differ");
                }
            }
        }
    }
    CHECK(blue_cells > 300);  // (the frames hold blue cells to look for)
}

TEST(NavCameraFloor, CountsAsSeenBareExactlyTheCellsWhoseCentresLieHalfACellInsideTheView) {
    // At 200 poses round the grid's centre, every heading: the floor grid
    // counts a cell of the window when its centre lies half a cell inside
    // the view placed at the pose, and no other.
    support::Xorshift64 random{77};
    static HistogramGrid floor;
    for (int k = 0; k < 200; ++k) {
        const double x = 5.05 + 0.5 * (random.uniform() - 0.5), y = 5.05 + 0.5 * (random.uniform() - 0.5);
        const double heading = 6.283 * random.uniform();
        floor.clear();
        floor.recenter(5.05, 5.05);
        (void)nav_test::add_frame_counted(updater, g_vision, config, x, y, nullptr, 0);
        (void)updater.clear_floor(g_vision, floor, config, footprint, x, y, heading);
        app::nav::PlacedFootprint view;
        view.place(footprint, x, y, heading);
        const int half = config.window_cells / 2;
        const int cx = app::nav::cell_index(x), cy = app::nav::cell_index(y);
        for (int iy = cy - half; iy <= cy + half; ++iy) {
            for (int ix = cx - half; ix <= cx + half; ++ix) {
                const bool inside =
                    view.inside(app::nav::cell_centre_m(ix), app::nav::cell_centre_m(iy), 0.5 * app::nav::kCellSize_m);
                if ((floor.at(ix, iy) == 1) != inside) {
                    FAIL("a cell counted as seen bare is not inside the view, or one inside is not counted");
                }
            }
        }
    }
}

TEST(NavCameraFloor, CountsEveryCellOfTheWindowBlueWhenNoPointIsNeeded) {
    // min_points_exclusive -1: a cell with no point is blue too, so the
    // points' box does not bound the blue cells.
    config.min_points_exclusive = -1;
    const app::nav::FloorPoint one{5.05, 5.05};
    const int window = config.window_cells * config.window_cells;
    LONGS_EQUAL(window, nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, &one, 1));
}

TEST(NavCameraFloor, RaisesTheUnseenCellsBehindAShortBlueCellOnTheCamerasRay) {
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    CHECK_TRUE(doubt_behind(updater, empty_sonar(), 3.0, 0.0) > 0);
    LONGS_EQUAL(kDoubtLevel, g_vision.at(65, 50));  // 1.5 m ahead: out of view
    LONGS_EQUAL(kDoubtLevel, g_vision.at(66, 50));
    LONGS_EQUAL(0, g_vision.at(68, 50));  // 0.3 m behind the blue cell: beyond the depth
    LONGS_EQUAL(0, g_vision.at(64, 52));  // beside it: not this rule's
}

TEST(NavCameraFloor, RaisesTheUnseenCellsRoundAShortBlueCellBeyondTheViewsFarEdgeToo) {
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    (void)doubt_behind(updater, empty_sonar(), 3.0, 0.0, kRobotRadius_m, 0.3);
    LONGS_EQUAL(kDoubtLevel, g_vision.at(66, 51));  // 0.22 m off, 1.6 m ahead: beyond the view
    LONGS_EQUAL(kDoubtLevel, g_vision.at(67, 50));  // 0.3 m behind: the disc's, past the ray's depth
    LONGS_EQUAL(0, g_vision.at(64, 52));            // beside it, in view this frame: seen bare
    LONGS_EQUAL(0, g_vision.at(64, 54));            // 0.4 m off: beyond the disc
}

TEST(NavCameraFloor, TheDoubtBesideAnyBaseLeavesTheCellsBeyondTheViewsFarEdgeToTheCamera) {
    // What the rule above adds: beside any base, those cells wait for the
    // camera to come on and see them.
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    (void)updater.mark_doubt_beside_blue(g_vision, g_sonar, nullptr, config, footprint, 0.3, kDoubtLevel, 5.05, 5.05,
                                         0.0, kRobotRadius_m);
    LONGS_EQUAL(0, g_vision.at(66, 51));
}

TEST(NavCameraFloor, RaisesNothingRoundABlueCellTheBeamsEchoComesFrom) {
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    LONGS_EQUAL(0, doubt_behind(updater, empty_sonar(), 1.5, 0.0, kRobotRadius_m, 0.3));  // a tall base
    LONGS_EQUAL(0, g_vision.at(66, 51));
}

TEST(NavCameraFloor, RaisesNothingBehindABlueCellTheBeamsEchoComesFrom) {
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    LONGS_EQUAL(0, doubt_behind(updater, empty_sonar(), 1.5, 0.0));  // a tall base answers at 1.4 m
    LONGS_EQUAL(0, g_vision.at(65, 50));
}

TEST(NavCameraFloor, RaisesNothingBehindABlueCellOnlyTheEdgeOfABeamsConePassesOver) {
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    LONGS_EQUAL(0, doubt_behind(updater, empty_sonar(), 3.0, 5.0 * kPi / 180.0));  // 5 deg off its axis
    LONGS_EQUAL(0, g_vision.at(65, 50));
}

TEST(NavCameraFloor, RaisesNothingBehindABlueCellTheSonarGridEchoesFrom) {
    HistogramGrid& sonar = empty_sonar();
    sonar.set(65, 51, 1);  // next to the blue cell: a tall base the ring maps
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    LONGS_EQUAL(0, doubt_behind(updater, sonar, 3.0, 0.0));
}

TEST(NavCameraFloor, LeavesACellBehindABlueCellThatIsInViewThisFrameAsTheCameraSawIt) {
    static app::nav::FloorPoint blue[12];  // two blue cells on the ray, both in view: (60, 50) and (61, 50)
    for (int k = 0; k < 12; ++k) {
        blue[k] = app::nav::FloorPoint{k < 6 ? 6.05 : 6.15, 5.05};
    }
    (void)nav_test::add_frame_counted(updater, g_vision, config, 5.05, 5.05, blue, 12);
    (void)updater.clear_floor(g_vision, g_sonar, config, footprint, 5.05, 5.05, 0.0);
    (void)doubt_behind(updater, empty_sonar(), 3.0, 0.0);
    LONGS_EQUAL(1, g_vision.at(61, 50));  // one frame's blue, not raised to the doubt's level
}

TEST(NavCameraFloor, NeverRaisesACellBehindABlueCellWithinTheKeepClearRadius) {
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    (void)doubt_behind(updater, empty_sonar(), 3.0, 0.0, 1.55);
    LONGS_EQUAL(0, g_vision.at(65, 50));            // 1.5 m from the camera
    LONGS_EQUAL(kDoubtLevel, g_vision.at(66, 50));  // 1.6 m
}

namespace {
// The navigator's step with one frame: the blue cell (64, 50) of the tests
// above, a beam along +x passing over it, the doubt behind `depth_m` deep.
uint8_t navigator_doubt_behind(const app::nav::CameraFootprint& footprint, double depth_m, double round_m = 0.0,
                               int ix = 66, int iy = 50) {
    app::nav::NavigatorConfig config;
    config.camera_clears_floor = true;
    config.camera_footprint = footprint;
    config.camera_doubt_depth_m = depth_m;
    config.camera_doubt_short_m = round_m;
    g_navigator.configure(config);
    static app::nav::FloorPoint blue[6];
    for (auto& p : blue) {
        p = app::nav::FloorPoint{6.45, 5.05};
    }
    const app::nav::SonarSample beam{3.0, 5.05, 5.05, 0.0, true};
    const app::nav::NavInput input{{5.05, 5.05, 0.0}, {8.05, 5.05}, &beam, 1, blue, 6, true};
    (void)g_navigator.step(input);
    return g_navigator.vision_grid().at(ix, iy);
}
}  // namespace

TEST(NavCameraFloor, TheNavigatorRaisesTheDoubtBehindAShortBaseOnlyWithItsDepthSet) {
    LONGS_EQUAL(app::nav::PlannerConfig{}.vision_occupied, navigator_doubt_behind(footprint, kDepth_m));
    LONGS_EQUAL(0, navigator_doubt_behind(footprint, 0.0));
}

TEST(NavCameraFloor, TheNavigatorRaisesTheDoubtRoundAShortBaseOnlyWithItsRadiusSet) {
    LONGS_EQUAL(app::nav::PlannerConfig{}.vision_occupied, navigator_doubt_behind(footprint, 0.0, 0.3, 66, 51));
    LONGS_EQUAL(0, navigator_doubt_behind(footprint, 0.0, 0.0, 66, 51));
}

TEST(NavCameraFloor, DoesNotRaiseACellBehindABlueCellThatTheCameraHasSeenBare) {
    g_sonar.set(66, 50, 1);  // the floor grid: seen bare once
    see_blue_at(updater, config, footprint, 6.45, 5.05);
    (void)doubt_behind(updater, empty_sonar(), 3.0, 0.0);
    LONGS_EQUAL(kDoubtLevel, g_vision.at(65, 50));
    LONGS_EQUAL(0, g_vision.at(66, 50));
}

namespace {
// The planner and the layer, held for 3 cycles before the blockers count.
// A sonar wall 0.4 m ahead across the whole window (the body would have 7
// cm, under the 10 cm clearance), whose floor the camera saw bare in rows
// 45-55: only a relaxed plan, straight through it, reaches the goal.
app::nav::NavigatorConfig held_config() {
    app::nav::NavigatorConfig config = safety_config();
    config.use_planner = true;
    config.camera_clears_floor = true;
    config.held_cycles = 3;
    return config;
}
void wall_seen_bare_ahead() {
    app::nav::HistogramGrid& sonar = g_navigator.sonar_grid();
    app::nav::HistogramGrid& floor = g_navigator.floor_grid();
    sonar.recenter(5.05, 5.05);
    floor.recenter(5.05, 5.05);
    for (int iy = sonar.origin_iy(); iy < sonar.origin_iy() + 128; ++iy) {
        sonar.set(54, iy, 14);
    }
    for (int iy = 45; iy <= 55; ++iy) {
        floor.set(54, iy, 5);
    }
}
}  // namespace

TEST(NavSafetyLayer, RemembersTheSonarCellsThatHoldItStillFacingItsWay) {
    g_navigator.configure(held_config());
    wall_seen_bare_ahead();
    (void)step_at(0.0);
    const app::nav::NavOutput out = step_at(0.0);
    CHECK_TRUE(out.relaxed_plan);
    DOUBLES_EQUAL(0.0, out.v_mps, 1e-6);
    LONGS_EQUAL(0, g_navigator.held_cell_count());
    (void)step_at(0.0);
    CHECK_TRUE(g_navigator.held_cell_count() > 0);
}

TEST(NavSafetyLayer, NoLongerCrossesTheCellsThatHeldItOnARelaxedPlan) {
    g_navigator.configure(held_config());
    wall_seen_bare_ahead();
    for (int k = 0; k < 4; ++k) {
        (void)step_at(0.0);
    }
    LONGS_EQUAL(0, g_navigator.floor_grid().at(54, 50));  // no longer bare floor to the plan
    LONGS_EQUAL(5, g_navigator.floor_grid().at(54, 45));  // 0.5 m aside: did not hold it
}

TEST(NavSafetyLayer, ConfirmsTheWeakSonarCellsThatHeldItSoTheLookRuleLeavesThem) {
    app::nav::NavigatorConfig config = held_config();
    config.planner.relaxed_unseen_below = 8;
    g_navigator.configure(config);
    wall_seen_bare_ahead();
    g_navigator.sonar_grid().set(54, 50, 5);  // straight ahead: one near echo, less a beam's clearing
    for (int k = 0; k < 4; ++k) {
        (void)step_at(0.0);
    }
    LONGS_EQUAL(0, g_navigator.floor_grid().at(54, 50));
    LONGS_EQUAL(8, g_navigator.sonar_grid().at(54, 50));   // held it: now held as two near echoes
    LONGS_EQUAL(14, g_navigator.sonar_grid().at(54, 45));  // 0.5 m aside: as it was
}

namespace {
// A sonar echo under the body's edge (0.14 m from the centre), a camera cell
// under it (0.1 m) and a sonar echo just beyond the cleared disc (0.2 m).
void map_cells_under_and_beside_the_body(double clear_under_body_m) {
    app::nav::NavigatorConfig config = safety_config();
    config.clear_under_body_m = clear_under_body_m;
    g_navigator.configure(config);
    g_navigator.sonar_grid().recenter(5.05, 5.05);
    g_navigator.vision_grid().recenter(5.05, 5.05);
    g_navigator.sonar_grid().set(51, 51, 15);
    g_navigator.vision_grid().set(49, 50, 10);
    g_navigator.sonar_grid().set(52, 50, 15);
    (void)step_at(0.0);
}
}  // namespace

TEST(NavSafetyLayer, EmptiesTheCellsUnderTheRobotsBody) {
    map_cells_under_and_beside_the_body(0.18);
    LONGS_EQUAL(0, g_navigator.sonar_grid().at(51, 51));
    LONGS_EQUAL(0, g_navigator.vision_grid().at(49, 50));
}

TEST(NavSafetyLayer, KeepsTheCellsBeyondTheDiscUnderTheBody) {
    map_cells_under_and_beside_the_body(0.18);
    LONGS_EQUAL(15, g_navigator.sonar_grid().at(52, 50));
}

TEST(NavSafetyLayer, KeepsTheCellsUnderTheBodyWithTheBodyRuleOff) {
    map_cells_under_and_beside_the_body(0.0);
    LONGS_EQUAL(15, g_navigator.sonar_grid().at(51, 51));
    LONGS_EQUAL(10, g_navigator.vision_grid().at(49, 50));
}

namespace {
// The planner and the layer at 1 m/s, a sonar wall 2 m ahead across the
// window whose floor the camera saw bare in rows 45-55: only a relaxed plan
// reaches the goal, and nothing is near enough to slow the robot.
app::nav::NavOutput step_towards_a_wall_seen_bare_far_ahead(double relaxed_plan_mps) {
    app::nav::NavigatorConfig config = held_config();
    config.law.cruise_speed_mps = 1.0;
    config.relaxed_plan_mps = relaxed_plan_mps;
    g_navigator.configure(config);
    app::nav::HistogramGrid& sonar = g_navigator.sonar_grid();
    app::nav::HistogramGrid& floor = g_navigator.floor_grid();
    sonar.recenter(5.05, 5.05);
    floor.recenter(5.05, 5.05);
    for (int iy = sonar.origin_iy(); iy < sonar.origin_iy() + 128; ++iy) {
        sonar.set(70, iy, 14);
    }
    for (int iy = 45; iy <= 55; ++iy) {
        floor.set(70, iy, 5);
    }
    return step_at(0.0);
}
}  // namespace

TEST(NavSafetyLayer, DrivesARelaxedPlanNoFasterThanItsCap) {
    const app::nav::NavOutput out = step_towards_a_wall_seen_bare_far_ahead(0.6);
    CHECK_TRUE(out.relaxed_plan);
    DOUBLES_EQUAL(0.6, out.v_mps, 1e-9);
}

TEST(NavSafetyLayer, DrivesARelaxedPlanAtTheOpenFloorsSpeedWithoutTheCap) {
    const app::nav::NavOutput out = step_towards_a_wall_seen_bare_far_ahead(0.0);
    CHECK_TRUE(out.relaxed_plan);
    CHECK_TRUE_TEXT(out.v_mps > 0.9, std::to_string(out.v_mps).c_str());
}

TEST(NavSafetyLayer, RemembersNothingWhileTurningOnTheSpot) {
    g_navigator.configure(held_config());
    wall_seen_bare_ahead();
    for (int ix = 45; ix <= 55; ++ix) {
        g_navigator.sonar_grid().set(ix, 54, 14);  // 0.4 m ahead of the robot facing 90 deg: would hold it
    }
    for (int k = 0; k < 6; ++k) {
        (void)step_at(90.0);  // the way lies 90 deg to the right: turning, not held
    }
    LONGS_EQUAL(0, g_navigator.held_cell_count());
}

TEST(NavSafetyLayer, SaysStuckWhenNoPlanReachesTheGoalForLong) {
    app::nav::NavigatorConfig config = safety_config();
    config.use_planner = true;
    config.stuck_after_cycles = 3;
    g_navigator.configure(config);
    // A closed ring of camera cells around the goal: no plan, even relaxed.
    for (int ix = 75; ix <= 86; ++ix) {
        for (int iy = 45; iy <= 56; ++iy) {
            if (ix == 75 || ix == 86 || iy == 45 || iy == 56) {
                g_navigator.vision_grid().recenter(5.05, 5.05);
                g_navigator.vision_grid().set(ix, iy, 10);
            }
        }
    }
    CHECK_FALSE(step_at(0.0).stuck);
    CHECK_FALSE(step_at(0.0).stuck);
    const app::nav::NavOutput out = step_at(0.0);
    CHECK_TRUE(out.stuck);
    CHECK_TRUE(out.stuck_rule == app::nav::StuckRule::no_path);
    DOUBLES_EQUAL(0.0, out.v_mps, 1e-12);
}

TEST(NavSafetyLayer, SaysStuckByNoProgressWhenTheGoalComesNoNearerForLong) {
    app::nav::NavigatorConfig config = safety_config();
    config.use_planner = true;
    config.no_progress_cycles = 3;
    g_navigator.configure(config);
    // An empty grid: every plan reaches the goal, but the robot (held at
    // one pose by the test) comes no nearer: the first cycle sets the best
    // distance, the next three make no progress.
    for (int k = 0; k < 3; ++k) {
        const app::nav::NavOutput out = step_at(0.0);
        CHECK_TRUE(out.planned);
        CHECK_FALSE(out.stuck);
        CHECK_TRUE(out.stuck_rule == app::nav::StuckRule::none);
    }
    const app::nav::NavOutput out = step_at(0.0);
    CHECK_TRUE(out.stuck);
    CHECK_TRUE(out.stuck_rule == app::nav::StuckRule::no_progress);
    DOUBLES_EQUAL(0.0, out.v_mps, 1e-12);
}

TEST(NavSafetyLayer, CreepsPastACellBetweenTheSqueezeAndTheSafetyRadius) {
    app::nav::NavigatorConfig config = safety_config();
    config.law.cruise_speed_mps = 1.0;
    g_navigator.configure(config);
    // The robot at (5.05, 5.04); a cell centred 0.2 m ahead and 0.31 m to
    // the left: inside the safety radius (0.33) of the line ahead, outside
    // the squeeze radius (0.30). The safety radius alone would stop it.
    g_navigator.vision_grid().recenter(5.05, 5.04);
    g_navigator.vision_grid().set(52, 53, 10);  // centre (5.25, 5.35)
    const app::nav::NavInput input{{5.05, 5.04, 0.0}, {8.05, 5.04}, nullptr, 0, nullptr, 0, false};
    const app::nav::NavOutput out = g_navigator.step(input);
    DOUBLES_EQUAL(config.squeeze_speed_mps, out.v_mps, 1e-9);
}

// ---- The cost map's transform and the connectivity check against references ----

namespace {

using TestRng = support::Xorshift64;

// Clumps of sonar and camera cells (some of both, some sonar below the
// relaxed plan's solid certainty) over a window centred on (x, y).
void random_clutter(TestRng& rng, double x_m, double y_m, int clumps, HistogramGrid* floor) {
    g_sonar.clear();
    g_vision.clear();
    centre_on(x_m, y_m);
    if (floor != nullptr) {
        floor->clear();
        floor->recenter(x_m, y_m);
    }
    const int x0 = g_sonar.origin_ix(), y0 = g_sonar.origin_iy();
    for (int k = 0; k < clumps; ++k) {
        const int cx = x0 + rng.below(128), cy = y0 + rng.below(128);
        const int w = 1 + rng.below(4), h = 1 + rng.below(4);
        const int kind = rng.below(4);
        for (int iy = cy; iy < cy + h; ++iy) {
            for (int ix = cx; ix < cx + w; ++ix) {
                if (kind != 1) g_sonar.set(ix, iy, static_cast<uint8_t>(kind == 3 ? 10 : 15));
                if (kind >= 1) g_vision.set(ix, iy, 3);
                if (floor != nullptr && rng.below(2) == 0) floor->set(ix, iy, 3);
            }
        }
    }
}

// The band's cost at a distance (planner.hpp), written out again here.
int reference_band_cost(double d_m, double lethal_m, double band_m, int cost_per_cell) {
    if (d_m < lethal_m) return 255;
    if (d_m >= band_m) return 0;
    return static_cast<int>(std::lround((band_m - d_m) / (band_m - lethal_m) * cost_per_cell));
}

// A cell's cost from scratch: every obstacle cell of the window within the
// widest band's reach (1 m here) tried, the largest stamp taken (no
// remembered path, so no off-path cost).
int reference_cell_cost(const PlannerConfig& c, int ix, int iy, bool relaxed) {
    int cost = 0;
    const int x0 = g_sonar.origin_ix(), y0 = g_sonar.origin_iy();
    for (int oy = std::max(y0, iy - 10); oy <= std::min(y0 + 127, iy + 10); ++oy) {
        for (int ox = std::max(x0, ix - 10); ox <= std::min(x0 + 127, ix + 10); ++ox) {
            const uint8_t s = g_sonar.at(ox, oy), v = g_vision.at(ox, oy);
            const bool by_sonar = s >= c.sonar_occupied, by_camera = v >= c.vision_occupied;
            if (!by_sonar && !by_camera) continue;
            const double d_m = kCellSize_m * std::sqrt(static_cast<double>((ox - ix) * (ox - ix) + (oy - iy) * (oy - iy)));
            const bool camera_only = by_camera && s == 0;
            const double extra_m = camera_only ? c.camera_only_extra_m : 0.0;
            int stamp = reference_band_cost(d_m, c.lethal_radius_m + extra_m, c.clearance_band_m + extra_m,
                                            c.clearance_cost_per_cell);
            const bool crossable = relaxed && !by_camera && s < c.relaxed_sonar_solid;
            if (crossable && stamp == 255) stamp = c.relaxed_sonar_cost;
            cost = stamp > cost ? stamp : cost;
        }
    }
    return cost;
}

}  // namespace

namespace {

// The cost map's cells on random grids against reference_cell_cost(), with
// the planner's AVX2 instructions or the baseline's.
void check_cost_map_from_scratch(bool avx2) {
    CHECK_EQUAL(avx2 && hal::cpu_has_avx2(), g_planner.use_avx2(avx2));
    TestRng rng{0x9E3779B97F4A7C15ull};
    for (int trial = 0; trial < 6; ++trial) {
        PlannerConfig config;
        config.camera_only_extra_m = trial % 2 == 0 ? 0.0 : 0.15;  // a wider band for the camera's cells
        g_planner.configure(config);
        random_clutter(rng, 5.05, 5.05, 40 + 30 * trial, nullptr);
        const bool relaxed = trial >= 3;
        (void)g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 7.05, relaxed, nullptr, true);
        const int goal_ix = 80, goal_iy = 70;  // its cell costs 0 whatever is near
        for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; iy += 3) {
            for (int ix = g_sonar.origin_ix(); ix < g_sonar.origin_ix() + 128; ix += 3) {
                if (ix == goal_ix && iy == goal_iy) continue;
                LONGS_EQUAL(reference_cell_cost(config, ix, iy, relaxed), g_planner.cell_cost(ix, iy));
            }
        }
    }
}

}  // namespace

TEST(NavPlanner, ItsCostMapEqualsOneComputedFromScratchOnRandomGrids) {
    check_cost_map_from_scratch(true);  // AVX2 where the CPU has it
}

TEST(NavPlanner, ItsCostMapEqualsOneComputedFromScratchOnRandomGridsWithTheBaselinesInstructions) {
    check_cost_map_from_scratch(false);  // what a CPU without AVX2 runs
}

namespace {

Planner g_every_search;  // the same plans as g_planner's, every search run

// The two planners' plans agree: the outcome, the settled count, every
// window cell's cost to the goal, and the waypoint.
void check_same_plan(Planner::Outcome a, Planner::Outcome b, double robot_x_m, double robot_y_m) {
    CHECK_EQUAL(b.planned, a.planned);
    CHECK_EQUAL(b.relaxed, a.relaxed);
    LONGS_EQUAL(g_every_search.settled_cells(), g_planner.settled_cells());
    long differing = 0;
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        for (int ix = g_sonar.origin_ix(); ix < g_sonar.origin_ix() + 128; ++ix) {
            differing += g_every_search.cost_to_goal(ix, iy) != g_planner.cost_to_goal(ix, iy) ? 1 : 0;
        }
    }
    LONGS_EQUAL(0, differing);
    double ax = 0.0, ay = 0.0, bx = 0.0, by = 0.0;
    CHECK_EQUAL(g_every_search.waypoint(robot_x_m, robot_y_m, &bx, &by), g_planner.waypoint(robot_x_m, robot_y_m, &ax, &ay));
    DOUBLES_EQUAL(bx, ax, 0.0);
    DOUBLES_EQUAL(by, ay, 0.0);
}

}  // namespace

TEST(NavPlanner, LeavesWhatARunSearchWouldWhereItSkipsARepeatOnRandomGrids) {
    // Each robot cell asked for three times (the hysteresis settles by the
    // third), on clutter from open to closed: through all three tries
    // (strict, whole window, relaxed), and as whole-window plans, whose
    // region stays the window while the robot moves (only the search's
    // stop cell changes) and whose connectivity check runs before each
    // search (its settled count, not the search's, until a skip restores it).
    g_every_search.skip_repeated_searches(false);
    TestRng rng{0x5DEECE66Dull};
    uint32_t repeated = 0;
    for (int trial = 0; trial < 8; ++trial) {
        g_planner.configure(PlannerConfig{});
        g_every_search.configure(PlannerConfig{});
        random_clutter(rng, 5.05, 5.05, 40 + 45 * trial, nullptr);
        bool last_failed = true;
        for (int step = 0; step < 24; ++step) {
            const double x_m = 5.05 + 0.1 * (step % 12 / 3), y_m = 5.05;
            Planner::Outcome a{false, false}, b{false, false};
            if (step < 12) {
                a = g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, x_m, y_m, 8.05, 7.05, nullptr,
                                                  last_failed);
                b = g_every_search.plan_with_fallbacks(g_sonar, true, g_vision, true, x_m, y_m, 8.05, 7.05, nullptr,
                                                       last_failed);
                last_failed = !a.planned || a.relaxed;
            } else {
                const bool relaxed = trial % 2 == 1;
                a.planned = g_planner.plan(g_sonar, true, g_vision, true, x_m, y_m, 8.05, 7.05, relaxed, nullptr, true);
                b.planned =
                    g_every_search.plan(g_sonar, true, g_vision, true, x_m, y_m, 8.05, 7.05, relaxed, nullptr, true);
            }
            check_same_plan(a, b, x_m, y_m);
        }
        repeated += g_planner.searches_repeated();
    }
    CHECK(repeated > 20);  // the skips were taken
    LONGS_EQUAL(0, g_every_search.searches_repeated());
}

TEST(NavPlanner, ItsCostMapEqualsOneComputedFromScratchInEveryCellOfARegionUpToItsEdges) {
    // Every cell, the region's first and last columns and rows among them
    // (the band's lookups run over the region's columns only).
    TestRng rng{0xC0FFEEull};
    for (int trial = 0; trial < 4; ++trial) {
        PlannerConfig config;
        config.camera_only_extra_m = trial % 2 == 0 ? 0.0 : 0.15;
        g_planner.configure(config);
        random_clutter(rng, 5.05, 5.05, 150, nullptr);
        const bool relaxed = trial >= 2;
        (void)g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 6.05, 5.55, relaxed, nullptr);
        // The region: 3 m round the robot's and the goal's cells (50, 50)
        // and (60, 55), 1.5 m for a relaxed plan; the goal's cell costs 0
        // whatever is near.
        const int margin = relaxed ? 15 : 30;
        for (int iy = 50 - margin; iy <= 55 + margin; ++iy) {
            for (int ix = 50 - margin; ix <= 60 + margin; ++ix) {
                if (ix == 60 && iy == 55) continue;
                LONGS_EQUAL(reference_cell_cost(config, ix, iy, relaxed), g_planner.cell_cost(ix, iy));
            }
        }
    }
}

TEST(NavPlanner, ItsCostMapInARegionEqualsTheWholeWindowsThere) {
    // The region's transform scans the band's reach beyond the region, so
    // its cells cost what the whole window's do.
    TestRng rng{12345};
    static Planner whole;
    for (int trial = 0; trial < 4; ++trial) {
        g_planner.configure(PlannerConfig{});
        whole.configure(PlannerConfig{});
        random_clutter(rng, 5.05, 5.05, 150, nullptr);
        (void)g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 6.05, 5.55);
        (void)whole.plan(g_sonar, true, g_vision, true, 5.05, 5.05, 6.05, 5.55, false, nullptr, true);
        // The region: 3 m round the robot's and the goal's cells.
        for (int iy = 50 - 30; iy <= 55 + 30; ++iy) {
            for (int ix = 50 - 30; ix <= 60 + 30; ++ix) {
                LONGS_EQUAL(whole.cell_cost(ix, iy), g_planner.cell_cost(ix, iy));
            }
        }
    }
}

TEST(NavPlanner, AWholeWindowPlanAnswersAsItsSearchAloneWouldOnRandomGrids) {
    // The whole-window plan asks first whether the robot's cell can be
    // reached at all; a region as large as the window does not ask, it
    // searches. Both must agree on every grid, and on the waypoint.
    TestRng rng{777};
    static Planner searching;
    PlannerConfig everything;
    everything.region_margin_m = 12.8;
    everything.relaxed_region_margin_m = 12.8;
    static HistogramGrid floor;
    int found = 0, not_found = 0;
    for (int trial = 0; trial < 60; ++trial) {
        g_planner.configure(PlannerConfig{});
        searching.configure(everything);
        random_clutter(rng, 5.05, 5.05, 60 + 8 * trial, trial % 3 == 0 ? &floor : nullptr);
        const double goal_x = 0.55 + 0.1 * rng.below(100), goal_y = 0.55 + 0.1 * rng.below(100);
        const bool relaxed = trial % 2 == 1;
        const HistogramGrid* floor_seen = trial % 3 == 0 ? &floor : nullptr;
        const bool a = g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y, relaxed, floor_seen, true);
        const bool b = searching.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y, relaxed, floor_seen);
        CHECK_EQUAL(b, a);
        if (a) {
            ++found;
            double ax = 0.0, ay = 0.0, bx = 0.0, by = 0.0;
            CHECK_TRUE(g_planner.waypoint(5.05, 5.05, &ax, &ay));
            CHECK_TRUE(searching.waypoint(5.05, 5.05, &bx, &by));
            DOUBLES_EQUAL(bx, ax, 0.0);
            DOUBLES_EQUAL(by, ay, 0.0);
        } else {
            ++not_found;
        }
    }
    // The grids are both: ways found and none.
    CHECK_TRUE(found >= 10);
    CHECK_TRUE(not_found >= 10);
}

TEST(NavPlanner, ItsThreeTriesInOneCallPlanAsTheThreeCallsWouldOnRandomGrids) {
    // The region, the whole window, the relaxed plan in its region: plan_with_fallbacks
    // against the same three plan() calls on a second planner, after a plan
    // that found a way and after one that found none, with and without the
    // floor grid; the same answer, the same relaxed flag, the same waypoint.
    TestRng rng{4242};
    static Planner three_calls;
    static HistogramGrid floor;
    int outcomes[3] = {0, 0, 0};  // none, planned, relaxed
    for (int trial = 0; trial < 60; ++trial) {
        // Every fourth trial with the look rule too (the sonar cells of 10
        // the camera has not looked at are crossable then).
        PlannerConfig config;
        config.relaxed_unseen_below = trial % 4 == 0 ? 12 : 0;
        g_planner.configure(config);
        three_calls.configure(config);
        const bool with_floor = trial % 2 == 0;
        random_clutter(rng, 5.05, 5.05, trial % 3 == 1 ? 40 : 60 + 8 * trial, with_floor ? &floor : nullptr);
        const HistogramGrid* floor_seen = with_floor ? &floor : nullptr;
        double goal_x = 0.55 + 0.1 * rng.below(100), goal_y = 0.55 + 0.1 * rng.below(100);
        if (trial % 3 == 1) {
            // A wall of sonar cells seen a few times only, between the robot and a goal beyond it:
            // only a relaxed plan crosses it (where the floor grid says so, when there is one).
            goal_x = 7.55 + 0.1 * rng.below(40);
            for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
                g_sonar.set(65, iy, 10);
                if (with_floor && iy % 4 != 0) floor.set(65, iy, 3);
            }
        }
        const bool last_failed = trial % 3 != 0;
        const Planner::Outcome one = g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x,
                                                                   goal_y, floor_seen, last_failed);
        bool relaxed = false;
        bool planned = three_calls.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y) ||
                       three_calls.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y, false, nullptr, true);
        if (!planned) {
            relaxed = three_calls.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y, true, floor_seen);
            planned = relaxed;
        }
        CHECK_EQUAL(planned, one.planned);
        CHECK_EQUAL(relaxed, one.relaxed);
        ++outcomes[!planned ? 0 : relaxed ? 2 : 1];
        double ax = 0.0, ay = 0.0, bx = 0.0, by = 0.0;
        CHECK_EQUAL(three_calls.waypoint(5.05, 5.05, &bx, &by), g_planner.waypoint(5.05, 5.05, &ax, &ay));
        DOUBLES_EQUAL(bx, ax, 0.0);
        DOUBLES_EQUAL(by, ay, 0.0);
        // Every cell's cost to the goal too (after a failed plan the two strict
        // tries share the whole window's cost map).
        for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
            for (int ix = g_sonar.origin_ix(); ix < g_sonar.origin_ix() + 128; ++ix) {
                if (three_calls.cost_to_goal(ix, iy) != g_planner.cost_to_goal(ix, iy)) {
                    FAIL("a cell's cost to the goal differs from the three calls'");
                }
            }
        }
    }
    CHECK_TRUE(outcomes[0] >= 5);
    CHECK_TRUE(outcomes[1] >= 5);
    CHECK_TRUE(outcomes[2] >= 5);
}

namespace {

// The steps a search may take from a window cell inside the box x0..x1,
// y0..y1, in the planner's order (east, west, north, south, then the
// diagonals): onto a passable cell, and a diagonal only where neither cell
// beside it is impassable; visit(next, the step's cost: 10 or 14 plus the
// cell entered).
template <typename Visit>
void for_each_step(const Planner& planner, int current, int x0, int y0, int x1, int y1, Visit visit) {
    static const int steps[8][3] = {{1, 0, 10}, {-1, 0, 10}, {0, 1, 10},  {0, -1, 10},
                                    {1, 1, 14}, {1, -1, 14}, {-1, 1, 14}, {-1, -1, 14}};
    const int ox = g_sonar.origin_ix(), oy = g_sonar.origin_iy();
    auto impassable = [&](int local) { return planner.cell_cost(ox + local % 128, oy + local / 128) == 255; };
    const int cx = current % 128, cy = current / 128;
    for (const auto& st : steps) {
        const int nx = cx + st[0], ny = cy + st[1];
        if (nx < x0 || nx > x1 || ny < y0 || ny > y1) continue;
        const int next = ny * 128 + nx;
        if (impassable(next)) continue;
        if (st[0] != 0 && st[1] != 0 && (impassable(cy * 128 + nx) || impassable(ny * 128 + cx))) continue;
        visit(next, static_cast<uint32_t>(st[2]) + planner.cell_cost(ox + nx, oy + ny));
    }
}

// The planner's A* written plainly (a whole-window reset per search, an
// ordered set for the queue), on the cost map the planner left behind
// (cell_cost(), inside the region), from the goal's cell until the robot's
// is settled; every cell's cost to the goal, world cells of the window. The
// order of cells is the planner's: the lowest priority first, and among
// equal ones the one put in first, a cell whose cost falls being put in anew.
struct ReferenceSearch {
    uint32_t cost[128 * 128];
    uint64_t put_at[128 * 128];  // when each waiting cell was put in
    int settled = 0;             // the cells taken out, the robot's included

    void run(const Planner& planner, int x0, int y0, int x1, int y1, int goal, int stop) {
        for (uint32_t& c : cost) c = kUnreached;
        settled = 0;
        auto priority = [&](int cell) {
            const int dx = std::abs(cell % 128 - stop % 128), dy = std::abs(cell / 128 - stop / 128);
            return cost[cell] + 10u * static_cast<uint32_t>(std::max(dx, dy)) + 4u * static_cast<uint32_t>(std::min(dx, dy));
        };
        std::set<std::tuple<uint32_t, uint64_t, int>> waiting;  // local: freed before the test's leak check
        uint64_t puts = 0;
        auto put = [&](int cell) {
            put_at[cell] = puts++;
            waiting.insert({priority(cell), put_at[cell], cell});
        };
        cost[goal] = 0;
        put(goal);
        while (!waiting.empty()) {
            const int current = std::get<2>(*waiting.begin());
            waiting.erase(waiting.begin());
            ++settled;
            if (current == stop) break;
            for_each_step(planner, current, x0, y0, x1, y1, [&](int next, uint32_t step) {
                const uint32_t candidate = cost[current] + step;
                if (candidate >= cost[next]) return;
                if (cost[next] != kUnreached) {
                    // (a settled cell is never bettered: the heuristic is consistent)
                    CHECK_EQUAL(1u, waiting.erase({priority(next), put_at[next], next}));
                }
                cost[next] = candidate;
                put(next);
            });
        }
    }
};

// The cheapest way's cost from the goal's cell to every cell of a box
// (Dijkstra's, no heuristic, run to the end), on the planner's last cost
// map: what the search's settled cells must cost, whatever its order of
// equal priorities.
void cheapest_costs(const Planner& planner, int x0, int y0, int x1, int y1, int goal, uint32_t* cost) {
    for (int i = 0; i < 128 * 128; ++i) cost[i] = kUnreached;
    std::set<std::pair<uint32_t, int>> open;  // local: freed before the test's leak check
    cost[goal] = 0;
    open.insert({0u, goal});
    while (!open.empty()) {
        const int current = open.begin()->second;
        open.erase(open.begin());
        for_each_step(planner, current, x0, y0, x1, y1, [&](int next, uint32_t step) {
            const uint32_t candidate = cost[current] + step;
            if (candidate >= cost[next]) return;
            open.erase({cost[next], next});
            cost[next] = candidate;
            open.insert({candidate, next});
        });
    }
}

}  // namespace

TEST(NavPlanner, ItsSearchLeavesEveryCellTheCostAPlainlyWrittenSearchGivesOnRandomGrids) {
    // One planner through a run of plans (regions of several sizes, whole
    // windows that ask first whether a way exists, ways found and none,
    // relaxed plans whose crossable cells cost 200), so that each search
    // starts from what the last left: the fast path inside the region, the
    // reset of only the last region, and the flood's borrowed queues must
    // leave every cell's cost as the reference's, the frontier's tentative
    // costs included (the queue's order of equal keys decides them, and the
    // waypoint's descent reads them).
    TestRng rng{31337};
    static ReferenceSearch reference;
    static HistogramGrid floor;
    PlannerConfig config;
    g_planner.configure(config);
    int searched = 0, found = 0, relaxed_found = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const bool relaxed = trial % 3 == 1;  // over the floor seen bare: crossable sonar cells
        random_clutter(rng, 5.05, 5.05, 40 + 4 * trial, relaxed ? &floor : nullptr);
        const int ox = g_sonar.origin_ix(), oy = g_sonar.origin_iy();
        const int gx = 3 + rng.below(122), gy = 3 + rng.below(122);  // the goal's window cell
        const double goal_x = kCellSize_m * (ox + gx + 0.5), goal_y = kCellSize_m * (oy + gy + 0.5);
        const bool whole = trial % 3 != 0;
        const bool planned = g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y, relaxed,
                                            relaxed ? &floor : nullptr, whole);
        const int rx = 50 - ox, ry = 50 - oy;  // the robot's window cell
        if (g_planner.cell_cost(ox + rx, oy + ry) == 255 || (whole && !planned)) {
            continue;  // the search started elsewhere, or did not run
        }
        relaxed_found += relaxed && planned ? 1 : 0;
        const int margin = whole ? 128 : 30;
        const int x0 = std::max(0, std::min(rx, gx) - margin), x1 = std::min(127, std::max(rx, gx) + margin);
        const int y0 = std::max(0, std::min(ry, gy) - margin), y1 = std::min(127, std::max(ry, gy) + margin);
        reference.run(g_planner, x0, y0, x1, y1, gy * 128 + gx, ry * 128 + rx);
        ++searched;
        found += planned ? 1 : 0;
        for (int ly = 0; ly < 128; ++ly) {
            for (int lx = 0; lx < 128; ++lx) {
                if (reference.cost[ly * 128 + lx] != g_planner.cost_to_goal(ox + lx, oy + ly)) {
                    FAIL("a cell's cost to the goal differs from the reference search's");
                }
            }
        }
        // ... having taken out as many cells (a cell taken twice, or one
        // left out, changes the count).
        LONGS_EQUAL(reference.settled, g_planner.settled_cells());
    }
    CHECK_TRUE(searched >= 20);
    CHECK_TRUE(found >= 15);
    CHECK_TRUE(relaxed_found >= 5);
    CHECK_TRUE(searched - found >= 3);
}

TEST(NavPlanner, APlanCostsTheCheapestWaysCostAndNoCellLessThanItsOwnOnRandomGrids) {
    // Whatever the queue's order of equal priorities: the robot's cell
    // settles at the cheapest way's cost, and no cell's cost to the goal is
    // below its cheapest way's (a frontier's tentative cost is above it or
    // equal). Relaxed plans among them (crossable cells at 200).
    TestRng rng{4242};
    static HistogramGrid floor;
    static uint32_t cheapest[128 * 128];
    PlannerConfig config;
    g_planner.configure(config);
    int planned_count = 0, relaxed_count = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const bool relaxed = trial % 2 == 1;
        random_clutter(rng, 5.05, 5.05, 30 + 5 * trial, relaxed ? &floor : nullptr);
        const int ox = g_sonar.origin_ix(), oy = g_sonar.origin_iy();
        const int gx = 3 + rng.below(122), gy = 3 + rng.below(122);
        const double goal_x = kCellSize_m * (ox + gx + 0.5), goal_y = kCellSize_m * (oy + gy + 0.5);
        const bool planned = g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y, relaxed,
                                            relaxed ? &floor : nullptr, true);
        const int rx = 50 - ox, ry = 50 - oy;
        if (!planned || g_planner.cell_cost(ox + rx, oy + ry) == 255 || g_planner.cell_cost(ox + gx, oy + gy) == 255) {
            continue;  // no way, or the search started from a nearby cell
        }
        ++planned_count;
        relaxed_count += relaxed ? 1 : 0;
        cheapest_costs(g_planner, 0, 0, 127, 127, gy * 128 + gx, cheapest);
        CHECK_EQUAL(cheapest[ry * 128 + rx], g_planner.cost_to_goal(ox + rx, oy + ry));
        for (int ly = 0; ly < 128; ++ly) {
            for (int lx = 0; lx < 128; ++lx) {
                if (g_planner.cost_to_goal(ox + lx, oy + ly) < cheapest[ly * 128 + lx]) {
                    FAIL("a cell costs less than its cheapest way");
                }
            }
        }
    }
    CHECK_TRUE(planned_count >= 12);
    CHECK_TRUE(relaxed_count >= 5);
}

TEST(NavPlanner, ItsSearchInRegionsOneToFourCellsAcrossLeavesEveryCellTheReferencesCost) {
    // With no margin the region is the box round the robot and the goal:
    // one to four cells across, so that a cell is inside the region's
    // border (all eight neighbours in it) only where the box is three cells
    // or more across, and at the border the search must not step out of it.
    // A wall across some of the boxes makes a way round (or none) inside them.
    static ReferenceSearch reference;
    PlannerConfig config;
    config.region_margin_m = 0.0;
    int searched = 0, cells_reached = 0;
    for (int wall = 0; wall < 2; ++wall) {
        for (int across_x = 0; across_x <= 3; ++across_x) {
            for (int across_y = 0; across_y <= 3; ++across_y) {
                g_sonar.clear();
                g_vision.clear();
                g_planner.configure(config);
                centre_on(5.05, 5.05);
                const int ox = g_sonar.origin_ix(), oy = g_sonar.origin_iy();
                const int rx = 50 - ox, ry = 50 - oy;  // the robot's window cell
                const int gx = rx + across_x, gy = ry + across_y + (wall == 1 ? 8 : 0);
                if (wall == 1) {
                    // 5 cells over the robot's row: its stamp leaves the rows
                    // next to the robot's and the goal's passable.
                    g_sonar.set(ox + rx + 1, oy + ry + 4, 15);
                }
                const double goal_x = kCellSize_m * (ox + gx + 0.5), goal_y = kCellSize_m * (oy + gy + 0.5);
                g_planner.plan(g_sonar, true, g_vision, true, 5.05, 5.05, goal_x, goal_y);
                if (g_planner.cell_cost(ox + rx, oy + ry) == 255) {
                    continue;  // the search started elsewhere
                }
                reference.run(g_planner, std::min(rx, gx), std::min(ry, gy), std::max(rx, gx), std::max(ry, gy),
                              gy * 128 + gx, ry * 128 + rx);
                ++searched;
                for (int ly = 0; ly < 128; ++ly) {
                    for (int lx = 0; lx < 128; ++lx) {
                        if (reference.cost[ly * 128 + lx] != g_planner.cost_to_goal(ox + lx, oy + ly)) {
                            FAIL("a cell's cost to the goal differs from the reference search's");
                        }
                        cells_reached += reference.cost[ly * 128 + lx] != kUnreached ? 1 : 0;
                    }
                }
            }
        }
    }
    CHECK_TRUE(searched >= 24);
    CHECK_TRUE(cells_reached >= 100);
}

TEST(NavPlanner, ItsCostMapInARegionEqualsOneFromScratchWhereverTheWindowLiesOnSparseAndDenseGrids) {
    // Windows at any offset in the grids' storage (the scan reads each
    // storage row whole and turns it), regions of any size and place, grids
    // with rows far from every obstacle (whose transform is skipped) and
    // grids full of them.
    TestRng rng{2718};
    int cells_checked = 0;
    for (int trial = 0; trial < 24; ++trial) {
        g_planner.configure(PlannerConfig{});
        const double x_m = -20.0 + 0.1 * rng.below(400), y_m = -20.0 + 0.1 * rng.below(400);
        random_clutter(rng, x_m, y_m, trial % 2 == 0 ? 6 : 200, nullptr);
        const int ox = g_sonar.origin_ix(), oy = g_sonar.origin_iy();
        const int gx = 3 + rng.below(122), gy = 3 + rng.below(122);
        (void)g_planner.plan(g_sonar, true, g_vision, true, x_m, y_m, kCellSize_m * (ox + gx + 0.5),
                             kCellSize_m * (oy + gy + 0.5));
        const int rx = app::nav::cell_index(x_m) - ox, ry = app::nav::cell_index(y_m) - oy;
        const int x0 = std::max(0, std::min(rx, gx) - 30), x1 = std::min(127, std::max(rx, gx) + 30);
        const int y0 = std::max(0, std::min(ry, gy) - 30), y1 = std::min(127, std::max(ry, gy) + 30);
        for (int ly = y0; ly <= y1; ly += 2) {
            for (int lx = x0; lx <= x1; lx += 2) {
                if (lx == gx && ly == gy) continue;  // the goal's cell costs 0 whatever is near
                LONGS_EQUAL(reference_cell_cost(PlannerConfig{}, ox + lx, oy + ly, false),
                            g_planner.cell_cost(ox + lx, oy + ly));
                ++cells_checked;
            }
        }
    }
    CHECK_TRUE(cells_checked > 20000);
}

TEST(NavPlanner, ItsConnectivityCheckAnswersAsTheSearchInSerpentinesOfAnyLength) {
    // Walls across a half of the window (a wall between the halves), each
    // open at the other end from the last, 8 cells apart (a lane of one passable cell between two walls'
    // lethal radii): the way winds up and down through every gap, a sweep of
    // the row masks per lane. With both halves (a wall between them, open at
    // the right) the way has 29 lanes, more than kMaxConnectSweeps: the
    // floods answer. The whole-window plan asks first whether a way exists;
    // a region as large as the window searches. Then one wall has no gap:
    // no way, which both must say too.
    static Planner searching;
    PlannerConfig everything;
    everything.region_margin_m = 12.8;
    int ways = 0, none = 0;
    for (int lanes = 1; lanes <= 15; lanes += 2) {
        for (int halves = 1; halves <= 2; ++halves) {
            for (int shut = 0; shut <= 1; ++shut) {
                g_sonar.clear();
                g_vision.clear();
                centre_on(5.05, 5.05);
                const int x0 = g_sonar.origin_ix(), y0 = g_sonar.origin_iy();
                // The top half: y0 + 66 ... y0 + 127; the bottom half: y0 ... y0 + 62.
                auto serpentine = [&](int low, int high, bool shut_one) {
                    for (int k = 0; k + 1 < lanes; ++k) {
                        const int wx = x0 + 4 + 8 * (k + 1);
                        const bool gap_high = k % 2 == 0;
                        for (int iy = low; iy <= high; ++iy) {
                            const bool gap = gap_high ? iy > high - 14 : iy < low + 14;
                            if (!gap || (shut_one && k == (lanes - 1) / 2)) g_sonar.set(wx, iy, 15);
                        }
                    }
                };
                serpentine(y0 + 66, y0 + 127, shut == 1 && halves == 1);
                double goal_y = kCellSize_m * (y0 + 100 + 0.5);
                double goal_x = kCellSize_m * (x0 + 4 + 8 * lanes);
                // The wall between the halves: whole, or open right of the last lane's wall.
                const int middle_end = halves == 1 ? x0 + 127 : x0 + 4 + 8 * (lanes - 1);
                for (int ix = x0; ix <= middle_end; ++ix) g_sonar.set(ix, y0 + 64, 15);
                if (halves == 2) {
                    serpentine(y0, y0 + 62, shut == 1);
                    goal_x = kCellSize_m * (x0 + 2 + 0.5);
                    goal_y = kCellSize_m * (y0 + 30 + 0.5);
                }
                const double robot_x = kCellSize_m * (x0 + 2 + 0.5), robot_y = kCellSize_m * (y0 + 100 + 0.5);
                g_planner.configure(PlannerConfig{});
                searching.configure(everything);
                const bool a = g_planner.plan(g_sonar, true, g_vision, true, robot_x, robot_y, goal_x, goal_y, false,
                                              nullptr, true);
                const bool b = searching.plan(g_sonar, true, g_vision, true, robot_x, robot_y, goal_x, goal_y);
                CHECK_EQUAL(b, a);
                if (lanes > 1) CHECK_EQUAL(shut == 0, b);  // the serpentine is built as meant
                ++(b ? ways : none);
            }
        }
    }
    CHECK_TRUE(ways >= 14);
    CHECK_TRUE(none >= 12);
}

TEST(NavPlanner, ARelaxedPlanAfterAFailedOneGoesToLookAtAWallOnlyTheLookRuleLetsItCross) {
    // A wall of sonar cells held at 6 across the whole window, the camera
    // in use but nowhere looked yet (floor counts 0): no strict plan, and
    // only the look rule (relaxed_unseen_below 8) makes the wall crossable,
    // which the three tries' quick question (any crossable cell, a row at a
    // time) must see as the relaxed plan itself does.
    static HistogramGrid floor;
    floor.clear();
    floor.recenter(5.05, 5.05);
    for (int iy = g_sonar.origin_iy(); iy < g_sonar.origin_iy() + 128; ++iy) {
        g_sonar.set(65, iy, 6);
    }
    for (int unseen_below = 0; unseen_below <= 8; unseen_below += 8) {
        PlannerConfig config;
        config.relaxed_unseen_below = static_cast<uint8_t>(unseen_below);
        g_planner.configure(config);
        for (int last_failed = 0; last_failed <= 1; ++last_failed) {
            const Planner::Outcome outcome =
                g_planner.plan_with_fallbacks(g_sonar, true, g_vision, true, 5.05, 5.05, 8.05, 5.05, &floor, last_failed == 1);
            CHECK_EQUAL(unseen_below > 0, outcome.planned);
            CHECK_EQUAL(unseen_below > 0, outcome.relaxed);
        }
    }
}

TEST(NavCameraFloor, AViewsRunAlongARowSaysWhatItsInsideTestSaysBeyondTheUnsureMargin) {
    // Random placements of the view, rows across it, and points along each
    // row: cell centres, and points just beyond the margin on either side
    // of each end of the run. Where the run says surely in or surely out,
    // the per-point test must agree (clear_floor() trusts it there).
    support::Xorshift64 rng{0x5EEDF00Du};
    constexpr double kUnsure = app::nav::PlacedFootprint::kUnsureRun_m;
    const double margin_m = 0.5 * app::nav::kCellSize_m;
    int disagreements = 0, surely_in = 0, surely_out = 0, rows = 0;
    for (int placement = 0; placement < 400; ++placement) {
        app::nav::PlacedFootprint view;
        const double cx = 20.0 * rng.uniform(), cy = 20.0 * rng.uniform();
        view.place(footprint, cx, cy, 6.283185307179586 * rng.uniform() - 3.141592653589793);
        for (int r = 0; r < 40; ++r) {
            const double py = cy - 2.0 + 4.0 * rng.uniform();
            double lo = 0.0, hi = 0.0;
            if (!view.run_along_x(py, margin_m, &lo, &hi)) {
                continue;
            }
            ++rows;
            double points[64];
            int n = 0;
            for (int k = 0; k < 48; ++k) {
                points[n++] = cx - 2.4 + 0.1 * k;
            }
            for (const double end : {lo, hi}) {
                if (end > -1e100 && end < 1e100) {
                    for (const double offset : {-2.0, -1.01, 1.01, 2.0}) {
                        points[n++] = end + offset * kUnsure;
                    }
                }
            }
            for (int k = 0; k < n; ++k) {
                const double px = points[k];
                const bool in = px > lo + kUnsure && px < hi - kUnsure;
                const bool out = px < lo - kUnsure || px > hi + kUnsure;
                const bool tested = view.inside(px, py, margin_m);
                surely_in += in ? 1 : 0;
                surely_out += out ? 1 : 0;
                disagreements += (in && !tested) || (out && tested) ? 1 : 0;
            }
        }
    }
    LONGS_EQUAL(0, disagreements);
    CHECK(rows > 10000);
    CHECK(surely_in > 10000 && surely_out > 10000);
}
