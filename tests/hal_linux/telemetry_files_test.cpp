// The telemetry sink and the whole-file writer on real files in a temp dir.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "hal/files.hpp"
#include "hal/telemetry_sink.hpp"
#include "support/run_command.hpp"

namespace {

bool write(const char* text) {
    const std::string s(text);
    return hal::telemetry_sink_write(s.data(), s.size()).bytes == s.size();
}

}  // namespace

TEST_GROUP(TelemetryFiles) {
    char dir[64] = "/tmp/b21r-tele-XXXXXX";
    std::string path;
    void setup() override {
        CHECK(mkdtemp(dir) != nullptr);
        path = std::string(dir) + "/t.csv";
    }
    void teardown() override {
        hal::telemetry_sink_close();
        for (const char* name : {"/t.csv", "/g.pgm"}) {
            unlink((std::string(dir) + name).c_str());
        }
        rmdir(dir);
    }
};

TEST(TelemetryFiles, ANewFileIsEmptyAndTakesTheRows) {
    bool was_empty = false;
    CHECK_TRUE(hal::telemetry_sink_open(path.c_str(), false, &was_empty).status == hal::Status::ok);
    CHECK_TRUE(was_empty);
    CHECK_TRUE(write("t_s,x_m\n0.1,2\n"));
    hal::telemetry_sink_close();
    STRCMP_EQUAL("t_s,x_m\n0.1,2\n", support::file_text(path).c_str());
}

TEST(TelemetryFiles, AppendingKeepsTheEarlierRunAndSaysTheFileWasNotEmpty) {
    bool was_empty = true;
    CHECK_TRUE(hal::telemetry_sink_open(path.c_str(), false, &was_empty).status == hal::Status::ok);
    CHECK_TRUE(write("run 1\n"));
    CHECK_TRUE(hal::telemetry_sink_open(path.c_str(), false, &was_empty).status == hal::Status::ok);
    CHECK_FALSE(was_empty);
    CHECK_TRUE(write("run 2\n"));
    hal::telemetry_sink_close();
    STRCMP_EQUAL("run 1\nrun 2\n", support::file_text(path).c_str());
}

TEST(TelemetryFiles, TruncatingEmptiesTheFileFirst) {
    bool was_empty = false;
    (void)hal::telemetry_sink_open(path.c_str(), false, &was_empty);
    CHECK_TRUE(write("old\n"));
    CHECK_TRUE(hal::telemetry_sink_open(path.c_str(), true, &was_empty).status == hal::Status::ok);
    CHECK_TRUE(was_empty);
    CHECK_TRUE(write("new\n"));
    hal::telemetry_sink_close();
    STRCMP_EQUAL("new\n", support::file_text(path).c_str());
}

TEST(TelemetryFiles, AFileInAMissingDirectoryIsAnErrorWithItsErrno) {
    bool was_empty = false;
    const hal::OpenResult r = hal::telemetry_sink_open("/nonexistent-dir/t.csv", false, &was_empty);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOENT, r.os_error);
    CHECK_FALSE(hal::telemetry_sink_is_open());
}

TEST(TelemetryFiles, ADirectoryIsNotATelemetryFile) {
    bool was_empty = false;
    const hal::OpenResult r = hal::telemetry_sink_open(dir, false, &was_empty);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(EISDIR, r.os_error);
}

TEST(TelemetryFiles, WritingWithoutAnOpenFileIsAnError) {
    const hal::IoResult r = hal::telemetry_sink_write("x", 1);
    CHECK_TRUE(r.status == hal::Status::error);
}

TEST(TelemetryFiles, AWholeFileIsWrittenAndReplacedAtOnce) {
    const std::string file = std::string(dir) + "/g.pgm";
    CHECK_TRUE(hal::file_write_whole(file.c_str(), "first version", 13).status == hal::Status::ok);
    CHECK_TRUE(hal::file_write_whole(file.c_str(), "P5", 2).status == hal::Status::ok);
    STRCMP_EQUAL("P5", support::file_text(file).c_str());
    struct stat info {};
    CHECK_EQUAL(0, stat(file.c_str(), &info));
    const mode_t mask = umask(0);
    umask(mask);
    LONGS_EQUAL(0644 & ~mask, info.st_mode & 0777);
}

TEST(TelemetryFiles, AWholeFileThatCannotBeCreatedIsAnErrorWithItsErrno) {
    const hal::OpenResult r = hal::file_write_whole("/nonexistent-dir/g.pgm", "x", 1);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOENT, r.os_error);
}

TEST(TelemetryFiles, RemoveDeletesAFile) {
    const std::string file = std::string(dir) + "/g.pgm";
    (void)hal::file_write_whole(file.c_str(), "x", 1);
    hal::file_remove(file.c_str());
    CHECK_TRUE(access(file.c_str(), F_OK) != 0);
}
