//! \file fake_hal.hpp
//! Test doubles of the HAL with back doors (Grenning's fakes; Zephyr's
//! uart_emul back-door API). Linked into the unit test binary instead of
//! hal/linux: a HAL call without a double here fails to link.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/status.hpp"

namespace fake {

//! What the fake hal::panic throws, so a test can catch a panic.
struct PanicCalled {
    std::string message;
};

namespace clock {
void reset(uint64_t start_us = 1000000);   //!< time starts at 1 s: 0 hides "never set" bugs
void set_us(uint64_t now_us);
void advance_us(uint64_t delta_us);
//! Every sleep wakes this much after its deadline (the OS's jitter).
void set_oversleep_us(uint64_t oversleep_us);
uint64_t sleeps();
uint64_t last_sleep_deadline_us();
}  // namespace clock

namespace serial {
void reset();
//! The next serial_open fails with this errno (0: succeeds).
void fail_next_open(int32_t os_error);
const std::string& opened_path();
bool is_open();
//! Bytes the device "received": later serial_read calls return them.
void inject_rx(const void* bytes, size_t length);
//! The next serial_read returns this status (and errno) instead of data.
void inject_read_status(hal::Status status, int32_t os_error = 0);
//! From now on every read and write reports hang_up.
void hang_up();
//! serial_write accepts at most this many bytes per call (default unlimited).
void set_write_capacity(size_t bytes_per_call);
//! Everything written so far.
const std::string& written();
void clear_written();
}  // namespace serial

namespace console {
void reset();
void inject_input(const std::string& text);
void close_input();
const std::string& output();
void clear_output();
}  // namespace console

namespace log_sink {
void reset();
const std::string& text();
//! While true, log_sink_write reports would_block.
void set_busy(bool busy);
//! log_sink_write takes at most this many bytes per call (default unlimited).
void set_capacity(size_t bytes_per_call);
}  // namespace log_sink

namespace system {
void reset();
void request_stop(int signal_number);
}  // namespace system

}  // namespace fake
