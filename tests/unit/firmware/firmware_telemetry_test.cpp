// The firmware's telemetry (README "Telemetry"): one row per control cycle,
// events between them, `log on|off`, `grid save` on the console, drops
// counted when the file is slow, a failing file ending the recording.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <string>

#include "fakes/fake_files.hpp"
#include "fakes/fake_hal.hpp"
#include "firmware.hpp"
#include "firmware_fixture.hpp"
#include "log/log.hpp"

namespace {

int count_rows(const std::string& text) {
    int rows = 0;
    size_t at = 0;
    while (at < text.size()) {
        const size_t end = text.find('\n', at);
        const std::string line = text.substr(at, end - at);
        if (!line.empty() && line[0] != '#' && line.compare(0, 4, "t_s,") != 0) ++rows;
        if (end == std::string::npos) break;
        at = end + 1;
    }
    return rows;
}

int g_observed = 0;
void observe(void*, const fw::TelemetryRecord&) { ++g_observed; }

}  // namespace

TEST_GROUP(FirmwareTelemetry) {
    fw::Firmware* firmware = nullptr;
    firmware_fixture::Robot robot;
    char text[1600] = {};

    void setup() override {
        firmware_fixture::reset_fakes();
        g_observed = 0;
        firmware = new fw::Firmware();
        CHECK_TRUE(firmware->start(fw::FirmwareSetup{"/dev/ttyR0", "stdio", fw::CameraKind::none, nullptr},
                                   fw::Parameters{}));
    }
    void teardown() override {
        firmware->finish_telemetry();
        delete firmware;
        firmware_fixture::reset_fakes();
    }
    void run_ticks(int ticks) {
        robot.ticks_left = ticks;
        firmware->run(firmware_fixture::Robot::step, &robot);
    }
    std::string console(const std::string& line) {
        fake::console::clear_output();
        fake::console::inject_input(line + "\n");
        run_ticks(2);
        return fake::console::output();
    }
    const std::string& file() { return fake::telemetry_sink::text(); }
};

TEST(FirmwareTelemetry, RecordsOneRowPerControlCycleAfterTheHeader) {
    CHECK_TRUE_TEXT(firmware->start_telemetry("/var/log/b21r.csv", false, text, sizeof text), text);
    run_ticks(100);
    firmware->finish_telemetry();
    const uint64_t cycles = firmware->control_cycles();
    CHECK_TRUE(cycles >= 10);
    LONGS_EQUAL(cycles, count_rows(file()));
    STRCMP_CONTAINS("\nt_s,x_m,y_m,theta_deg,v_mps,omega_radps,controller,steer_deg,target_deg,", file().c_str());
    CHECK_EQUAL(0, file().find("# b21r telemetry v1"));
    STRCMP_EQUAL("/var/log/b21r.csv", fake::telemetry_sink::opened_path().c_str());
    CHECK_FALSE(fake::telemetry_sink::opened_truncating());
}

TEST(FirmwareTelemetry, AppendingToAFileThatHasRowsWritesNoSecondHeader) {
    fake::telemetry_sink::set_existing_text("# b21r telemetry v1\nt_s,x_m\n1,2\n");
    CHECK_TRUE(firmware->start_telemetry("/var/log/b21r.csv", false, text, sizeof text));
    run_ticks(20);
    firmware->finish_telemetry();
    CHECK_EQUAL(0, file().find("# b21r telemetry v1\nt_s,x_m\n1,2\n"));  // the earlier run, untouched
    CHECK_TRUE(file().find("t_s,x_m,y_m") == std::string::npos);     // and no second header
    STRCMP_CONTAINS("log: on, to /var/log/b21r.csv", file().c_str());
}

TEST(FirmwareTelemetry, NamesTheFileAndTheReasonWhenItCannotBeOpened) {
    fake::telemetry_sink::fail_next_open(EACCES);
    CHECK_FALSE(firmware->start_telemetry("/root/t.csv", false, text, sizeof text));
    STRCMP_EQUAL("cannot open /root/t.csv: Permission denied", text);
    CHECK_FALSE(firmware->telemetry_counters().file_open);
}

TEST(FirmwareTelemetry, StateChangesAndTheLinkComingUpAreEventLines) {
    CHECK_TRUE(firmware->start_telemetry("/t.csv", true, text, sizeof text));
    run_ticks(30);
    CHECK_TRUE(firmware->drive(0.2, 0.0, text, sizeof text));
    run_ticks(5);
    firmware->stop("stop command");
    run_ticks(5);
    firmware->finish_telemetry();
    STRCMP_CONTAINS("link: initializing -> ok\n", file().c_str());
    STRCMP_CONTAINS("state: idle -> driving\n", file().c_str());
    STRCMP_CONTAINS("state: driving -> stopped (stop command)\n", file().c_str());
    STRCMP_CONTAINS("log: end (", file().c_str());
}

