// The fake console: typed input in, replies out.
#include <cerrno>
#include <cstring>
#include <string>

#include "fakes/fake_hal.hpp"
#include "hal/console.hpp"

namespace {

struct FakeConsole {
    bool open = false;
    bool input_closed = false;
    std::string input;
    size_t input_offset = 0;
    std::string output;
};

FakeConsole g_console;

void release(std::string& text) {
    text.clear();
    text.shrink_to_fit();
}

}  // namespace

namespace fake {
namespace console {
void reset() {
    g_console.open = false;
    g_console.input_closed = false;
    release(g_console.input);
    g_console.input_offset = 0;
    release(g_console.output);
}
void inject_input(const std::string& text) { g_console.input += text; }
void close_input() { g_console.input_closed = true; }
const std::string& output() { return g_console.output; }
void clear_output() { release(g_console.output); }
}  // namespace console
}  // namespace fake

namespace hal {

OpenResult console_open(const char*) {
    g_console.open = true;
    return {Status::ok, 0};
}

IoResult console_read(char* dst, size_t max_bytes) {
    if (!g_console.open) {
        return {Status::error, 0, EBADF};
    }
    const size_t waiting = g_console.input.size() - g_console.input_offset;
    if (waiting == 0) {
        return g_console.input_closed ? IoResult{Status::hang_up, 0, 0} : IoResult{Status::would_block, 0, 0};
    }
    const size_t n = waiting < max_bytes ? waiting : max_bytes;
    std::memcpy(dst, g_console.input.data() + g_console.input_offset, n);
    g_console.input_offset += n;
    return {Status::ok, n, 0};
}

size_t console_write(const char* src, size_t bytes) {
    if (!g_console.open) {
        return 0;
    }
    g_console.output.append(src, bytes);
    return bytes;
}

void console_flush() {}

uint32_t console_dropped_bytes() { return 0; }

void console_close() { g_console.open = false; }

}  // namespace hal
