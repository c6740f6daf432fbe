// The console interpreter (../shared/CONTRACTS.md section 5): every command
// answers, failures begin "error: " and change nothing.
#include <CppUTest/TestHarness.h>

#include <cstring>
#include <string>

#include "console_commands.hpp"

namespace {

struct FakeFirmware {
    int quit_requests = 0;
    static size_t status(void*, char* out, size_t capacity) {
        return static_cast<size_t>(snprintf(out, capacity, "state=idle link=ok"));
    }
    static size_t stats(void*, char* out, size_t capacity) {
        return static_cast<size_t>(snprintf(out, capacity, "task rows\n"));
    }
    static void quit(void* context) { ++static_cast<FakeFirmware*>(context)->quit_requests; }
};

}  // namespace

TEST_GROUP(ConsoleCommands) {
    FakeFirmware firmware;
    fw::ConsoleTarget target{FakeFirmware::status, FakeFirmware::stats, FakeFirmware::quit, &firmware};
    char reply[512];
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
