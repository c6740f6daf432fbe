// Navigation as the whole firmware does it, in b21r-sim (the behaviour tests
// of issues 6 and 8): the full mission in an empty room, the thesis'
// experiments with the true start (one obstacle, sonar-only, camera-only,
// glass, a gap of two diameters, a doorway, a corridor, a wall), the
// traps the thesis' method falls into (a U, a dead end), and obstacles that
// move (one crossing the way, one leaving a doorway).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "support/run_command.hpp"

namespace {

double json_number(const std::string& text, const std::string& key) {
    return support::json_number(text, key, 1e9);
}

support::CommandResult sim(const std::string& world, bool known_start) {
    std::vector<std::string> argv = {support::bin_path("b21r-sim"), world, "--max-time", "200"};
    if (known_start) argv.push_back("--known-start");
    return support::run_command(argv, 60000);
}

void check_reaches_the_goal(const support::CommandResult& r) {
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    CHECK_TRUE_TEXT(support::contains(r.out, "\"result\": \"goal\""), r.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "collisions"), 0.0);
    CHECK_TRUE_TEXT(json_number(r.out, "goal_distance_m") <= 0.05, r.out.c_str());  // stops within 5 cm
    DOUBLES_EQUAL(0.0, json_number(r.out, "heap_allocations_after_init"), 0.0);
}

// The --trace CSV: the header's columns, then one row per control cycle
// ('#' lines are comments).
struct Trace {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    int column(const std::string& name) const {
        for (size_t i = 0; i < columns.size(); ++i) {
            if (columns[i] == name) return static_cast<int>(i);
        }
        return -1;
    }
};

Trace read_trace(const std::string& path) {
    Trace trace;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream fields(line);
        std::string field;
        std::vector<std::string> words;
        while (std::getline(fields, field, ',')) words.push_back(field);
        if (trace.columns.empty()) {
            trace.columns = words;
            continue;
        }
        std::vector<double> row;
        for (const std::string& w : words) row.push_back(std::atof(w.c_str()));
        trace.rows.push_back(row);
    }
    return trace;
}

// Runs a world with --trace into a temporary file and reads it back.
Trace traced_run(const std::string& world, support::CommandResult* result) {
    char path[] = "/tmp/b21r-nav-trace-XXXXXX";
    const int fd = mkstemp(path);
    CHECK_TRUE(fd >= 0);
    close(fd);
    *result = support::run_command(
        {support::bin_path("b21r-sim"), world, "--known-start", "--max-time", "200", "--trace", path}, 60000);
    Trace trace = read_trace(path);
    std::remove(path);
    return trace;
}

double standard_deviation(const std::vector<double>& values) {
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double sum = 0.0;
    for (double v : values) sum += (v - mean) * (v - mean);
    return std::sqrt(sum / static_cast<double>(values.size()));
}

}  // namespace

TEST_GROUP(SimNavigation){};

TEST(SimNavigation, LocalizesThenDrivesToTheGoalInAnEmptyRoom) {
    const support::CommandResult r = sim("tools/worlds/empty.world", false);
    check_reaches_the_goal(r);
    STRCMP_CONTAINS("\"localization\": {", r.out.c_str());
}

TEST(SimNavigation, GoesAroundAnObstacleOnTheStraightLine) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/one_obstacle.world", true));
}

TEST(SimNavigation, AvoidsAnObstacleOnlyTheSonarSees) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/sonar_only.world", true));
}

TEST(SimNavigation, AvoidsAShortObstacleOnlyTheCameraSees) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/camera_only_short.world", true));
}

TEST(SimNavigation, TheSeedMethodCirclesShortOfAGoalNearAWall) {
    // The thesis' VFH exactly: the room's wall behind the goal blocks the
    // target sector, so the robot never arrives (the baseline best improves on).
    const support::CommandResult r = support::run_command(
        {support::bin_path("b21r-sim"), "tools/worlds/empty.world", "--known-start", "--method", "seed", "--max-time", "80"},
        60000);
    CHECK_TRUE_TEXT(support::contains(r.out, "\"result\": \"timeout\""), r.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "collisions"), 0.0);
}

TEST(SimNavigation, AvoidsAGlassPaneTheCameraCannotSee) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/glass_pane.world", true));
}

TEST(SimNavigation, PassesBetweenTwoObstaclesTwoDiametersApartWithoutTouching) {
    const support::CommandResult r = sim("tools/worlds/scenarios/gap_two_diameters.world", true);
    check_reaches_the_goal(r);
    CHECK_TRUE_TEXT(json_number(r.out, "min_clearance_m") > 0.0, r.out.c_str());
}

TEST(SimNavigation, GoesThroughANinetyCentimetreDoorway) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/doorway.world", true));
}

TEST(SimNavigation, TravelsACorridorWithoutOscillating) {
    support::CommandResult r;
    const Trace trace = traced_run("tools/worlds/scenarios/corridor.world", &r);
    check_reaches_the_goal(r);
    const int x = trace.column("x_m"), theta = trace.column("theta_deg");
    CHECK_TRUE(x >= 0 && theta >= 0);
    // After settling: the corridor's inner 3.5 m (it runs x = 2.5 .. 7.5).
    std::vector<double> headings_deg;
    for (const auto& row : trace.rows) {
        if (row[static_cast<size_t>(x)] > 3.5 && row[static_cast<size_t>(x)] < 7.0) {
            const double h = row[static_cast<size_t>(theta)];
            headings_deg.push_back(h > 180.0 ? h - 360.0 : h);
        }
    }
    CHECK_TRUE(headings_deg.size() > 10);
    const double sd = standard_deviation(headings_deg);
    CHECK_TRUE_TEXT(sd < 3.0, ("heading standard deviation " + std::to_string(sd) + " deg").c_str());
}

