// The log ring: see log.hpp.
#include "log/log.hpp"

#include <cstdarg>
#include <cstdio>

#include "hal/clock.hpp"
#include "hal/log_sink.hpp"
#include "hal/static_memory.hpp"

namespace drv {
namespace {

struct LogRing {
    char bytes[kLogRing_bytes];
    size_t head;  // oldest byte
    size_t length;
    uint32_t dropped_lines;
    uint32_t dropped_unreported;  // dropped since the last note of it
    LogLevel level;
};

FW_STATIC LogRing g_ring;
static_assert(sizeof(LogRing) <= hal::kPoolBudget_bytes / 64, "the log ring is meant to be a small share of the pools");

constexpr uint64_t kMicrosecondsPerSecond = 1000000;

char level_letter(LogLevel level) {
    switch (level) {
        case LogLevel::debug: return 'D';
        case LogLevel::info: return 'I';
        case LogLevel::warning: return 'W';
        case LogLevel::error: return 'E';
    }
    return '?';
}

size_t free_bytes() { return kLogRing_bytes - g_ring.length; }

void push(const char* text, size_t length) {
    for (size_t i = 0; i < length; ++i) {
        g_ring.bytes[(g_ring.head + g_ring.length) % kLogRing_bytes] = text[i];
        ++g_ring.length;
    }
}

// Formats one whole line into `line`; returns its length including '\n'.
size_t format_line(char* line, LogLevel level, const char* format, va_list args) {
    const uint64_t now_us = hal::clock_now_us();
    int prefix = std::snprintf(line, kLogLineMax_bytes, "[%6llu.%06llu] %c ",
                               static_cast<unsigned long long>(now_us / kMicrosecondsPerSecond),
                               static_cast<unsigned long long>(now_us % kMicrosecondsPerSecond), level_letter(level));
    if (prefix < 0) {
        prefix = 0;
    }
    size_t used = static_cast<size_t>(prefix);
    const size_t room = kLogLineMax_bytes - 1 - used;  // keep one byte for '\n'
    const int body = std::vsnprintf(line + used, room + 1, format, args);
    if (body < 0) {
        return 0;
    }
    if (static_cast<size_t>(body) > room) {
        used += room;
        line[used - 3] = '.';  // the text was cut: say so
        line[used - 2] = '.';
        line[used - 1] = '.';
    } else {
        used += static_cast<size_t>(body);
    }
    line[used] = '\n';
    return used + 1;
}

}  // namespace

void log_set_level(LogLevel level) { g_ring.level = level; }

void log_printf(LogLevel level, const char* format, ...) {
    if (static_cast<int>(level) < static_cast<int>(g_ring.level)) {
        return;
    }
    char line[kLogLineMax_bytes + 1];
    if (g_ring.dropped_unreported > 0) {
        char note[64];
        const int n = std::snprintf(note, sizeof note, "(log: %lu lines lost, ring full)\n",
                                    static_cast<unsigned long>(g_ring.dropped_unreported));
        if (n > 0 && static_cast<size_t>(n) <= free_bytes()) {
            push(note, static_cast<size_t>(n));
            g_ring.dropped_unreported = 0;
        }
    }
    va_list args;
    va_start(args, format);
    const size_t length = format_line(line, level, format, args);
    va_end(args);
    if (length == 0) {
        return;
    }
    if (length > free_bytes() || g_ring.dropped_unreported > 0) {
        ++g_ring.dropped_lines;
        ++g_ring.dropped_unreported;
        return;
    }
    push(line, length);
}

size_t log_flush(size_t max_bytes) {
    size_t handed = 0;
    // Bounded: the ring is at most two contiguous runs.
    for (int run = 0; run < 2 && g_ring.length > 0 && handed < max_bytes; ++run) {
        const size_t contiguous = kLogRing_bytes - g_ring.head;
        size_t chunk = g_ring.length < contiguous ? g_ring.length : contiguous;
        if (chunk > max_bytes - handed) {
            chunk = max_bytes - handed;
        }
        const hal::IoResult r = hal::log_sink_write(g_ring.bytes + g_ring.head, chunk);
        if (r.status != hal::Status::ok || r.bytes == 0) {
            break;  // the sink is busy or failing; the text waits for the next flush
        }
        g_ring.head = (g_ring.head + r.bytes) % kLogRing_bytes;
        g_ring.length -= r.bytes;
        handed += r.bytes;
        if (r.bytes < chunk) {
            break;
        }
    }
    return handed;
}

size_t log_pending_bytes() { return g_ring.length; }

uint32_t log_dropped_lines() { return g_ring.dropped_lines; }

void log_reset() {
    g_ring.head = 0;
    g_ring.length = 0;
    g_ring.dropped_lines = 0;
    g_ring.dropped_unreported = 0;
    g_ring.level = LogLevel::debug;
}

}  // namespace drv
