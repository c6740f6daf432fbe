// The termios serial HAL against a real pseudo-terminal pair (openpty): the
// HAL opens the slave side as it would /dev/ttyR0; the test plays the rFLEX
// on the master side.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <string>

#include "hal/serial.hpp"

TEST_GROUP(SerialPty) {
    int master = -1;
    int slave = -1;
    char slave_path[128] = {};
    hal::SerialPort port = hal::kNoSerialPort;

    void setup() override {
        termios cooked{};
        cfmakeraw(&cooked);
        cooked.c_lflag |= ICANON | ECHO;  // start from settings the HAL must undo
        cooked.c_iflag |= IXON | IXOFF | ICRNL;
        cooked.c_oflag |= OPOST;
        CHECK_EQUAL(0, openpty(&master, &slave, slave_path, &cooked, nullptr));
    }
    void teardown() override {
        hal::serial_close(port);
        if (slave >= 0) close(slave);
        if (master >= 0) close(master);
    }
    void open_port() {
        const hal::OpenResult r = hal::serial_open(slave_path, hal::SerialConfig{}, &port);
        CHECK_TRUE(r.status == hal::Status::ok);
    }
    // Reads from the port until `wanted` bytes arrived (bounded retries).
    std::string read_port(size_t wanted) {
        std::string got;
        uint8_t buffer[256];
        for (int attempt = 0; attempt < 200 && got.size() < wanted; ++attempt) {
            const hal::IoResult r = hal::serial_read(port, buffer, sizeof buffer);
            if (r.status == hal::Status::ok) {
                got.append(reinterpret_cast<char*>(buffer), r.bytes);
            } else {
                usleep(1000);
            }
        }
        return got;
    }
};

TEST(SerialPty, OpensRaw8N1At115200WithoutFlowControl) {
    open_port();
    hal::SerialSettings settings{};
    CHECK_TRUE(hal::serial_settings(port, &settings) == hal::Status::ok);
    LONGS_EQUAL(115200, settings.baud_in_hz);
    LONGS_EQUAL(115200, settings.baud_out_hz);
    LONGS_EQUAL(8, settings.data_bits);
    CHECK_TRUE(settings.parity == hal::Parity::none);
    LONGS_EQUAL(1, settings.stop_bits);
    CHECK_FALSE(settings.hardware_flow_control);
    CHECK_FALSE(settings.software_flow_control);
    CHECK_TRUE(settings.raw);
}

TEST(SerialPty, AppliesTheSettingsToTheDeviceItself) {
    open_port();
    // Read back through a descriptor of our own, not through the HAL.
    termios tio{};
    CHECK_EQUAL(0, tcgetattr(slave, &tio));
    CHECK_EQUAL(B115200, cfgetispeed(&tio));
    CHECK_EQUAL(B115200, cfgetospeed(&tio));
    CHECK_EQUAL(CS8, tio.c_cflag & CSIZE);
    CHECK_EQUAL(0, tio.c_cflag & (PARENB | CSTOPB | CRTSCTS));
    CHECK_EQUAL(0, tio.c_iflag & (IXON | IXOFF | IXANY | ICRNL));
    CHECK_EQUAL(0, tio.c_lflag & (ICANON | ECHO | ISIG | IEXTEN));
    CHECK_EQUAL(0, tio.c_oflag & OPOST);
}

TEST(SerialPty, HonoursAnotherStandardBaudRate) {
    hal::SerialConfig config;
    config.baud_hz = 9600;
    CHECK_TRUE(hal::serial_open(slave_path, config, &port).status == hal::Status::ok);
    hal::SerialSettings settings{};
    CHECK_TRUE(hal::serial_settings(port, &settings) == hal::Status::ok);
    LONGS_EQUAL(9600, settings.baud_out_hz);
}

TEST(SerialPty, RefusesANonStandardBaudRate) {
    hal::SerialConfig config;
    config.baud_hz = 123456;
    const hal::OpenResult r = hal::serial_open(slave_path, config, &port);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(EINVAL, r.os_error);
}

TEST(SerialPty, ReportsAMissingDeviceWithTheSystemsReason) {
    const hal::OpenResult r = hal::serial_open("/dev/no-such-b21r-tty", hal::SerialConfig{}, &port);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOENT, r.os_error);
    STRCMP_EQUAL("No such file or directory", hal::os_error_text(r.os_error));
}

