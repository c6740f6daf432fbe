// The console interpreter (../shared/CONTRACTS.md section 5): every command
// answers, failures begin "error: " and change nothing.
#include <CppUTest/TestHarness.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "console_commands.hpp"
#include "firmware_config.hpp"

namespace {

struct FakeFirmware {
    int quit_requests = 0;
    int stops = 0;
    int estops = 0;
    int releases = 0;
    double v_mps = 0.0;
    double omega_radps = 0.0;
    bool refuse_drive = false;
    static size_t status(void*, char* out, size_t capacity) {
        return static_cast<size_t>(snprintf(out, capacity, "state=idle link=ok"));
    }
    static size_t stats(void*, char* out, size_t capacity) {
        return static_cast<size_t>(snprintf(out, capacity, "task rows\n"));
    }
    static void quit(void* context) { ++static_cast<FakeFirmware*>(context)->quit_requests; }
    static bool drive(void* context, double v, double omega, char* why, size_t capacity) {
        auto& self = *static_cast<FakeFirmware*>(context);
        if (self.refuse_drive) {
            snprintf(why, capacity, "link is stale");
            return false;
        }
        self.v_mps = v;
        self.omega_radps = omega;
        return true;
    }
    static void stop(void* context) { ++static_cast<FakeFirmware*>(context)->stops; }
    static void estop(void* context) { ++static_cast<FakeFirmware*>(context)->estops; }
    static void release(void* context) { ++static_cast<FakeFirmware*>(context)->releases; }
    fw::Parameters parameters;
    static bool set(void* context, const char* key, const char* value, char* why, size_t capacity) {
        auto& self = *static_cast<FakeFirmware*>(context);
        return fw::set_parameter(&self.parameters, *fw::find_parameter(key), value, why, capacity);
    }
    static const fw::Parameters& get_parameters(void* context) { return static_cast<FakeFirmware*>(context)->parameters; }
    bool refuse_localize = false;
    int localizations = 0;
    double pose_x = 0, pose_y = 0, pose_theta = 0;
    static bool localize(void* context, char* why, size_t capacity) {
        auto& self = *static_cast<FakeFirmware*>(context);
        if (self.refuse_localize) {
            snprintf(why, capacity, "camera is no_camera: localization needs frames");
            return false;
        }
        ++self.localizations;
        return true;
    }
    double goal_x = 0, goal_y = 0;
    int goes = 0;
    static void goal(void* context, double x, double y) {
        static_cast<FakeFirmware*>(context)->goal_x = x;
        static_cast<FakeFirmware*>(context)->goal_y = y;
    }
    static bool go(void* context, char* why, size_t capacity) {
        auto& self = *static_cast<FakeFirmware*>(context);
        if (self.goal_x == 0 && self.goal_y == 0) {
            snprintf(why, capacity, "no goal: set one with 'goal X Y'");
            return false;
        }
        ++self.goes;
        return true;
    }
    static void pose(void* context, double x, double y, double theta) {
        auto& self = *static_cast<FakeFirmware*>(context);
        self.pose_x = x;
        self.pose_y = y;
        self.pose_theta = theta;
    }
};

}  // namespace

TEST_GROUP(ConsoleCommands) {
    FakeFirmware firmware;
    fw::ConsoleTarget target{FakeFirmware::status,  FakeFirmware::stats, FakeFirmware::quit,
                             FakeFirmware::drive,   FakeFirmware::stop,  FakeFirmware::estop,
                             FakeFirmware::release, FakeFirmware::set,   FakeFirmware::get_parameters,
                             FakeFirmware::localize, FakeFirmware::pose, FakeFirmware::goal,
                             FakeFirmware::go,      &firmware};
    char big_reply[fw::kConsoleReply_bytes];  // the firmware's own reply buffer
    char reply[4096];
    std::string run(const char* line) {
        const size_t length = fw::console_execute(target, line, reply, sizeof reply);
        return std::string(reply, length);
    }
};

