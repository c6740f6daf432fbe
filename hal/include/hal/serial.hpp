//! \file serial.hpp
//! Serial ports (RS-232 and pseudo-terminals), raw and non-blocking.
//!
//! Calling rate: polled from the superloop every tick; no call ever blocks.
//! Memory: the implementation keeps a fixed table of kMaxSerialPorts ports.
//! The implementation is chosen at link time: hal/linux (termios), hal/sim
//! (an in-process robot model), or a test double.
#pragma once

#include "hal/status.hpp"

namespace hal {

//! Ports one process may hold open at once (the rFLEX link, a console tty,
//! and room for a spare).
constexpr int kMaxSerialPorts = 4;

//! Which port; obtained from serial_open.
struct SerialPort {
    int8_t index;  //!< -1: not open
};

constexpr SerialPort kNoSerialPort{-1};

enum class Parity : uint8_t { none, even, odd, };

//! What a port is asked to be. The rFLEX link is 115200 8N1 raw with no flow
//! control of either kind (../shared/docs/rflex-protocol.md section 1).
struct SerialConfig {
    uint32_t baud_hz = 115200;
};

//! What a port actually is, read back from the device after opening.
struct SerialSettings {
    uint32_t baud_in_hz;
    uint32_t baud_out_hz;
    uint8_t data_bits;
    Parity parity;
    uint8_t stop_bits;
    bool hardware_flow_control;  //!< RTS/CTS
    bool software_flow_control;  //!< any of XON/XOFF on input or output
    bool raw;                    //!< no line discipline: no echo, no canonical mode,
                                 //!< no signals, no CR/LF translation of either direction
};

//! Opens `path` raw, 8N1, `config.baud_hz`, no flow control, non-blocking.
//! An unsupported baud rate is an error with os_error EINVAL.
OpenResult serial_open(const char* path, const SerialConfig& config, SerialPort* port_out);

//! Reads up to `max_bytes` that have already arrived.
//! would_block: nothing is waiting. hang_up: the other end is gone.
IoResult serial_read(SerialPort port, uint8_t* dst, size_t max_bytes);

//! Queues up to `bytes` for sending; may accept fewer (status ok, bytes < asked).
IoResult serial_write(SerialPort port, const uint8_t* src, size_t bytes);

//! The device's current line settings (status error if they cannot be read).
Status serial_settings(SerialPort port, SerialSettings* settings_out);

//! Closes the port; closing a port that is not open does nothing.
void serial_close(SerialPort port);

}  // namespace hal
