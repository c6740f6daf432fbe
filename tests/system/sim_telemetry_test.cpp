// Telemetry, traces and plots from the real binaries: b21r-sim --trace (the
// contract's columns, one row per control cycle) and --out (telemetry,
// grids, three plots), tools/plots/plot_run.py on its own, and b21r-fw's
// --telemetry with `log off`, `log on` and `grid save` on its console,
// all on real files in a temp directory.
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <pty.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "support/run_command.hpp"

namespace {

const char* const kPython = "/usr/bin/python3";
const char* const kPlotScript = "tools/plots/plot_run.py";
const char* const kContractColumns = "t_s,x_m,y_m,theta_deg,v_mps,omega_radps,controller,steer_deg,target_deg";

struct TempDir {
    char path[64] = "/tmp/b21r-sysout-XXXXXX";
    TempDir() { (void)mkdtemp(path); }
    ~TempDir() { remove_tree(path); }
    std::string operator/(const std::string& name) const { return std::string(path) + "/" + name; }
    static void remove_tree(const std::string& dir) {
        DIR* d = opendir(dir.c_str());
        if (d == nullptr) return;
        while (dirent* entry = readdir(d)) {
            const std::string name = entry->d_name;
            if (name == "." || name == "..") continue;
            const std::string full = dir + "/" + name;
            struct stat info {};
            if (lstat(full.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
                remove_tree(full);
            } else {
                unlink(full.c_str());
            }
        }
        closedir(d);
        rmdir(dir.c_str());
    }
};

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream s(text);
    std::string line;
    while (std::getline(s, line)) lines.push_back(line);
    return lines;
}

std::vector<std::string> fields_of(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, ',')) fields.push_back(field);
    return fields;
}

double json_number(const std::string& text, const std::string& key) {
    return support::json_number(text, key, -1.0);
}

// A PNG: its eight-byte signature and more than a header's worth of image.
bool is_png(const std::string& path) {
    const std::string data = support::file_text(path);
    return data.size() > 10000 && data.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

support::CommandResult sim(std::vector<std::string> args, int timeout_ms = 60000) {
    args.insert(args.begin(), support::bin_path("b21r-sim"));
    return support::run_command(args, timeout_ms);
}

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

}  // namespace

TEST_GROUP(SimTelemetry){};

TEST(SimTelemetry, TheTraceHasTheContractsColumnsAndOneRowPerControlCycle) {
    TempDir dir;
    const support::CommandResult r =
        sim({"tools/worlds/empty.world", "--known-start", "--max-time", "15", "--trace", dir / "trace.csv"});
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    std::vector<std::string> rows;
    std::string header;
    for (const std::string& line : lines_of(support::file_text(dir / "trace.csv"))) {
        if (line.empty() || line[0] == '#') continue;
        if (header.empty()) {
            header = line;
        } else {
            rows.push_back(line);
        }
    }
    CHECK_EQUAL(0, header.find(kContractColumns));
    LONGS_EQUAL(static_cast<long>(json_number(r.out, "cycles")), static_cast<long>(rows.size()));
    const size_t columns = fields_of(header).size();
    double last_t = -1.0;
    for (const std::string& row : rows) {
        const std::vector<std::string> f = fields_of(row);
        LONGS_EQUAL(columns, f.size());
        CHECK_TRUE_TEXT(f[6] == "sonar" || f[6] == "vision" || f[6] == "none", row.c_str());
        const double t = std::atof(f[0].c_str());
        CHECK_TRUE_TEXT(t > last_t, row.c_str());
        last_t = t;
    }
    // The simulator's true pose: the world's start (1.5, 1.5, 45 degrees).
    const std::vector<std::string> first = fields_of(rows.front());
    DOUBLES_EQUAL(1.5, std::atof(first[1].c_str()), 1e-3);
    DOUBLES_EQUAL(1.5, std::atof(first[2].c_str()), 1e-3);
    DOUBLES_EQUAL(45.0, std::atof(first[3].c_str()), 0.01);
}

TEST(SimTelemetry, ATracePathThatCannotBeCreatedExitsOneNamingTheFlagAndTheFile) {
    const support::CommandResult r =
        sim({"tools/worlds/empty.world", "--known-start", "--trace", "/nonexistent-dir/trace.csv"});
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS("--trace /nonexistent-dir/trace.csv", r.err.c_str());
    STRCMP_CONTAINS("No such file or directory", r.err.c_str());
    STRCMP_EQUAL("", r.out.c_str());  // nothing was simulated
}

TEST(SimTelemetry, AnOutDirectoryThatCannotBeMadeExitsOneNamingIt) {
    TempDir dir;
    { std::ofstream(dir / "a-file") << "x"; }
    const support::CommandResult r = sim({"tools/worlds/empty.world", "--known-start", "--out", dir / "a-file/run"});
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS(("--out " + (dir / "a-file/run")).c_str(), r.err.c_str());
    STRCMP_CONTAINS("Not a directory", r.err.c_str());
}

