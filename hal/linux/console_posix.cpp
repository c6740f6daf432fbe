// The operator console on stdin/stdout or on a tty, never blocking.
//
// stdio: stdin and stdout are shared with the shell that started us, so their
// O_NONBLOCK flags are left alone (setting them would leak into the shell
// after exit); instead every transfer is guarded by a zero-timeout poll().
// A tty path is opened like a serial port (raw, 115200 8N1, tty_raw.cpp),
// which is what picocom, minicom and screen expect on a second serial port.
// It does not go through hal::serial_*, so a build whose serial port is
// simulated (b21r-sim) still has a real console.
#include "hal/console.hpp"
#include "tty_raw.hpp"

#include <cerrno>
#include <cstring>
#include <poll.h>
#include <unistd.h>

namespace hal {
namespace {

// Enough for the longest reply (`params`, about 4 KiB) several times over
// while a slow terminal catches up.
constexpr size_t kOutputBuffer_bytes = 16384;

struct Console {
    bool open;
    bool input_closed;
    int read_fd;
    int write_fd;
    bool is_tty;  // the descriptors are a tty we opened (and close)
    char out[kOutputBuffer_bytes];
    size_t out_head;  // next byte to send
    size_t out_len;   // bytes waiting
    uint32_t dropped_bytes;
};

Console g_console{false, false, -1, -1, false, {}, 0, 0, 0};

bool ready(int fd, short events) {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, 0);
    return n > 0 && (p.revents & (events | POLLHUP | POLLERR)) != 0;
}

// Sends as much buffered output as the device takes now.
void drain() {
    // Bounded: at most two contiguous runs of the ring per call.
    for (int run = 0; run < 2 && g_console.out_len > 0; ++run) {
        const size_t contiguous = kOutputBuffer_bytes - g_console.out_head;
        const size_t chunk = g_console.out_len < contiguous ? g_console.out_len : contiguous;
        if (!ready(g_console.write_fd, POLLOUT)) {
            return;
        }
        const ssize_t n = ::write(g_console.write_fd, g_console.out + g_console.out_head, chunk);
        if (n <= 0) {
            return;
        }
        const auto sent = static_cast<size_t>(n);
        g_console.out_head = (g_console.out_head + sent) % kOutputBuffer_bytes;
        g_console.out_len -= sent;
        if (sent < chunk) {
            return;
        }
    }
}

}  // namespace

OpenResult console_open(const char* spec) {
    console_close();
    g_console = Console{false, false, -1, -1, false, {}, 0, 0, 0};
    if (std::strcmp(spec, "stdio") == 0) {
        g_console.read_fd = STDIN_FILENO;
        g_console.write_fd = STDOUT_FILENO;
    } else {
        constexpr uint32_t kConsoleBaud_hz = 115200;  // what terminal programs default to
        int fd = -1;
        const OpenResult r = linux_tty::open_raw(spec, kConsoleBaud_hz, &fd);
        if (r.status != Status::ok) {
            return r;
        }
        g_console.read_fd = fd;
        g_console.write_fd = fd;
        g_console.is_tty = true;
    }
    g_console.open = true;
    return {Status::ok, 0};
}

IoResult console_read(char* dst, size_t max_bytes) {
    if (!g_console.open) {
        return {Status::error, 0, EBADF};
    }
    if (g_console.input_closed) {
        return {Status::hang_up, 0, 0};
    }
    if (!ready(g_console.read_fd, POLLIN)) {
        return {Status::would_block, 0, 0};
    }
    const ssize_t n = ::read(g_console.read_fd, dst, max_bytes);
    if (n > 0) {
        return {Status::ok, static_cast<size_t>(n), 0};
    }
    const int error_number = n < 0 ? errno : 0;
    if (n < 0 && (error_number == EAGAIN || error_number == EINTR)) {
        return {Status::would_block, 0, 0};
    }
    if (n == 0 || error_number == EIO) {
        g_console.input_closed = true;  // end of input (stdin closed, the tty hung up): nothing more will come
        return {Status::hang_up, 0, error_number};
    }
    return {Status::error, 0, error_number};
}

size_t console_write(const char* src, size_t bytes) {
    if (!g_console.open) {
        return 0;
    }
    size_t accepted = 0;
    while (accepted < bytes && g_console.out_len < kOutputBuffer_bytes) {
        const size_t tail = (g_console.out_head + g_console.out_len) % kOutputBuffer_bytes;
        g_console.out[tail] = src[accepted];
        ++g_console.out_len;
        ++accepted;
    }
    g_console.dropped_bytes += static_cast<uint32_t>(bytes - accepted);
    drain();
    return accepted;
}

void console_flush() {
    if (g_console.open) {
        drain();
    }
}

uint32_t console_dropped_bytes() { return g_console.dropped_bytes; }

void console_close() {
    if (!g_console.open) {
        return;
    }
    drain();
    if (g_console.is_tty) {
        (void)::close(g_console.read_fd);
        g_console.is_tty = false;
    }
    g_console.open = false;
}

}  // namespace hal
