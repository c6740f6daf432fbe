// Log output to stderr and/or an append-only file, never blocking.
#include "hal/log_sink.hpp"

#include <cerrno>
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

namespace hal {
namespace {

int g_file_fd = -1;
bool g_to_stderr = false;

bool stderr_writable() {
    pollfd p{STDERR_FILENO, POLLOUT, 0};
    return ::poll(&p, 1, 0) > 0 && (p.revents & POLLOUT) != 0;
}

}  // namespace

OpenResult log_sink_open(const char* file_path, bool to_stderr) {
    log_sink_close();
    if (file_path != nullptr) {
        // 0644: logs are for every operator on the robot's PC to read.
        const int fd = ::open(file_path, O_WRONLY | O_CREAT | O_APPEND | O_NONBLOCK | O_CLOEXEC, 0644);
        if (fd < 0) {
            return {Status::error, errno};
        }
        g_file_fd = fd;
    }
    g_to_stderr = to_stderr;
    return {Status::ok, 0};
}

IoResult log_sink_write(const char* src, size_t bytes) {
    if (bytes == 0) {
        return {Status::ok, 0, 0};
    }
    if (g_file_fd >= 0) {
        const ssize_t n = ::write(g_file_fd, src, bytes);
        if (n < 0) {
            const int error_number = errno;
            if (error_number == EAGAIN || error_number == EINTR) {
                return {Status::would_block, 0, 0};
            }
            return {Status::error, 0, error_number};
        }
        if (g_to_stderr && stderr_writable()) {
            (void)::write(STDERR_FILENO, src, static_cast<size_t>(n));  // best effort: the file is the record
        }
        return {Status::ok, static_cast<size_t>(n), 0};
    }
    if (!g_to_stderr) {
        return {Status::ok, bytes, 0};  // no destination: the text is accepted and discarded
    }
    if (!stderr_writable()) {
        return {Status::would_block, 0, 0};
    }
    const ssize_t n = ::write(STDERR_FILENO, src, bytes);
    if (n < 0) {
        const int error_number = errno;
        return {error_number == EAGAIN || error_number == EINTR ? Status::would_block : Status::error, 0,
                error_number == EAGAIN || error_number == EINTR ? 0 : error_number};
    }
    return {Status::ok, static_cast<size_t>(n), 0};
}

void log_sink_close() {
    if (g_file_fd >= 0) {
        (void)::fsync(g_file_fd);  // at exit only: keep the last lines of a crash
        (void)::close(g_file_fd);
        g_file_fd = -1;
    }
    g_to_stderr = false;
}

}  // namespace hal
