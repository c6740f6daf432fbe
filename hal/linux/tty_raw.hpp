//! \file tty_raw.hpp
//! Internal to hal/linux: opening a tty raw, shared by the serial port and
//! the console on a tty. Not part of the HAL interface.
#pragma once

#include <cstdint>

#include "hal/status.hpp"

namespace hal {
namespace linux_tty {

//! Opens `path` O_NONBLOCK, raw, 8N1 at `baud_hz`, no flow control of either
//! kind, VMIN=1/VTIME=0 (see serial_termios.cpp for why). On success *fd_out
//! holds the descriptor.
OpenResult open_raw(const char* path, uint32_t baud_hz, int* fd_out);

//! The baud rate for a termios speed code, 0 when unknown.
uint32_t baud_hz_of_code(unsigned code);

}  // namespace linux_tty
}  // namespace hal