TEST(SimNavigation, FollowsAWallAtASteadyDistance) {
    support::CommandResult r;
    const Trace trace = traced_run("tools/worlds/scenarios/wall_follow.world", &r);
    check_reaches_the_goal(r);
    const int x = trace.column("x_m"), y = trace.column("y_m");
    // Along the wall's middle (it runs x = 2 .. 7 at y = 3.5): the distance
    // from the wall's face stays within a few centimetres.
    std::vector<double> distances_m;
    for (const auto& row : trace.rows) {
        if (row[static_cast<size_t>(x)] > 3.0 && row[static_cast<size_t>(x)] < 6.0) {
            distances_m.push_back(3.45 - row[static_cast<size_t>(y)]);
        }
    }
    CHECK_TRUE(distances_m.size() > 10);
    const double sd = standard_deviation(distances_m);
    CHECK_TRUE_TEXT(sd < 0.08, ("wall distance standard deviation " + std::to_string(sd) + " m").c_str());
}

TEST(SimNavigation, EscapesAUShapedTrap) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/u_trap.world", true));
}

TEST(SimNavigation, BacksOutOfADeadEndCorridorTheSonarAloneSees) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/dead_end.world", true));
}

TEST(SimNavigation, LetsAnObstacleCrossingTheWayPassWithoutTouchingItOrBeingRunInto) {
    const support::CommandResult r = sim("tools/worlds/scenarios/mover_crossing.world", true);
    check_reaches_the_goal(r);
    DOUBLES_EQUAL(0.0, json_number(r.out, "struck"), 0.0);
    // The crossing was in the way: the straight run takes 8.3 s.
    CHECK_TRUE_TEXT(json_number(r.out, "time_s") > 9.0, r.out.c_str());
}

TEST(SimNavigation, GoesThroughADoorwayOnceTheObstacleSeenInItHasMovedAway) {
    const std::string world = "tools/worlds/scenarios/mover_doorway.world";
    const support::CommandResult r = sim(world, true);
    check_reaches_the_goal(r);
    DOUBLES_EQUAL(0.0, json_number(r.out, "struck"), 0.0);
    // The same world with a cart that never leaves: the doorway is the only
    // way, so the goal was reached because the grids cleared where it stood.
    std::string blocked = support::file_text(world);
    const size_t at = blocked.find("delay=2 ");
    CHECK_TRUE(at != std::string::npos);
    blocked.replace(at, 8, "delay=1000 ");
    char path[] = "/tmp/b21r-blocked-doorway-XXXXXX";
    const int fd = mkstemp(path);
    CHECK_TRUE(fd >= 0);
    CHECK_EQUAL(static_cast<ssize_t>(blocked.size()), write(fd, blocked.data(), blocked.size()));
    close(fd);
    const support::CommandResult stays = support::run_command(
        {support::bin_path("b21r-sim"), path, "--known-start", "--max-time", "60"}, 60000);
    std::remove(path);
    CHECK_TRUE_TEXT(stays.exited && stays.exit_code == 0, stays.err.c_str());
    CHECK_TRUE_TEXT(!support::contains(stays.out, "\"result\": \"goal\""), stays.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(stays.out, "collisions"), 0.0);
}

TEST(SimNavigation, SaysStuckAndWhyWhenTheGoalIsWalledIn) {
    char path[] = "/tmp/b21r-walled-goal-XXXXXX";
    const int fd = mkstemp(path);
    CHECK_TRUE(fd >= 0);
    const std::string world =
        "world v1\nbounds 0 0 8 6\nstart 1.0 3.0 0\ngoal 6.0 3.0\n"
        "box 6.0 3.5 1.0 0.1 0\nbox 6.0 2.5 1.0 0.1 0\nbox 5.5 3.0 0.1 1.0 0\nbox 6.5 3.0 0.1 1.0 0\n";
    CHECK_TRUE(write(fd, world.data(), world.size()) == static_cast<ssize_t>(world.size()));
    close(fd);
    const support::CommandResult r = sim(path, true);
    unlink(path);
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    CHECK_TRUE_TEXT(support::contains(r.out, "\"result\": \"stuck\""), r.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "collisions"), 0.0);
    // The rule that fired (no plan for 100 cycles, or no progress for 600:
    // relaxed plans may lead it round the walls first), not the shut-down's
    // own reason.
    CHECK_TRUE_TEXT(support::contains(r.out, "\"note\": \"stuck: no way to the goal on the grids for 100 cycles\"") ||
                        support::contains(r.out, "\"note\": \"stuck: no 0.25 m nearer the goal in 600 cycles\""),
                    r.out.c_str());
}

TEST(SimNavigation, SaysTheTimeRanOutWhenATimeoutEndsTheRun) {
    const support::CommandResult r = support::run_command(
        {support::bin_path("b21r-sim"), "tools/worlds/lab.world", "--known-start", "--max-time", "2"}, 60000);
    CHECK_TRUE_TEXT(support::contains(r.out, "\"result\": \"timeout\""), r.out.c_str());
    CHECK_TRUE_TEXT(support::contains(r.out, "\"note\": \"--max-time reached\""), r.out.c_str());
}

TEST(SimNavigation, TheSeedMethodIsCaughtByTheUShapedTrap) {
    const support::CommandResult r = support::run_command(
        {support::bin_path("b21r-sim"), "tools/worlds/scenarios/u_trap.world", "--known-start", "--method", "seed",
         "--max-time", "120"},
        60000);
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());  // it ran to its end,
    CHECK_TRUE_TEXT(support::contains(r.out, "\"result\": "), r.out.c_str());  // with a result,
    CHECK_TRUE_TEXT(!support::contains(r.out, "\"result\": \"goal\""), r.out.c_str());  // not the goal
}
