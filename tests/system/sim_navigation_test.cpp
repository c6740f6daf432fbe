// Navigation as the whole firmware does it, in b21r-sim (issue 6's
// behaviour tests, the ones that pass so far): the full mission in an empty
// room, and the thesis' single-obstacle experiments with the true start.
#include <CppUTest/TestHarness.h>

#include <cstdlib>
#include <string>

#include "support/run_command.hpp"

namespace {

double json_number(const std::string& text, const std::string& key) {
    const size_t at = text.find("\"" + key + "\": ");
    return at == std::string::npos ? 1e9 : std::atof(text.c_str() + at + key.size() + 4);
}

support::CommandResult sim(const std::string& world, bool known_start) {
    std::vector<std::string> argv = {support::bin_path("b21r-sim"), world, "--max-time", "200"};
    if (known_start) argv.push_back("--known-start");
    return support::run_command(argv, 60000);
}

void check_reaches_the_goal(const support::CommandResult& r) {
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    CHECK_TRUE_TEXT(r.out.find("\"result\": \"goal\"") != std::string::npos, r.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "collisions"), 0.0);
    CHECK_TRUE_TEXT(json_number(r.out, "goal_distance_m") <= 0.05, r.out.c_str());  // stops within 5 cm
    DOUBLES_EQUAL(0.0, json_number(r.out, "heap_allocations_after_init"), 0.0);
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
    CHECK_TRUE_TEXT(r.out.find("\"result\": \"timeout\"") != std::string::npos, r.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "collisions"), 0.0);
}

TEST(SimNavigation, AvoidsAGlassPaneTheCameraCannotSee) {
    check_reaches_the_goal(sim("tools/worlds/scenarios/glass_pane.world", true));
}
