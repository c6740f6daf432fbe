//! \file status.hpp
//! The result vocabulary of the hardware boundary.
//!
//! Every HAL call that can fail returns a Status (and, for I/O, the byte count
//! and the operating system's error number, so a message can name the reason).
//! Hardware faults are reported through these values and counted by the caller;
//! asserts are reserved for programming errors (see assert.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace hal {

enum class Status : uint8_t {
    ok,           //!< done (for I/O: `bytes` were transferred, possibly fewer than asked)
    would_block,  //!< nothing could be transferred now; try again next cycle
    hang_up,      //!< the other end went away (pty closed, USB adapter unplugged, EOF)
    error,        //!< any other failure; `os_error` says which
};

//! Outcome of one non-blocking transfer.
struct IoResult {
    Status status;
    size_t bytes;      //!< bytes transferred (0 unless status is ok)
    int32_t os_error;  //!< errno of the failing call, 0 when there is none
};

//! Outcome of opening a device.
struct OpenResult {
    Status status;     //!< ok or error
    int32_t os_error;  //!< errno of the failing call, 0 when there is none
};

//! A short text for a Status value ("ok", "would_block", ...).
const char* status_name(Status status);

//! The system's text for an error number (strerror), never null.
const char* os_error_text(int32_t os_error);

}  // namespace hal
