// The real b21r-fw binary: its flags, exit codes and messages
// (../shared/CONTRACTS.md section 2), and a short run on a pseudo-terminal.
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <string>

#include "support/run_command.hpp"

namespace {

support::CommandResult fw(std::vector<std::string> args, const std::string& input = "", int timeout_ms = 10000) {
    args.insert(args.begin(), support::bin_path("b21r-fw"));
    return support::run_command(args, timeout_ms, input);
}

// A pty pair whose slave stands in for the rFLEX link.
struct Pty {
    int master = -1;
    int slave = -1;
    char path[128] = {};
    Pty() { (void)openpty(&master, &slave, path, nullptr, nullptr); }
    ~Pty() {
        if (slave >= 0) close(slave);
        if (master >= 0) close(master);
    }
};

std::string temp_file(const std::string& text) {
    char path[] = "/tmp/b21r-cfg-XXXXXX";
    const int fd = mkstemp(path);
    (void)!write(fd, text.data(), text.size());
    close(fd);
    return path;
}

}  // namespace

TEST_GROUP(FirmwareCommandLine){};

TEST(FirmwareCommandLine, HelpPrintsUsageAndExitsZero) {
    const support::CommandResult r = fw({"--help"});
    CHECK_TRUE(r.exited);
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_CONTAINS("usage: b21r-fw", r.out.c_str());
    STRCMP_CONTAINS("--camera SPEC", r.out.c_str());
}

TEST(FirmwareCommandLine, AnUnknownFlagExitsTwoNamingIt) {
    const support::CommandResult r = fw({"--serail", "/dev/ttyR0"});
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("'--serail'", r.err.c_str());
}

TEST(FirmwareCommandLine, AMissingValueExitsTwoNamingTheFlag) {
    const support::CommandResult r = fw({"--camera"});
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("--camera needs a value", r.err.c_str());
}

TEST(FirmwareCommandLine, AnUnopenableSerialDeviceExitsOneNamingThePathAndTheReason) {
    const support::CommandResult r = fw({"--serial", "/dev/no-such-rflex", "--camera", "none"});
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS("/dev/no-such-rflex", r.err.c_str());
    STRCMP_CONTAINS("No such file or directory", r.err.c_str());
}

TEST(FirmwareCommandLine, ASerialPathThatIsNotATerminalExitsOne) {
    const support::CommandResult r = fw({"--serial", "/dev/null", "--camera", "none"});
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS("/dev/null", r.err.c_str());
}

TEST(FirmwareCommandLine, AMissingConfigFileExitsTwoNamingIt) {
    const support::CommandResult r = fw({"--config", "/nonexistent/robot.conf", "--camera", "none"});
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("/nonexistent/robot.conf", r.err.c_str());
}

TEST(FirmwareCommandLine, ABadConfigLineExitsTwoWithFileAndLine) {
    const std::string path = temp_file("# robot\nno.such.key = 3\n");
    const support::CommandResult r = fw({"--config", path, "--camera", "none"});
    unlink(path.c_str());
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS((path + ":2: unknown key 'no.such.key'").c_str(), r.err.c_str());
}

TEST(FirmwareCommandLine, AnUncreatableLogFileExitsOneNamingIt) {
    Pty link;
    const support::CommandResult r = fw({"--serial", link.path, "--camera", "none", "--log", "/nonexistent/fw.log"});
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS("/nonexistent/fw.log", r.err.c_str());
}

// Nobody speaks rFLEX on this pty, so the link stays initializing (reported
// as stale): the firmware runs, answers its console and quits regardless.
TEST(FirmwareCommandLine, RunsWithCameraNoneOnAPtyAndQuitsFromTheConsole) {
    Pty link;
    const support::CommandResult r = fw({"--serial", link.path, "--camera", "none"}, "status\nstats\nquit\n");
    CHECK_TRUE_TEXT(r.exited, r.err.c_str());
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_CONTAINS("state=idle", r.out.c_str());
    STRCMP_CONTAINS("link=stale link_state=initializing", r.out.c_str());
    STRCMP_CONTAINS("loop: period_us=10000", r.out.c_str());
    STRCMP_CONTAINS("ok: stopping", r.out.c_str());
    STRCMP_CONTAINS("camera: none", r.err.c_str());
}

TEST(FirmwareCommandLine, AnswersABadConsoleCommandWithAnError) {
    Pty link;
    const support::CommandResult r = fw({"--serial", link.path, "--camera", "none"}, "jump\nquit\n");
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_CONTAINS("error: unknown command 'jump'", r.out.c_str());
}
