// Recording and replay end to end (issue 7, item 5): a run recorded by
// b21r-sim (and by the real b21r-fw against b21r-robot on a pty) replays
// through b21r-replay to the same trajectory bit for bit, with every output
// byte the same; a recording altered on purpose replays to a divergence
// that names where; a damaged or truncated file is an input-file error
// naming the file and the offset.
#include <CppUTest/TestHarness.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "hal/recording_format.hpp"
#include "support/child_process.hpp"
#include "support/run_command.hpp"

using hal::recording::Kind;
using hal::recording::ReadStatus;
using hal::recording::Record;

namespace {

double json_number(const std::string& text, const std::string& key) {
    return support::json_number(text, key, -1.0);
}

std::string read_file(const std::string& path) {
    std::string text;
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) {
        return text;
    }
    char buffer[65536];
    size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) {
        text.append(buffer, n);
    }
    std::fclose(file);
    return text;
}

void write_file(const std::string& path, const std::string& bytes) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    CHECK_TRUE(file != nullptr);
    CHECK_EQUAL(bytes.size(), std::fwrite(bytes.data(), 1, bytes.size(), file));
    std::fclose(file);
}

// One record as the test edits it.
struct Item {
    Kind kind;
    uint64_t fields[hal::recording::kMaxFields];
    std::string blob;
};

struct Decoded {
    std::string header;
    std::vector<Item> items;
};

struct MemorySource {
    const std::string* bytes;
    size_t at;
    static bool read(void* context, uint8_t* dst, size_t max, size_t* got) {
        auto& source = *static_cast<MemorySource*>(context);
        const size_t n = std::min(max, source.bytes->size() - source.at);
        std::memcpy(dst, source.bytes->data() + source.at, n);
        source.at += n;
        *got = n;
        return true;
    }
};

bool append_to(void* context, const uint8_t* bytes, size_t length) {
    static_cast<std::string*>(context)->append(reinterpret_cast<const char*>(bytes), length);
    return true;
}

// The whole recording, record by record, with the format's own reader.
Decoded decode(const std::string& file) {
    Decoded decoded;
    MemorySource source{&file, 0};
    std::vector<uint8_t> chunk(hal::recording::kMaxChunk_bytes);
    hal::recording::Reader reader;
    reader.begin("recording", chunk.data(), chunk.size(), MemorySource::read, &source);
    std::vector<char> text(hal::recording::kMaxHeaderText_bytes + 1);
    size_t text_bytes = 0;
    CHECK_TRUE_TEXT(reader.read_header(text.data(), text.size(), &text_bytes) == ReadStatus::ok, reader.message());
    decoded.header.assign(text.data(), text_bytes);
    Record r{};
    ReadStatus status = ReadStatus::ok;
    while ((status = reader.next(&r)) == ReadStatus::ok || status == ReadStatus::ended) {
        Item item{r.kind, {}, std::string(reinterpret_cast<const char*>(r.blob), r.blob_bytes)};
        std::memcpy(item.fields, r.fields, sizeof item.fields);
        decoded.items.push_back(item);
        if (status == ReadStatus::ended) {
            break;
        }
    }
    CHECK_TRUE_TEXT(status == ReadStatus::ended, reader.message());
    return decoded;
}

// Written again with the format's own writer: a consistent file, checksums
// and all, that says what the edited records say.
std::string encode(const Decoded& decoded) {
    std::string file;
    std::vector<uint8_t> buffer(16384);
    hal::recording::Writer writer;
    writer.begin(buffer.data(), buffer.size(), append_to, &file);
    CHECK_TRUE(writer.write_header(decoded.header.data(), decoded.header.size()));
    for (const Item& item : decoded.items) {
        CHECK_TRUE(writer.append(item.kind, item.fields, static_cast<size_t>(hal::recording::field_count(item.kind)),
                                 reinterpret_cast<const uint8_t*>(item.blob.data()), item.blob.size()));
    }
    CHECK_TRUE(writer.flush());
    return file;
}

