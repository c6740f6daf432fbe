// The log sink writes to a real file, appending.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "hal/log_sink.hpp"

TEST_GROUP(LogSinkFile) {
    char path[64] = "/tmp/b21r-log-XXXXXX";
    void setup() override {
        const int fd = mkstemp(path);
        CHECK(fd >= 0);
        close(fd);
    }
    void teardown() override {
        hal::log_sink_close();
        unlink(path);
    }
    std::string file_text() {
        std::ifstream in(path);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }
};

TEST(LogSinkFile, AppendsToTheFile) {
    {
        std::ofstream out(path);
        out << "earlier run\n";
    }
    CHECK_TRUE(hal::log_sink_open(path, false).status == hal::Status::ok);
    const char line[] = "[ 1.000000] I hello\n";
    const hal::IoResult r = hal::log_sink_write(line, sizeof line - 1);
    CHECK_TRUE(r.status == hal::Status::ok);
    LONGS_EQUAL(sizeof line - 1, r.bytes);
    hal::log_sink_close();
    STRCMP_EQUAL("earlier run\n[ 1.000000] I hello\n", file_text().c_str());
}

TEST(LogSinkFile, ReportsAFileItCannotCreate) {
    const hal::OpenResult r = hal::log_sink_open("/nonexistent-dir/fw.log", false);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOENT, r.os_error);
}
