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

// ---- the simulated camera (hal/sim/camera_sim.cpp) ---------------------------
//
// hal/sim implements hal::camera_* in-process too: frames come from a
// SimCamera (tools/sim/sim_camera_source.hpp renders the simulated robot's
// view), in virtual time. Frame k (k = 1, 2, ...) is due kSimCameraDefaultFps
// (or set_camera_fps) times a second after camera_open; a camera_try_dequeue
// at or after its due time takes the picture, at that call's virtual time,
// which is also its timestamp (hal::clock_now_us()); its sequence number is
// k. The picture is rendered when the firmware first reads the frame's pixels
// (hal::camera_frame_pixels), from what was taken at the dequeue (the pose,
// the movers), so it shows the same scene as a render at the dequeue, and a
// frame given back unread is never rendered. Due frames nobody dequeued in
// time are skipped and counted as dropped (the newest-first rule of
// hal/include/hal/camera.hpp). The frames are always rgb24, kSimCameraWidth x
// kSimCameraHeight, rows top to bottom, no padding, whatever size the
// firmware asked for (the device answers with its own).

constexpr uint32_t kSimCameraWidth = 160;   //!< the thesis' frames (section 4.1.1)
constexpr uint32_t kSimCameraHeight = 120;
constexpr size_t kSimCameraFrameBytes = size_t{kSimCameraWidth} * kSimCameraHeight * 3u;
constexpr uint32_t kSimCameraDefaultFps = 30;  //!< the thesis' camera: NTSC-rate frames
//! The HAL's frame buffers: one lent to the firmware, one being taken, one spare.
constexpr int kSimCameraSlots = 3;

//! The far end of the simulated camera.
class SimCamera {
public:
    //! Takes the picture seen at virtual time now_us for buffer `slot`
    //! (0 .. kSimCameraSlots - 1; `rgb` is its kSimCameraFrameBytes bytes):
    //! either renders it into `rgb` now, or keeps what develop() needs to
    //! render it later. False: this capture failed; the HAL skips it and
    //! counts it as error_flagged.
    virtual bool capture(uint64_t now_us, int slot, uint8_t* rgb, size_t bytes) = 0;
    //! Makes `rgb` hold the picture the last capture() of `slot` took (a
    //! render, unless capture() rendered it already). Called at most once a
    //! capture. False: it cannot (the HAL then has no pixels to give).
    virtual bool develop(int slot, uint8_t* rgb, size_t bytes) = 0;

protected:
    ~SimCamera() = default;
};

//! Wires the camera to `camera` (nullptr detaches: camera_open then fails
//! with ENODEV, and an open camera reports hang_up).
void attach_camera(SimCamera* camera);

//! The frame rate in virtual time (1..1000; default 30). Takes effect at the
//! next camera_open.
void set_camera_fps(uint32_t frames_per_s);

//! The camera goes away: camera_try_dequeue reports hang_up (ENODEV) until
//! attach_camera is called again.
void camera_hang_up();

//! The next camera_try_dequeue that has a frame due fails with EIO (the
//! firmware then restarts streaming).
void camera_inject_io_error();

}  // namespace sim
}  // namespace hal
