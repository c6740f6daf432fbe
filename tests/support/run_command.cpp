// Child processes for the system tests: posix_spawn, pipes, poll, timeout.
#include "support/run_command.hpp"

#include <cerrno>
#include <fstream>
#include <sstream>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

namespace support {
namespace {

std::string env_or(const char* name, const char* fallback) {
    const char* value = std::getenv(name);
    return value != nullptr && value[0] != '\0' ? value : fallback;
}

}  // namespace

std::string bin_path(const std::string& name) { return env_or("B21R_BIN", "build/bin") + "/" + name; }
std::string test_bin_path(const std::string& name) { return env_or("B21R_TEST_BIN", "build/test") + "/" + name; }

long monotonic_ms() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1000L + ts.tv_nsec / 1000000L;
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

CommandResult run_command(const std::vector<std::string>& argv, int timeout_ms, const std::string& input) {
    CommandResult result{false, -1, 0, false, "", ""};
    int out_pipe[2];
    int err_pipe[2];
    int in_pipe[2];
    if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0 || pipe(in_pipe) != 0) {
        result.err = "run_command: pipe failed";
        return result;
    }
    std::vector<char*> args;
    for (const std::string& arg : argv) {
        args.push_back(const_cast<char*>(arg.c_str()));
    }
    args.push_back(nullptr);
    // posix_spawn, not fork: glibc's shares the parent's memory until the
    // exec (a vfork), where fork copied the parent's page tables first, and
    // the exec threw the copy away: 0.5-0.7 ms a run on the virtual machines,
    // which the benchmarks of the binaries' wall time counted as the
    // binary's (b21r-bench-mission; a trivial program 1.8 ms to 1.05 ms).
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, in_pipe[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
    for (const int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) {
        posix_spawn_file_actions_addclose(&actions, fd);
    }
    pid_t pid = -1;
    const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(in_pipe[0]);
    close(out_pipe[1]);
    close(err_pipe[1]);
    if (spawned != 0) {
        // As a shell says of a program it cannot run (and as the fork's
        // child that failed to exec did): exit code 127, nothing said.
        close(in_pipe[1]);
        close(out_pipe[0]);
        close(err_pipe[0]);
        result.exited = true;
        result.exit_code = 127;
        return result;
    }
    if (!input.empty()) {
        (void)!write(in_pipe[1], input.data(), input.size());
    }
    close(in_pipe[1]);
    const long deadline = monotonic_ms() + timeout_ms;
    bool out_open = true;
    bool err_open = true;
    while (out_open || err_open) {
        const long left = deadline - monotonic_ms();
        if (left <= 0) {
            kill(pid, SIGKILL);
            result.timed_out = true;
            break;
        }
        // A stream at its end is left out (a negative fd, which poll skips):
        // polled, its hang-up answers at once, and the loop spun on one CPU
        // until the other stream ended too; measured, that spin held up the
        // child's own exit (b21r-sim's lab mission without the camera: its
        // stdout ended 2.2 ms after its stderr, 12.0 ms in all against 9.7,
        // and the parent used 2 ms of CPU a run against 0.3).
        pollfd fds[2] = {{out_open ? out_pipe[0] : -1, POLLIN, 0}, {err_open ? err_pipe[0] : -1, POLLIN, 0}};
        if (poll(fds, 2, static_cast<int>(left)) < 0 && errno != EINTR) {
            break;
        }
        char buffer[4096];
        for (int i = 0; i < 2; ++i) {
            bool& open = i == 0 ? out_open : err_open;
            if (!open || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) {
                continue;
            }
            const ssize_t n = read(i == 0 ? out_pipe[0] : err_pipe[0], buffer, sizeof buffer);
            if (n <= 0) {
                open = false;
            } else {
                (i == 0 ? result.out : result.err).append(buffer, static_cast<size_t>(n));
            }
        }
    }
    close(out_pipe[0]);
    close(err_pipe[0]);
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    result.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                   static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
    if (WIFEXITED(status)) {
        result.exited = !result.timed_out;
        result.exit_code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
        result.signal_number = WTERMSIG(status);
    }
    return result;
}

double json_number(const std::string& text, const std::string& key, double missing) {
    const size_t at = text.find("\"" + key + "\": ");
    return at == std::string::npos ? missing : std::atof(text.c_str() + at + key.size() + 4);
}

}  // namespace support