// The clock's reading at each record (the last clock_now before it).
std::vector<uint64_t> times_of(const Decoded& decoded) {
    std::vector<uint64_t> times;
    uint64_t now = 0;
    for (const Item& item : decoded.items) {
        if (item.kind == Kind::clock_now) {
            now = item.fields[0];
        }
        times.push_back(now);
    }
    return times;
}

support::CommandResult replay(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {support::bin_path("b21r-replay")};
    argv.insert(argv.end(), args.begin(), args.end());
    return support::run_command(argv, 60000);
}

support::CommandResult record_sim(const std::string& recording, const std::string& max_time_s) {
    return support::run_command({support::bin_path("b21r-sim"), "tools/worlds/scenarios/one_obstacle.world",
                                 "--known-start", "--max-time", max_time_s, "--record", recording},
                                60000);
}

size_t count_lines(const std::string& text) {
    size_t n = 0;
    for (char c : text) {
        n += c == '\n' ? 1u : 0u;
    }
    return n;
}

}  // namespace

TEST_GROUP(Replay) {
    std::string dir;
    void setup() override {
        char pattern[] = "/tmp/b21r-replay-XXXXXX";
        const char* made = mkdtemp(pattern);
        CHECK_TRUE(made != nullptr);
        dir = made;
    }
    void teardown() override { (void)support::run_command({"/bin/rm", "-rf", dir}); }
    std::string path(const std::string& name) const { return dir + "/" + name; }
};

TEST(Replay, ASimulatedRunReplaysToTheSameTrajectoryBitForBit) {
    const support::CommandResult sim = record_sim(path("run.rec"), "20");
    CHECK_TRUE_TEXT(sim.exited && sim.exit_code == 0, sim.err.c_str());
    const double cycles = json_number(sim.out, "cycles");
    CHECK_TRUE_TEXT(cycles >= 100, sim.out.c_str());  // ten seconds of driving at least

    const support::CommandResult r =
        replay({path("run.rec"), "--trajectory", path("replayed.csv"), "--recorded-trajectory", path("recorded.csv")});
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, (r.out + r.err).c_str());
    STRCMP_CONTAINS("\"result\": \"identical\"", r.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "divergences"), 0.0);
    DOUBLES_EQUAL(cycles, json_number(r.out, "cycles"), 0.0);
    DOUBLES_EQUAL(cycles, json_number(r.out, "checkpoints_compared"), 0.0);
    CHECK_TRUE(json_number(r.out, "serial_bytes_compared") > 1000);
    CHECK_TRUE(json_number(r.out, "frames") > 250);  // 30 frames a second for ten seconds and more

    // The two trajectories, the pose estimate and the commanded velocities
    // of every control cycle printed with every digit, are the same text.
    const std::string recorded = read_file(path("recorded.csv"));
    const std::string replayed = read_file(path("replayed.csv"));
    LONGS_EQUAL(static_cast<long>(cycles) + 1, count_lines(recorded));  // and the CSV header
    CHECK_TRUE(recorded == replayed);
    CHECK_TRUE(recorded.find(",0.09") != std::string::npos);  // it drove (0.09 m/s on the way up to its cruise)
}

TEST(Replay, TwoRecordingsOfTheSameSimulatedRunAreTheSameFile) {
    // No wall-clock time or address gets into a recording of a simulated run
    // (the same command line, so the same header too).
    CHECK_EQUAL(0, record_sim(path("run.rec"), "5").exit_code);
    const std::string first = read_file(path("run.rec"));
    CHECK_EQUAL(0, record_sim(path("run.rec"), "5").exit_code);
    CHECK_TRUE(first.size() > 100000);
    CHECK_TRUE(first == read_file(path("run.rec")));
}

