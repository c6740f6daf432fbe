//! \file log_sink.hpp
//! Where finished log lines go: stderr and/or a file.
//!
//! Lines are formatted and queued above the HAL (drivers/log); the sink only
//! moves bytes and never blocks: what a device cannot take now is reported as
//! would_block and kept by the caller for a later cycle.
#pragma once

#include "hal/status.hpp"

namespace hal {

//! Sends log output to stderr when `to_stderr`, and appends to `file_path`
//! when it is not null (created if missing). Fails only on the file.
OpenResult log_sink_open(const char* file_path, bool to_stderr);

//! Writes up to `bytes` of log text; fewer (or would_block) if a device is
//! slow. Both destinations receive the same bytes; the file is authoritative
//! for the count when both are open, and stderr drops what it cannot take.
IoResult log_sink_write(const char* src, size_t bytes);

void log_sink_close();

}  // namespace hal
