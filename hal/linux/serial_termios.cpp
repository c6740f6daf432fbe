// Serial ports on termios: raw 8N1, no flow control, non-blocking (the
// settings themselves are in tty_raw.cpp). A fixed table of ports.
#include "hal/serial.hpp"
#include "tty_raw.hpp"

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

    int fd = -1;
    const OpenResult opened = linux_tty::open_raw(path, config.baud_hz, &fd);
    if (opened.status != Status::ok) {
        return opened;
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
    s.baud_in_hz = linux_tty::baud_hz_of_code(::cfgetispeed(&tio));
    s.baud_out_hz = linux_tty::baud_hz_of_code(::cfgetospeed(&tio));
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
