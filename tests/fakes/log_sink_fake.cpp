// The fake log sink: keeps what was written; can play a slow device.
#include <cstdint>
#include <string>

#include "fakes/fake_hal.hpp"
#include "hal/log_sink.hpp"

namespace {

struct FakeLogSink {
    std::string text;
    bool busy = false;
    size_t capacity = SIZE_MAX;
};

FakeLogSink g_sink;

}  // namespace

namespace fake {
namespace log_sink {
void reset() {
    g_sink.text.clear();
    g_sink.text.shrink_to_fit();
    g_sink.busy = false;
    g_sink.capacity = SIZE_MAX;
}
const std::string& text() { return g_sink.text; }
void set_busy(bool busy) { g_sink.busy = busy; }
void set_capacity(size_t bytes_per_call) { g_sink.capacity = bytes_per_call; }
}  // namespace log_sink
}  // namespace fake

namespace hal {

OpenResult log_sink_open(const char*, bool) { return {Status::ok, 0}; }

IoResult log_sink_write(const char* src, size_t bytes) {
    if (g_sink.busy) {
        return {Status::would_block, 0, 0};
    }
    const size_t n = bytes < g_sink.capacity ? bytes : g_sink.capacity;
    g_sink.text.append(src, n);
    return {Status::ok, n, 0};
}

void log_sink_close() {}

}  // namespace hal
