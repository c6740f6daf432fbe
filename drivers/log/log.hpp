//! \file log.hpp
//! Timestamped log lines, queued in a fixed ring and drained to the HAL log
//! sink by a low-rate task, so a slow disk or terminal never stalls the loop.
//!
//! Memory: one ring of kLogRing_bytes (static). When the ring is full the new
//! line is dropped whole (never half a line) and counted; the next line that
//! fits is preceded by a note of how many were lost.
//! Not reentrant: the firmware is single-threaded.
#pragma once

#include <cstddef>
#include <cstdint>

namespace drv {

enum class LogLevel : uint8_t { debug, info, warning, error, };

//! Ring size: about 100 lines of 80 characters, two seconds of a chatty
//! fault storm at the 1 Hz health rate plus events.
constexpr size_t kLogRing_bytes = 8192;
//! Longest line kept; longer ones are cut and end in "...".
constexpr size_t kLogLineMax_bytes = 200;

//! Lines below `level` are discarded without formatting.
void log_set_level(LogLevel level);

//! Formats "[   12.345678] W text\n" (seconds since the clock's origin) and
//! queues it. printf-style; never blocks.
void log_printf(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

//! Hands queued text to hal::log_sink_write, at most `max_bytes` per call
//! (bounded work per cycle). Returns bytes handed over.
size_t log_flush(size_t max_bytes);

//! Bytes waiting in the ring.
size_t log_pending_bytes();

//! Lines dropped because the ring was full, since start.
uint32_t log_dropped_lines();

//! Empties the ring and zeroes the counters (start-up and tests).
void log_reset();

}  // namespace drv
