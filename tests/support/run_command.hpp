//! \file run_command.hpp
//! Runs a program as a child process and collects what it said, for the
//! tests of the real binaries (their flags, exit codes and messages).
#pragma once

#include <string>
#include <vector>

namespace support {

struct CommandResult {
    bool exited;        //!< ended by exit() (false: killed by a signal or timed out)
    int exit_code;      //!< when exited
    int signal_number;  //!< when killed by a signal
    bool timed_out;     //!< it ran past the limit and was killed
    std::string out;    //!< its stdout
    std::string err;    //!< its stderr
    double cpu_s = 0.0; //!< the CPU time it used, user and system
};

//! Runs argv[0] with the arguments, stdin from /dev/null (or `input`),
//! killing it after `timeout_ms`.
CommandResult run_command(const std::vector<std::string>& argv, int timeout_ms = 10000,
                          const std::string& input = "");

//! Where the built binaries are: $B21R_BIN (set by make test) or build/bin.
std::string bin_path(const std::string& name);
//! Where the test helpers are: $B21R_TEST_BIN or build/test.
std::string test_bin_path(const std::string& name);

bool contains(const std::string& haystack, const std::string& needle);

//! A file's bytes ("" when it cannot be read).
std::string file_text(const std::string& path);

//! The number after `"key": ` in a JSON line (the binaries' result lines),
//! or `missing` when the key is not there.
double json_number(const std::string& text, const std::string& key, double missing);

//! The host's monotonic clock in milliseconds, for test time limits.
long monotonic_ms();

}  // namespace support