TEST(Replay, AChangedOutputByteIsReportedWithItsOffsetAndBothValues) {
    CHECK_EQUAL(0, record_sim(path("run.rec"), "5").exit_code);
    Decoded decoded = decode(read_file(path("run.rec")));
    const std::vector<uint64_t> times = times_of(decoded);
    // The first velocity frame the firmware wrote after 2 s: its sixth byte,
    // as if the firmware had then written another.
    uint64_t offset = 0;
    size_t changed = 0;
    for (size_t i = 0; i < decoded.items.size(); ++i) {
        Item& item = decoded.items[i];
        if (item.kind != Kind::serial_write) {
            continue;
        }
        if (times[i] >= 2000000 + times[0] && item.blob.size() > 8) {
            changed = i;
            break;
        }
        offset += item.fields[2];  // bytes the port took
    }
    CHECK_TRUE(changed > 0);
    const auto original = static_cast<uint8_t>(decoded.items[changed].blob[5]);
    decoded.items[changed].blob[5] = static_cast<char>(original ^ 0x01);
    write_file(path("changed.rec"), encode(decoded));

    const support::CommandResult r = replay({path("changed.rec")});
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 3, (r.out + r.err).c_str());
    STRCMP_CONTAINS("\"result\": \"diverged\"", r.out.c_str());
    char expected[128];
    std::snprintf(expected, sizeof expected, "rFLEX output byte %llu: recorded 0x%02x, replayed 0x%02x",
                  static_cast<unsigned long long>(offset + 5), original ^ 0x01, original);
    STRCMP_CONTAINS(expected, r.out.c_str());
    STRCMP_CONTAINS(expected, r.err.c_str());
    char record[64];
    std::snprintf(record, sizeof record, "\"record\": %zu,", changed);
    STRCMP_CONTAINS(record, r.out.c_str());
}

TEST(Replay, RflexBytesRemovedFromTheRecordingMakeTheTrajectoryDiverge) {
    CHECK_EQUAL(0, record_sim(path("run.rec"), "5").exit_code);
    Decoded decoded = decode(read_file(path("run.rec")));
    const std::vector<uint64_t> times = times_of(decoded);
    // The robot's reports that arrived in one read after 3 s never arrive.
    size_t removed = 0;
    for (size_t i = 0; i < decoded.items.size(); ++i) {
        Item& item = decoded.items[i];
        if (item.kind == Kind::serial_read && !item.blob.empty() && times[i] >= 3000000 + times[0]) {
            item.blob.clear();
            item.fields[2] = 1;  // would_block
            removed = i;
            break;
        }
    }
    CHECK_TRUE(removed > 0);
    write_file(path("changed.rec"), encode(decoded));

    const support::CommandResult r = replay({path("changed.rec")});
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 3, (r.out + r.err).c_str());
    STRCMP_CONTAINS("\"result\": \"diverged\"", r.out.c_str());
    CHECK_TRUE(json_number(r.out, "divergences") >= 1);
    // Where it shows: at or after the bytes went missing.
    CHECK_TRUE_TEXT(json_number(r.out, "record") > static_cast<double>(removed), r.out.c_str());
}

TEST(Replay, ATruncatedRecordingIsAnInputErrorNamingTheFileAndTheOffset) {
    CHECK_EQUAL(0, record_sim(path("run.rec"), "5").exit_code);
    std::string file = read_file(path("run.rec"));
    file.resize(file.size() / 2);
    write_file(path("cut.rec"), file);
    const support::CommandResult r = replay({path("cut.rec")});
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 2, (r.out + r.err).c_str());
    STRCMP_CONTAINS((path("cut.rec") + ": offset ").c_str(), r.err.c_str());
    STRCMP_CONTAINS("truncated chunk", r.err.c_str());
    STRCMP_CONTAINS("\"result\": \"bad_recording\"", r.out.c_str());
    DOUBLES_EQUAL(0.0, json_number(r.out, "divergences"), 0.0);  // identical as far as it goes
}

TEST(Replay, HelpPrintsUsageAndExitsZero) {
    const support::CommandResult r = replay({"--help"});
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_CONTAINS("usage: b21r-replay FILE", r.out.c_str());
}