TEST(FirmwareTelemetry, AnOperatorsPoseAndGoalAreEventLines) {
    CHECK_TRUE(firmware->start_telemetry("/t.csv", true, text, sizeof text));
    firmware->set_pose(app::localization::Pose2{1.0, 2.0, 0.0});
    firmware->set_goal(4.0, 5.0);
    run_ticks(3);
    firmware->finish_telemetry();
    STRCMP_CONTAINS("pose: x=1.000 y=2.000 theta=0.00 (world m, deg) given\n", file().c_str());
    STRCMP_CONTAINS("goal: x=4.000 y=5.000 (world m)\n", file().c_str());
}

TEST(FirmwareTelemetry, ConsoleLogOffStopsTheRowsAndLogOnResumesThem) {
    CHECK_TRUE(firmware->start_telemetry("/t.csv", true, text, sizeof text));
    run_ticks(20);
    STRCMP_CONTAINS("ok: telemetry off (/t.csv: ", console("log off").c_str());
    const int rows_before = count_rows(file());
    run_ticks(50);
    LONGS_EQUAL(rows_before, count_rows(file()));
    STRCMP_EQUAL("ok: telemetry on, to /t.csv\n", console("log on").c_str());
    run_ticks(50);
    CHECK_TRUE(count_rows(file()) > rows_before);
    STRCMP_CONTAINS("log: off\n", file().c_str());
    STRCMP_CONTAINS("log: on\n", file().c_str());
}

TEST(FirmwareTelemetry, ConsoleLogOnWithoutAFileIsAnErrorAndChangesNothing) {
    STRCMP_CONTAINS("error: log on: no telemetry file", console("log on").c_str());
    CHECK_FALSE(firmware->telemetry_counters().recording);
}

TEST(FirmwareTelemetry, ConsoleLogOnWithAFileOpensIt) {
    STRCMP_EQUAL("ok: telemetry on, to /tmp/run.csv\n", console("log on /tmp/run.csv").c_str());
    STRCMP_EQUAL("/tmp/run.csv", fake::telemetry_sink::opened_path().c_str());
    STRCMP_CONTAINS("error: log on: telemetry already goes to /tmp/run.csv", console("log on /tmp/other.csv").c_str());
}

TEST(FirmwareTelemetry, AFullRingDropsRowsAndStatusCountsThem) {
    CHECK_TRUE(firmware->start_telemetry("/t.csv", true, text, sizeof text));
    fake::telemetry_sink::set_busy(true);  // a stalled disk
    run_ticks(3000);                       // 300 rows of about 95 bytes: more than the ring holds
    const fw::Firmware::TelemetryCounters counters = firmware->telemetry_counters();
    CHECK_TRUE(counters.lines_dropped > 0);
    char status[768];
    firmware->format_status(status, sizeof status);
    STRCMP_CONTAINS(("telemetry=on telemetry_dropped=" + std::to_string(counters.lines_dropped)).c_str(), status);
    fake::telemetry_sink::set_busy(false);
    run_ticks(200);
    STRCMP_CONTAINS("# dropped ", file().c_str());
    CHECK_TRUE(firmware->loop().loop_stats().overruns == 0);
}

TEST(FirmwareTelemetry, AFailingFileEndsTheRecordingAndTheLogSaysWhy) {
    CHECK_TRUE(firmware->start_telemetry("/full/t.csv", true, text, sizeof text));
    fake::telemetry_sink::fail_writes(ENOSPC);
    run_ticks(20);
    CHECK_FALSE(firmware->telemetry_counters().recording);
    (void)drv::log_flush(drv::kLogRing_bytes);
    STRCMP_CONTAINS("telemetry: writing /full/t.csv failed: No space left on device; recording stopped",
                    fake::log_sink::text().c_str());
}

TEST(FirmwareTelemetry, TheCycleObserverSeesEveryControlCycleWithoutAFile) {
    firmware->set_cycle_observer(observe, nullptr);
    run_ticks(100);
    LONGS_EQUAL(firmware->control_cycles(), g_observed);
    STRCMP_EQUAL("none", firmware->last_record().controller);
}

TEST(FirmwareTelemetry, ConsoleGridSaveWritesBothGridsAndNamesTheFiles) {
    const std::string reply = console("grid save /tmp/lab");
    STRCMP_CONTAINS("ok: grids saved: /tmp/lab_sonar.pgm /tmp/lab_sonar.yaml /tmp/lab_vision.pgm /tmp/lab_vision.yaml",
                    reply.c_str());
    CHECK_TRUE(fake::files::exists("/tmp/lab_vision.yaml"));
}

TEST(FirmwareTelemetry, ConsoleGridSaveThatCannotWriteIsAnErrorNamingTheFile) {
    fake::files::fail_path_containing("/nonexistent/", ENOENT);
    STRCMP_EQUAL("error: grid save: cannot write /nonexistent/g_sonar.pgm: No such file or directory\n",
                 console("grid save /nonexistent/g").c_str());
    LONGS_EQUAL(0, fake::files::file_count());
}
