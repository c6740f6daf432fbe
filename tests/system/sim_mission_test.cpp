// Issue 7's end-to-end acceptance: b21r-sim runs the whole mission in the
// default lab (tools/worlds/lab.world) from random starts inside the tape
// square: it localizes, reaches the goal with no collision, and its JSON
// result line has every key of the contract (CONTRACTS.md section 2); the
// same with only the sonar steering in the lab, and only the camera in a
// world where the camera can see what is in the way. And the camera's
// second render thread changes nothing the run does.
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

#include "support/run_command.hpp"

namespace {

double json_number(const std::string& text, const std::string& key) {
    return support::json_number(text, key, 1e9);
}

// A world with its start line replaced, in a temporary file.
std::string with_start(const std::string& file, double x, double y, double theta_deg) {
    std::ifstream in(file);
    std::stringstream out;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("start ", 0) == 0) {
            char start[64];
            (void)std::snprintf(start, sizeof start, "start %.3f %.3f %.1f", x, y, theta_deg);
            line = start;
        }
        out << line << '\n';
    }
    char path[] = "/tmp/b21r-lab-XXXXXX";
    const int fd = mkstemp(path);
    const std::string text = out.str();
    (void)!write(fd, text.data(), text.size());
    close(fd);
    return path;
}

void check_the_mission(const std::string& file, const std::string& sensors, unsigned seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> inside(1.0, 2.0);  // the tapes run 0.5 .. 3.5 m
    std::uniform_real_distribution<double> heading(0.0, 360.0);
    const double x = inside(random), y = inside(random), theta = heading(random);
    const std::string world = with_start(file, x, y, theta);
    const support::CommandResult r = support::run_command(
        {support::bin_path("b21r-sim"), world, "--sensors", sensors, "--max-time", "200", "--seed", std::to_string(seed)},
        120000);
    unlink(world.c_str());
    const std::string where = sensors + " from " + std::to_string(x) + " " + std::to_string(y) + " " +
                              std::to_string(theta) + ": " + r.out + r.err;
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, where.c_str());
    CHECK_TRUE_TEXT(support::contains(r.out, "\"result\": \"goal\""), where.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "collisions"), 0.0);
    // The contract's keys, and the localization's error against the truth.
    for (const char* key : {"\"world\": ", "\"time_s\": ", "\"path_m\": ", "\"min_clearance_m\": ", "\"cycles\": ",
                            "\"overruns\": ", "\"localization\": {\"x_err_cm\": ", "\"y_err_cm\": ",
                            "\"theta_err_deg\": "}) {
        CHECK_TRUE_TEXT(r.out.find(key) != std::string::npos, (std::string(key) + " in " + where).c_str());
    }
    CHECK_TRUE_TEXT(std::abs(json_number(r.out, "x_err_cm")) < 1.5 && std::abs(json_number(r.out, "y_err_cm")) < 1.5,
                    where.c_str());
}

}  // namespace

TEST_GROUP(SimMission){};

TEST(SimMission, LocalizesAndReachesTheLabsGoalFromRandomStarts) {
    for (unsigned seed = 11; seed < 14; ++seed) {
        check_the_mission("tools/worlds/lab.world", "both", seed);
    }
}

TEST(SimMission, DoesTheSameWithOnlyTheSonarSteering) { check_the_mission("tools/worlds/lab.world", "sonar", 21); }

TEST(SimMission, DoesTheSameWithOnlyTheCameraSteeringWhereTheCameraSeesTheObstacle) {
    // The lab's desk is met beside the robot, where a forward camera cannot
    // see (tools/worlds/scenarios/tapes_camera_only.world says more).
    check_the_mission("tools/worlds/scenarios/tapes_camera_only.world", "vision", 31);
}

TEST(SimMission, RunsTheSameTraceWithOneAndWithTwoRenderThreads) {
    std::string trace[2];
    std::string result[2];
    for (int threads = 1; threads <= 2; ++threads) {
        char path[] = "/tmp/b21r-trace-XXXXXX";
        const int fd = mkstemp(path);
        close(fd);
        const support::CommandResult r =
            support::run_command({support::bin_path("b21r-sim"), "tools/worlds/lab.world", "--render-threads",
                                  std::to_string(threads), "--trace", path, "--max-time", "60"},
                                 120000);
        CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, (r.out + r.err).c_str());
        trace[threads - 1] = support::file_text(path);
        result[threads - 1] = r.out;
        unlink(path);
    }
    CHECK_TRUE(support::contains(result[0], "\"result\": \"goal\""));  // localized, then navigated
    CHECK(trace[0].size() > 10000);
    CHECK_TRUE(trace[0] == trace[1]);
    STRCMP_EQUAL(result[0].c_str(), result[1].c_str());
}