TEST(ConsoleCommands, HelpListsOneCommandPerLine) {
    const std::string text = run("help");
    CHECK(text.find("help") == 0);
    CHECK(text.find("\nstatus") != std::string::npos);
    CHECK(text.find("\nstats") != std::string::npos);
    CHECK(text.find("\nquit") != std::string::npos);
}

TEST(ConsoleCommands, StatusAnswersOneLine) { STRCMP_EQUAL("state=idle link=ok\n", run("status").c_str()); }

TEST(ConsoleCommands, StatsAnswersTheTaskTable) { STRCMP_EQUAL("task rows\n", run("stats").c_str()); }

TEST(ConsoleCommands, QuitAsksTheFirmwareToStopAndSaysSo) {
    STRCMP_EQUAL("ok: stopping\n", run("quit").c_str());
    LONGS_EQUAL(1, firmware.quit_requests);
}

TEST(ConsoleCommands, LeadingAndTrailingBlanksDoNotMatter) { STRCMP_EQUAL("ok: stopping\n", run("  quit  ").c_str()); }

TEST(ConsoleCommands, AnUnknownCommandIsAnErrorNamingIt) {
    STRCMP_EQUAL("error: unknown command 'fly' (try 'help')\n", run("fly to the moon").c_str());
}

TEST(ConsoleCommands, ArgumentsToACommandThatTakesNoneAreAnErrorAndChangeNothing) {
    STRCMP_EQUAL("error: 'quit' takes no arguments\n", run("quit now").c_str());
    LONGS_EQUAL(0, firmware.quit_requests);
}

TEST(ConsoleCommands, AnEmptyLineAnswersNothing) { STRCMP_EQUAL("", run("").c_str()); }

TEST(ConsoleCommands, DriveHandsTheSpeedsToTheFirmware) {
    STRCMP_EQUAL("ok: driving v=0.200 omega=-0.100\n", run("drive 0.2 -0.1").c_str());
    DOUBLES_EQUAL(0.2, firmware.v_mps, 1e-12);
    DOUBLES_EQUAL(-0.1, firmware.omega_radps, 1e-12);
}

TEST(ConsoleCommands, DriveWithoutTwoNumbersIsAnErrorAndChangesNothing) {
    STRCMP_CONTAINS("error: usage: drive V OMEGA", run("drive 0.2").c_str());
    STRCMP_CONTAINS("error: usage: drive V OMEGA", run("drive fast 0").c_str());
    STRCMP_CONTAINS("error: usage: drive V OMEGA", run("drive 0.2 0 9").c_str());
    STRCMP_CONTAINS("error: usage: drive V OMEGA", run("drive 0.2x 0").c_str());
    DOUBLES_EQUAL(0.0, firmware.v_mps, 0.0);
}

TEST(ConsoleCommands, ARefusedDriveAnswersTheFirmwaresReason) {
    firmware.refuse_drive = true;
    STRCMP_EQUAL("error: drive refused: link is stale\n", run("drive 0.2 0").c_str());
}

TEST(ConsoleCommands, StopEstopAndReleaseReachTheFirmware) {
    STRCMP_EQUAL("ok: stopped\n", run("stop").c_str());
    STRCMP_EQUAL("ok: emergency stop, brake set\n", run("estop").c_str());
    STRCMP_EQUAL("ok: emergency stop released\n", run("release").c_str());
    LONGS_EQUAL(1, firmware.stops);
    LONGS_EQUAL(1, firmware.estops);
    LONGS_EQUAL(1, firmware.releases);
}

TEST(ConsoleCommands, HelpListsTheDriveCommands) {
    const std::string text = run("help");
    CHECK(text.find("\ndrive") != std::string::npos);
    CHECK(text.find("\nestop") != std::string::npos);
    CHECK(text.find("\nrelease") != std::string::npos);
}

TEST(ConsoleCommands, GetAnswersAParametersValueWithItsUnit) {
    STRCMP_EQUAL("camera.theta_deg = 40 deg\n", run("get camera.theta_deg").c_str());
}

