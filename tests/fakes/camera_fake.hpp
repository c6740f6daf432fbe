//! \file camera_fake.hpp
//! The camera double for the unit tests (tests/fakes/camera_fake.cpp
//! implements hal/camera.hpp): frames pushed through a back door come out of
//! camera_try_dequeue as a V4L2 device would hand them (draining to the
//! newest, older ones counted as dropped), but without a data pointer: their
//! pixels come through camera_frame_pixels, as the simulator's do. Faults are
//! injected one call at a time. Call reset() in each test group's teardown
//! (the frames are heap memory while a test runs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/camera.hpp"

namespace fake {
namespace camera {

void reset();
//! What camera_open reports (default 160x120 RGB24, 480 bytes per line).
void set_format(const hal::CameraFormat& format);
//! The next `count` camera_open calls fail with this errno and text.
void fail_opens(int count, int32_t os_error, const char* text = "fake: no camera");
//! A frame for the device to deliver (bytes as the format lays them out).
void push_frame(const std::vector<uint8_t>& bytes, uint32_t sequence = 0);
//! A solid frame in the current format: every pixel this colour, rows padded
//! to bytes_per_line with 0xEE.
void push_solid(uint8_t r, uint8_t g, uint8_t b, uint32_t sequence = 0);
//! The next camera_try_dequeue returns this instead of a frame.
void inject_dequeue(hal::Status status, int32_t os_error);
//! From now on every camera_try_dequeue reports hang_up (until reopened).
void hang_up();
//! The next camera_restart fails with this errno.
void fail_next_restart(int32_t os_error);

bool is_open();
int opens();       //!< camera_open calls, failed ones included
int closes();
int restarts();
int releases();
//! camera_frame_pixels calls that returned the pixels (the frames read).
int pixel_reads();
//! The next camera_frame_pixels returns nullptr (pixels that cannot be read).
void fail_next_pixels();
bool frame_lent();  //!< a frame is out and not yet released
const hal::CameraConfig& last_config();

//! Bytes of a solid frame in `format` (for tests building their own).
std::vector<uint8_t> solid_frame(const hal::CameraFormat& format, uint8_t r, uint8_t g, uint8_t b);

}  // namespace camera
}  // namespace fake