TEST(Replay, NoFileIsAUsageError) {
    const support::CommandResult r = replay({});
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("missing FILE", r.err.c_str());
}

TEST(Replay, AnUnknownFlagExitsTwoNamingIt) {
    const support::CommandResult r = replay({"run.rec", "--trajectroy", "x.csv"});
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("'--trajectroy'", r.err.c_str());
}

TEST(Replay, AMissingFileExitsOneNamingItAndTheReason) {
    const support::CommandResult r = replay({path("nothing.rec")});
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS((path("nothing.rec") + ": No such file or directory").c_str(), r.err.c_str());
}

TEST(Replay, AFileThatIsNotARecordingExitsTwoAtOffsetZero) {
    write_file(path("world.rec"), read_file("tools/worlds/empty.world"));
    const support::CommandResult r = replay({path("world.rec")});
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS((path("world.rec") + ": offset 0: not a B21r recording").c_str(), r.err.c_str());
}

TEST(Replay, TheSimulatorNamesARecordingItCannotWrite) {
    const support::CommandResult r = record_sim("/nonexistent-dir/run.rec", "1");
    LONGS_EQUAL(1, r.exit_code);
    STRCMP_CONTAINS("cannot write the recording /nonexistent-dir/run.rec: No such file or directory", r.err.c_str());
}

// The real firmware on the Linux HAL against the simulated robot on a pty,
// in real time, driven from its console on a second pty: the recording of
// that run replays identically too.
TEST(Replay, TheRealFirmwareAgainstTheSimulatedRobotReplaysIdentically) {
    support::ChildProcess robot;
    CHECK_TRUE(robot.start({support::bin_path("b21r-robot"), "tools/worlds/empty.world"}));
    std::string robot_pty;
    CHECK_TRUE(robot.read_line(&robot_pty, 5000));
    int master = -1;
    int slave = -1;
    char console[128] = {};
    CHECK_EQUAL(0, openpty(&master, &slave, console, nullptr, nullptr));

    support::ChildProcess firmware;
    CHECK_TRUE(firmware.start({support::bin_path("b21r-fw"), "--serial", robot_pty, "--camera", "none", "--console",
                               console, "--record", path("fw.rec")},
                              path("fw.err")));
    usleep(1000000);  // the link comes up within a few hundred milliseconds
    const char drive[] = "drive 0.2 0.3\r";
    CHECK_EQUAL(static_cast<ssize_t>(sizeof drive - 1), write(master, drive, sizeof drive - 1));
    usleep(1500000);
    const char status[] = "status\r";
    CHECK_EQUAL(static_cast<ssize_t>(sizeof status - 1), write(master, status, sizeof status - 1));
    usleep(300000);
    LONGS_EQUAL(0, firmware.stop(SIGTERM, 5000));  // stops, brakes and closes the recording
    (void)robot.stop(SIGTERM, 5000);
    close(slave);
    close(master);

    const support::CommandResult r = replay({path("fw.rec"), "--trajectory", path("fw.csv")});
    CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, (r.out + r.err + read_file(path("fw.err"))).c_str());
    STRCMP_CONTAINS("\"program\": \"b21r-fw\"", r.out.c_str());
    STRCMP_CONTAINS("\"result\": \"identical\"", r.out.c_str());
    CHECK_TRUE(json_number(r.out, "serial_bytes_read") > 500);   // the robot's odometry and sonar streams
    CHECK_TRUE(json_number(r.out, "console_bytes_compared") > 50);  // the replies to drive and status
    CHECK_TRUE(json_number(r.out, "checkpoints_compared") >= 20);
    // It drove: the commanded 0.2 m/s is in the trajectory, and the pose moved.
    const std::string trajectory = read_file(path("fw.csv"));
    STRCMP_CONTAINS(",0.20000000000000001,0.29999999999999999", trajectory.c_str());
    CHECK_TRUE(json_number(r.out, "x_m") != 0.0);
}
