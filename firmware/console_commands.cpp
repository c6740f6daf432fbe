// The console's commands: see console_commands.hpp.
#include "console_commands.hpp"

#include <cstdio>
#include <cstring>

#include "hal/assert.hpp"

namespace fw {
namespace {

constexpr size_t kMaxWord_chars = 32;

struct Command {
    const char* name;
    const char* summary;
};

// The commands that exist in this build; the contract's others arrive with
// the features behind them, and until then answer "error: unknown command".
constexpr Command kCommands[] = {
    {"help", "the commands, one a line"},
    {"status", "one line of key=value pairs"},
    {"stats", "the superloop's per-task table"},
    {"quit", "stop, brake, shut the rFLEX down, exit 0"},
};

// The first word of `line` into `word`; returns a pointer past it.
const char* first_word(const char* line, char* word) {
    while (*line == ' ') {
        ++line;
    }
    size_t length = 0;
    while (line[length] != '\0' && line[length] != ' ') {
        ++length;
    }
    const size_t kept = length < kMaxWord_chars ? length : kMaxWord_chars;
    std::memcpy(word, line, kept);
    word[kept] = '\0';
    const char* rest = line + length;
    while (*rest == ' ') {
        ++rest;
    }
    return rest;
}

size_t finish(int written, size_t capacity) {
    if (written < 0) {
        return 0;
    }
    return static_cast<size_t>(written) < capacity ? static_cast<size_t>(written) : capacity - 1;
}

}  // namespace

size_t console_execute(const ConsoleTarget& target, const char* line, char* reply, size_t capacity) {
    FW_ASSERT(reply != nullptr && capacity > 1);
    char word[kMaxWord_chars + 1];
    const char* rest = first_word(line, word);
    if (word[0] == '\0') {
        reply[0] = '\0';
        return 0;  // an empty line is a terminal's Enter: no command, no answer
    }
    const bool has_arguments = rest[0] != '\0';
    if (std::strcmp(word, "help") == 0 && !has_arguments) {
        size_t used = 0;
        for (const Command& command : kCommands) {
            used += finish(std::snprintf(reply + used, capacity - used, "%-8s %s\n", command.name, command.summary),
                           capacity - used);
        }
        return used;
    }
    if (std::strcmp(word, "status") == 0 && !has_arguments) {
        size_t used = target.format_status(target.context, reply, capacity - 1);
        reply[used++] = '\n';
        reply[used] = '\0';
        return used;
    }
    if (std::strcmp(word, "stats") == 0 && !has_arguments) {
        return target.format_stats(target.context, reply, capacity);
    }
    if (std::strcmp(word, "quit") == 0 && !has_arguments) {
        target.request_quit(target.context);
        return finish(std::snprintf(reply, capacity, "ok: stopping\n"), capacity);
    }
    for (const Command& command : kCommands) {
        if (std::strcmp(word, command.name) == 0) {
            return finish(std::snprintf(reply, capacity, "error: '%s' takes no arguments\n", word), capacity);
        }
    }
    return finish(std::snprintf(reply, capacity, "error: unknown command '%s' (try 'help')\n", word), capacity);
}

}  // namespace fw
