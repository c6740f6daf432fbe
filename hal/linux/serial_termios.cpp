// Serial ports on termios: raw 8N1, no flow control, non-blocking.
//
// Why VMIN=1/VTIME=0 with O_NONBLOCK (and not the VMIN=0 of the reference
// drivers): with VMIN=0 and VTIME=0 a read with nothing waiting returns 0,
// which is indistinguishable from end-of-file after a hang-up. With VMIN=1 and
// O_NONBLOCK, "nothing yet" is EAGAIN, and 0 or EIO mean the other end is gone
// (a closed pseudo-terminal master, an unplugged USB adapter).
#include "hal/serial.hpp"

#include <cerrno>
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

namespace hal {
namespace {

struct PortSlot {
    int fd;  // -1: free
};

PortSlot g_ports[kMaxSerialPorts] = {{-1}, {-1}, {-1}, {-1}};
static_assert(kMaxSerialPorts == 4, "initialiser above lists every slot");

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

int fd_of(SerialPort port) {
    if (port.index < 0 || port.index >= kMaxSerialPorts) {
        return -1;
    }
    return g_ports[port.index].fd;
}

// EIO and ENXIO/ENODEV are what a vanished device gives.
bool is_hang_up_errno(int error_number) {
    return error_number == EIO || error_number == ENXIO || error_number == ENODEV;
}

}  // namespace

OpenResult serial_open(const char* path, const SerialConfig& config, SerialPort* port_out) {
    *port_out = kNoSerialPort;
    speed_t speed = B0;
    if (!baud_code(config.baud_hz, &speed)) {
        return {Status::error, EINVAL};
    }
    int slot = -1;
    for (int i = 0; i < kMaxSerialPorts; ++i) {
        if (g_ports[i].fd < 0) {
            slot = i;
            break;
        }
    }
    if (slot < 0) {
        return {Status::error, EMFILE};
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
    g_ports[slot].fd = fd;
    port_out->index = static_cast<int8_t>(slot);
    return {Status::ok, 0};
}

IoResult serial_read(SerialPort port, uint8_t* dst, size_t max_bytes) {
    const int fd = fd_of(port);
    if (fd < 0) {
        return {Status::error, 0, EBADF};
    }
    if (max_bytes == 0) {
        return {Status::ok, 0, 0};
    }
    const ssize_t n = ::read(fd, dst, max_bytes);
    if (n > 0) {
        return {Status::ok, static_cast<size_t>(n), 0};
    }
    if (n == 0) {
        return {Status::hang_up, 0, 0};  // end of file: see the note at the top
    }
    const int error_number = errno;
    if (error_number == EAGAIN || error_number == EINTR) {
        return {Status::would_block, 0, 0};
    }
    if (is_hang_up_errno(error_number)) {
        return {Status::hang_up, 0, error_number};
    }
    return {Status::error, 0, error_number};
}

IoResult serial_write(SerialPort port, const uint8_t* src, size_t bytes) {
    const int fd = fd_of(port);
    if (fd < 0) {
        return {Status::error, 0, EBADF};
    }
    if (bytes == 0) {
        return {Status::ok, 0, 0};
    }
    const ssize_t n = ::write(fd, src, bytes);
    if (n >= 0) {
        return {Status::ok, static_cast<size_t>(n), 0};
    }
    const int error_number = errno;
    if (error_number == EAGAIN || error_number == EINTR) {
        return {Status::would_block, 0, 0};
    }
    if (is_hang_up_errno(error_number)) {
        return {Status::hang_up, 0, error_number};
    }
    return {Status::error, 0, error_number};
}

Status serial_settings(SerialPort port, SerialSettings* settings_out) {
    const int fd = fd_of(port);
    termios tio{};
    if (fd < 0 || ::tcgetattr(fd, &tio) != 0) {
        return Status::error;
    }
    SerialSettings s{};
    s.baud_in_hz = baud_hz_of(::cfgetispeed(&tio));
    s.baud_out_hz = baud_hz_of(::cfgetospeed(&tio));
    switch (tio.c_cflag & CSIZE) {
        case CS5: s.data_bits = 5; break;
        case CS6: s.data_bits = 6; break;
        case CS7: s.data_bits = 7; break;
        default: s.data_bits = 8; break;
    }
    if ((tio.c_cflag & PARENB) == 0) {
        s.parity = Parity::none;
    } else {
        s.parity = (tio.c_cflag & PARODD) != 0 ? Parity::odd : Parity::even;
    }
    s.stop_bits = (tio.c_cflag & CSTOPB) != 0 ? 2 : 1;
    s.hardware_flow_control = (tio.c_cflag & CRTSCTS) != 0;
    s.software_flow_control = (tio.c_iflag & (IXON | IXOFF | IXANY)) != 0;
    const bool no_line_discipline = (tio.c_lflag & (ICANON | ECHO | ECHONL | ISIG | IEXTEN)) == 0;
    const bool no_input_mangling = (tio.c_iflag & (ICRNL | INLCR | IGNCR | ISTRIP | BRKINT | PARMRK)) == 0;
    const bool no_output_mangling = (tio.c_oflag & OPOST) == 0;
    s.raw = no_line_discipline && no_input_mangling && no_output_mangling;
    *settings_out = s;
    return Status::ok;
}

void serial_close(SerialPort port) {
    const int fd = fd_of(port);
    if (fd < 0) {
        return;
    }
    (void)::close(fd);
    g_ports[port.index].fd = -1;
}

}  // namespace hal