TEST(ConsoleCommands, SetChangesAParameterAndAnswersTheNewValue) {
    STRCMP_EQUAL("ok: localize.red_threshold = 250 pixels\n", run("set localize.red_threshold 250").c_str());
    LONGS_EQUAL(250, firmware.parameters.localization.red_threshold_pixels);
}

TEST(ConsoleCommands, SetOutOfRangeIsAnErrorAndChangesNothing) {
    STRCMP_CONTAINS("error: localize.red_threshold = 0 is outside 1..19200 pixels", run("set localize.red_threshold 0").c_str());
    LONGS_EQUAL(200, firmware.parameters.localization.red_threshold_pixels);
}

TEST(ConsoleCommands, GetOrSetOfAnUnknownParameterIsAnErrorNamingIt) {
    STRCMP_EQUAL("error: unknown parameter 'vfh.nope' (try 'params')\n", run("get vfh.nope").c_str());
    STRCMP_EQUAL("error: unknown parameter 'vfh.nope' (try 'params')\n", run("set vfh.nope 1").c_str());
}

TEST(ConsoleCommands, GetAndSetWithTheWrongNumberOfWordsAreUsageErrors) {
    STRCMP_EQUAL("error: usage: get KEY\n", run("get").c_str());
    STRCMP_EQUAL("error: usage: set KEY VALUE\n", run("set camera.theta_deg").c_str());
}

TEST(ConsoleCommands, ParamsListsEveryParameterWithItsRange) {
    const size_t length = fw::console_execute(target, "params", big_reply, sizeof big_reply);
    const std::string text(big_reply, length);
    size_t count = 0;
    fw::parameter_table(&count);
    LONGS_EQUAL(count, static_cast<size_t>(std::count(text.begin(), text.end(), '\n')));
    CHECK(text.find("camera.theta_deg = 40 deg") != std::string::npos);
    CHECK(text.find("[1..89] (start-up)") != std::string::npos);
}

TEST(ConsoleCommands, LocalizeStartsTheBehaviour) {
    STRCMP_EQUAL("ok: localizing\n", run("localize").c_str());
    LONGS_EQUAL(1, firmware.localizations);
}

TEST(ConsoleCommands, ARefusedLocalizeAnswersWhy) {
    firmware.refuse_localize = true;
    STRCMP_EQUAL("error: localize refused: camera is no_camera: localization needs frames\n", run("localize").c_str());
}

TEST(ConsoleCommands, PoseTakesMetresAndDegrees) {
    STRCMP_EQUAL("ok: pose x=1.200 y=0.800 theta=90.00\n", run("pose 1.2 0.8 90").c_str());
    DOUBLES_EQUAL(1.2, firmware.pose_x, 1e-12);
    DOUBLES_EQUAL(M_PI / 2, firmware.pose_theta, 1e-12);
}

TEST(ConsoleCommands, PoseWithoutThreeNumbersIsAnErrorAndChangesNothing) {
    STRCMP_EQUAL("error: usage: pose X Y THETA (m, m, degrees)\n", run("pose 1 2").c_str());
    DOUBLES_EQUAL(0.0, firmware.pose_x, 0.0);
}

TEST(ConsoleCommands, GoalTakesWorldMetres) {
    STRCMP_EQUAL("ok: goal x=4.500 y=3.000\n", run("goal 4.5 3").c_str());
    DOUBLES_EQUAL(4.5, firmware.goal_x, 0.0);
}

TEST(ConsoleCommands, GoWithoutAGoalIsRefusedWithTheReason) {
    STRCMP_EQUAL("error: go refused: no goal: set one with 'goal X Y'\n", run("go").c_str());
    LONGS_EQUAL(0, firmware.goes);
}

TEST(ConsoleCommands, GoStartsNavigation) {
    run("goal 1 1");
    STRCMP_EQUAL("ok: navigating\n", run("go").c_str());
    LONGS_EQUAL(1, firmware.goes);
}
