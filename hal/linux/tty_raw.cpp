// Opening a tty raw: see tty_raw.hpp.
//
// Why VMIN=1/VTIME=0 with O_NONBLOCK (and not the VMIN=0 of the reference
// drivers): with VMIN=0 and VTIME=0 a read with nothing waiting returns 0,
// which is indistinguishable from end-of-file after a hang-up. With VMIN=1 and
// O_NONBLOCK, "nothing yet" is EAGAIN, and 0 or EIO mean the other end is gone
// (a closed pseudo-terminal master, an unplugged USB adapter).
#include "tty_raw.hpp"

#include <cerrno>
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

namespace hal {
namespace linux_tty {
namespace {

struct BaudEntry {
    uint32_t baud_hz;
    speed_t code;
};

// The standard rates termios can set without the BOTHER extension.
constexpr BaudEntry kBaudTable[] = {
    {1200, B1200},     {2400, B2400},     {4800, B4800},     {9600, B9600},
    {19200, B19200},   {38400, B38400},   {57600, B57600},   {115200, B115200},
    {230400, B230400}, {460800, B460800}, {921600, B921600},
};

bool baud_code(uint32_t baud_hz, speed_t* code_out) {
    for (const BaudEntry& entry : kBaudTable) {
        if (entry.baud_hz == baud_hz) {
            *code_out = entry.code;
            return true;
        }
    }
    return false;
}

uint32_t baud_hz_of(speed_t code) {
    for (const BaudEntry& entry : kBaudTable) {
        if (entry.code == code) {
            return entry.baud_hz;
        }
    }
    return 0;
}

}  // namespace

uint32_t baud_hz_of_code(unsigned code) { return baud_hz_of(static_cast<speed_t>(code)); }

OpenResult open_raw(const char* path, uint32_t baud_hz, int* fd_out) {
    *fd_out = -1;
    speed_t speed = B0;
    if (!baud_code(baud_hz, &speed)) {
        return {Status::error, EINVAL};
    }
    // O_NOCTTY: the robot link must never become our controlling terminal.
    const int fd = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return {Status::error, errno};
    }
    termios tio{};
    if (::tcgetattr(fd, &tio) != 0) {
        const int error_number = errno;  // ENOTTY for a plain file
        ::close(fd);
        return {Status::error, error_number};
    }
    ::cfmakeraw(&tio);                      // no echo, no canonical mode, no signals, no translation
    tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
    tio.c_cflag |= CS8 | CREAD | CLOCAL;    // 8N1; CLOCAL: ignore modem lines
    tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);  // see the fact sheet's IXOFF quirk
    tio.c_cc[VMIN] = 1;
    tio.c_cc[VTIME] = 0;
    if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) {
        const int error_number = errno;
        ::close(fd);
        return {Status::error, error_number};
    }
    (void)::tcflush(fd, TCIOFLUSH);  // stale bytes from before we opened are not ours
    if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
        const int error_number = errno;
        ::close(fd);
        return {Status::error, error_number};
    }
    *fd_out = fd;
    return {Status::ok, 0};
}

}  // namespace linux_tty
}  // namespace hal
