//! \file sim_device.hpp
//! The simulation HAL's back door: what stands at the far end of the
//! simulated serial port, and who owns virtual time.
//!
//! hal/sim implements hal::serial_* and hal::clock_* in-process: the serial
//! port is wired to a SimDevice (the simulated B21r's rFLEX), and the clock is
//! virtual. clock_sleep_until_us(deadline) does not sleep: it advances the
//! device to the deadline and jumps there, so the unchanged drivers and app run
//! as fast as the CPU allows. The simulator's main attaches the device before
//! the firmware opens the port.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hal {
namespace sim {

//! The far end of the simulated link.
class SimDevice {
public:
    //! Bytes the firmware wrote to the serial port.
    virtual void host_to_device(const uint8_t* bytes, size_t length) = 0;
    //! Bytes the device has sent since the last call, at most max_bytes.
    virtual size_t device_to_host(uint8_t* dst, size_t max_bytes) = 0;
    //! Simulates the device up to virtual time now_us.
    virtual void advance_to(uint64_t now_us) = 0;

protected:
    ~SimDevice() = default;
};

//! Wires the serial port to `device` (nullptr detaches: opening then fails
//! with ENODEV). The port accepts any path.
void attach_device(SimDevice* device);

//! Makes the virtual clock advance `device` when time moves (usually the
//! same device as the serial port's).
void attach_clock_device(SimDevice* device);

//! Sets virtual time (before the firmware starts; time never goes back).
void set_time_us(uint64_t now_us);

//! The device hangs up: reads and writes report hang_up until reattached.
void hang_up();

}  // namespace sim
}  // namespace hal