TEST(SimTelemetry, OutWritesTheTelemetryTheTraceBothGridsAndThreePlots) {
    TempDir dir;
    const std::string out = dir / "run";
    const support::CommandResult r =
        sim({"tools/worlds/scenarios/one_obstacle.world", "--known-start", "--max-time", "20", "--out", out});
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    STRCMP_CONTAINS("\"result\": ", lines_of(r.out).back().c_str());  // the result line stays last
    for (const char* name : {"telemetry.csv", "trace.csv", "grid_sonar.pgm", "grid_sonar.yaml", "grid_vision.pgm",
                             "grid_vision.yaml"}) {
        CHECK_TRUE_TEXT(support::file_text(out + "/" + name).size() > 100, name);
    }
    for (const char* name : {"trajectory.png", "navigation.png", "histogram_grid.png"}) {
        CHECK_TRUE_TEXT(is_png(out + "/" + name), name);
    }
    const std::string telemetry = support::file_text(out + "/telemetry.csv");
    STRCMP_CONTAINS(kContractColumns, telemetry.c_str());
    STRCMP_CONTAINS("state: idle -> navigating", telemetry.c_str());
    STRCMP_CONTAINS("image: grid_sonar.pgm\n", support::file_text(out + "/grid_sonar.yaml").c_str());
    CHECK_EQUAL(0, support::file_text(out + "/grid_sonar.pgm").find("P5\n128 128\n255\n"));
}

TEST(SimTelemetry, ThePlotScriptTurnsAShortRunsTraceIntoThreePngs) {
    TempDir dir;
    const support::CommandResult run =
        sim({"tools/worlds/empty.world", "--known-start", "--max-time", "10", "--trace", dir / "short.csv"});
    CHECK_TRUE_TEXT(run.exit_code == 0, run.err.c_str());
    const support::CommandResult r =
        support::run_command({kPython, kPlotScript, dir / "short.csv", "--out", dir / "plots"}, 60000);
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    for (const char* name : {"trajectory.png", "navigation.png", "histogram_grid.png"}) {
        CHECK_TRUE_TEXT(is_png(dir / (std::string("plots/") + name)), name);
        STRCMP_CONTAINS(name, r.out.c_str());
    }
}

TEST(SimTelemetry, ThePlotScriptAnswersHelp) {
    const support::CommandResult r = support::run_command({kPython, kPlotScript, "--help"}, 30000);
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_CONTAINS("usage: plot_run.py", r.out.c_str());
    STRCMP_CONTAINS("Figure 5.16", r.out.c_str());
}

TEST(SimTelemetry, ThePlotScriptNamesAMissingRunAndExitsTwo) {
    const support::CommandResult r = support::run_command({kPython, kPlotScript, "/nonexistent/run"}, 30000);
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("plot_run.py: /nonexistent/run: no such file or directory", r.err.c_str());
}

TEST(SimTelemetry, ThePlotScriptNamesTheFileAndLineOfABadRow) {
    TempDir dir;
    { std::ofstream(dir / "bad.csv") << std::string(kContractColumns) + "\n0.1,1,2,3\n"; }
    const support::CommandResult r = support::run_command({kPython, kPlotScript, dir / "bad.csv"}, 30000);
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS((dir / "bad.csv:2: 4 fields, the header has 9").c_str(), r.err.c_str());
}

TEST(SimTelemetry, ThePlotScriptNamesTheFileAndLineOfAMoverWithAPathOfOnePoint) {
    TempDir dir;
    { std::ofstream(dir / "bad.world") << "world v1\nbounds 0 0 8 6\nmover circle 0.25 path 4.5 1.0 speed=0.5\n"; }
    {
        std::ofstream(dir / "run.csv") << "# world=" + (dir / "bad.world") + " seed=1\n" + kContractColumns +
                                              "\n0.000,1,3,0,0,0,none,nan,nan\n";
    }
    const support::CommandResult r = support::run_command({kPython, kPlotScript, dir / "run.csv"}, 30000);
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS((dir / "bad.world:3: cannot read 'mover'").c_str(), r.err.c_str());
}

TEST(SimTelemetry, FirmwareRecordsTelemetryAndSavesGridsFromItsConsoleIntoRealFiles) {
    TempDir dir;
    Pty link;
    const std::string csv = dir / "fw.csv";
    const support::CommandResult r = support::run_command(
        {support::bin_path("b21r-fw"), "--serial", link.path, "--camera", "none", "--telemetry", csv},
        10000, "log off\nlog on\ngrid save " + (dir / "g") + "\nstatus\nquit\n");
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
    STRCMP_CONTAINS("ok: telemetry off (", r.out.c_str());
    STRCMP_CONTAINS(("ok: telemetry on, to " + csv).c_str(), r.out.c_str());
    STRCMP_CONTAINS(("ok: grids saved: " + (dir / "g_sonar.pgm")).c_str(), r.out.c_str());
    STRCMP_CONTAINS("telemetry=on telemetry_dropped=0", r.out.c_str());
    const std::string text = support::file_text(csv);
    CHECK_EQUAL(0, text.find("# b21r telemetry v1"));
    STRCMP_CONTAINS(kContractColumns, text.c_str());
    STRCMP_CONTAINS("log: off\n", text.c_str());
    STRCMP_CONTAINS("log: on\n", text.c_str());
    STRCMP_CONTAINS("log: end (", text.c_str());
    for (const char* name : {"g_sonar.pgm", "g_sonar.yaml", "g_vision.pgm", "g_vision.yaml"}) {
        CHECK_TRUE_TEXT(support::file_text(dir / name).size() > 100, name);
    }
}

TEST(SimTelemetry, FirmwareWithATelemetryFileItCannotCreateExitsOneNamingIt) {
    Pty link;
    const support::CommandResult r = support::run_command(
        {support::bin_path("b21r-fw"), "--serial", link.path, "--camera", "none", "--telemetry", "/nonexistent-dir/t.csv"},
        10000);
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS("--telemetry: cannot open /nonexistent-dir/t.csv: No such file or directory", r.err.c_str());
}
