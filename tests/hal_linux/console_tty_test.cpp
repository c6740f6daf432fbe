// The console on a tty (a second serial port), played here by a pty.
#include <CppUTest/TestHarness.h>

#include <pty.h>
#include <unistd.h>

#include <string>

#include "hal/console.hpp"

TEST_GROUP(ConsoleTty) {
    int master = -1;
    int slave = -1;
    char slave_path[128] = {};
    void setup() override { CHECK_EQUAL(0, openpty(&master, &slave, slave_path, nullptr, nullptr)); }
    void teardown() override {
        hal::console_close();
        close(slave);
        close(master);
    }
};

TEST(ConsoleTty, ReadsWhatTheTerminalTypes) {
    CHECK_TRUE(hal::console_open(slave_path).status == hal::Status::ok);
    CHECK_EQUAL(7, write(master, "status\r", 7));
    std::string got;
    char buffer[32];
    for (int attempt = 0; attempt < 200 && got.size() < 7; ++attempt) {
        const hal::IoResult r = hal::console_read(buffer, sizeof buffer);
        if (r.status == hal::Status::ok) got.append(buffer, r.bytes); else usleep(1000);
    }
    STRCMP_EQUAL("status\r", got.c_str());  // raw: the CR arrives as typed
}

TEST(ConsoleTty, WritesRepliesToTheTerminal) {
    CHECK_TRUE(hal::console_open(slave_path).status == hal::Status::ok);
    LONGS_EQUAL(9, hal::console_write("state=ok\n", 9));
    hal::console_flush();
    char buffer[32] = {};
    ssize_t n = 0;
    for (int attempt = 0; attempt < 200 && n <= 0; ++attempt) {
        n = read(master, buffer, sizeof buffer);
        if (n <= 0) usleep(1000);
    }
    STRCMP_EQUAL("state=ok\n", std::string(buffer, static_cast<size_t>(n)).c_str());
}

TEST(ConsoleTty, DropsAndCountsOutputWhenTheTerminalStallsInsteadOfBlocking) {
    CHECK_TRUE(hal::console_open(slave_path).status == hal::Status::ok);
    // Nobody reads the master: the pty fills, then the HAL's buffer fills.
    const std::string chunk(1000, 'x');
    for (int i = 0; i < 200; ++i) {
        (void)hal::console_write(chunk.data(), chunk.size());
    }
    CHECK(hal::console_dropped_bytes() > 0);
}

TEST(ConsoleTty, ReportsATtyItCannotOpen) {
    const hal::OpenResult r = hal::console_open("/dev/no-such-console");
    CHECK_TRUE(r.status == hal::Status::error);
}
