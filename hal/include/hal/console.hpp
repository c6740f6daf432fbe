//! \file console.hpp
//! The operator's console: bytes in and out on a tty or on stdin/stdout.
//!
//! Calling rate: polled from the console task; no call blocks. Output that the
//! device cannot take at once waits in a fixed buffer inside the HAL and is
//! flushed on later calls; when that buffer is full the excess is dropped and
//! counted, because a stalled terminal must never stall the robot.
//! Line assembly (CR/LF, backspace) is above the HAL, in drivers/console.
#pragma once

#include "hal/status.hpp"

namespace hal {

//! `spec` is "stdio" or a tty path (opened raw at 115200, like a serial port).
OpenResult console_open(const char* spec);

//! Bytes typed so far, up to max_bytes. hang_up: end of input (stdin closed).
IoResult console_read(char* dst, size_t max_bytes);

//! Sends `bytes` (buffered if the device is slow); returns how many were
//! accepted, which is fewer only when the buffer overflowed.
size_t console_write(const char* src, size_t bytes);

//! Pushes buffered output towards the device without blocking.
void console_flush();

//! Bytes dropped because the output buffer was full.
uint32_t console_dropped_bytes();

void console_close();

}  // namespace hal