TEST(SerialPty, RefusesAFileThatIsNotATerminal) {
    const hal::OpenResult r = hal::serial_open("/dev/null", hal::SerialConfig{}, &port);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOTTY, r.os_error);
}

TEST(SerialPty, ReceivesBytesSentByTheOtherEnd) {
    open_port();
    // Every byte value, 0x1B (ESC), 0x11/0x13 (XON/XOFF), CR and LF included:
    // a raw port passes them all untouched.
    std::string sent;
    for (int i = 0; i < 256; ++i) sent.push_back(static_cast<char>(i));
    CHECK_EQUAL(256, write(master, sent.data(), sent.size()));
    const std::string got = read_port(sent.size());
    CHECK_EQUAL(sent.size(), got.size());
    CHECK_TRUE(sent == got);
}

TEST(SerialPty, SendsBytesToTheOtherEnd) {
    open_port();
    const uint8_t frame[] = {0x1B, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1B, 0x03, '\r', '\n'};
    const hal::IoResult r = hal::serial_write(port, frame, sizeof frame);
    CHECK_TRUE(r.status == hal::Status::ok);
    LONGS_EQUAL(sizeof frame, r.bytes);
    uint8_t got[sizeof frame] = {};
    size_t received = 0;
    for (int attempt = 0; attempt < 200 && received < sizeof frame; ++attempt) {
        const ssize_t n = read(master, got + received, sizeof frame - received);
        if (n > 0) received += static_cast<size_t>(n); else usleep(1000);
    }
    LONGS_EQUAL(sizeof frame, received);
    MEMCMP_EQUAL(frame, got, sizeof frame);
}

TEST(SerialPty, ReportsWouldBlockWhenNothingHasArrived) {
    open_port();
    uint8_t buffer[16];
    const hal::IoResult r = hal::serial_read(port, buffer, sizeof buffer);
    CHECK_TRUE(r.status == hal::Status::would_block);
    LONGS_EQUAL(0, r.bytes);
}

TEST(SerialPty, ReportsHangUpWhenTheOtherEndCloses) {
    open_port();
    close(slave);  // our own descriptor of the slave, not the HAL's
    slave = -1;
    close(master);
    master = -1;
    uint8_t buffer[16];
    const hal::IoResult r = hal::serial_read(port, buffer, sizeof buffer);
    CHECK_TRUE(r.status == hal::Status::hang_up);
}

TEST(SerialPty, ReportsHangUpWhenWritingAfterTheOtherEndClosed) {
    open_port();
    close(slave);
    slave = -1;
    close(master);
    master = -1;
    const uint8_t byte = 0x55;
    CHECK_TRUE(hal::serial_write(port, &byte, 1).status == hal::Status::hang_up);
}

TEST(SerialPty, ReportsWouldBlockWhenTheOutputQueueIsFull) {
    open_port();
    // Nobody reads the master: the pty's buffer fills and the HAL must not block.
    uint8_t block[4096] = {};
    bool saw_would_block = false;
    for (int i = 0; i < 1000 && !saw_would_block; ++i) {
        const hal::IoResult r = hal::serial_write(port, block, sizeof block);
        CHECK_TRUE(r.status == hal::Status::ok || r.status == hal::Status::would_block);
        saw_would_block = r.status == hal::Status::would_block;
    }
    CHECK_TRUE(saw_would_block);
}

TEST(SerialPty, RejectsIoOnAPortThatIsNotOpen) {
    uint8_t buffer[4];
    const hal::IoResult r = hal::serial_read(hal::kNoSerialPort, buffer, sizeof buffer);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(EBADF, r.os_error);
}

TEST(SerialPty, HoldsUpToTheFixedNumberOfPortsAtOnce) {
    hal::SerialPort ports[hal::kMaxSerialPorts];
    for (auto& p : ports) {
        CHECK_TRUE(hal::serial_open(slave_path, hal::SerialConfig{}, &p).status == hal::Status::ok);
    }
    hal::SerialPort extra = hal::kNoSerialPort;
    const hal::OpenResult r = hal::serial_open(slave_path, hal::SerialConfig{}, &extra);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(EMFILE, r.os_error);
    for (auto& p : ports) hal::serial_close(p);
}
