//! \file camera_backends.hpp
//! Internal to hal/linux: the two camera backends behind hal/camera.hpp.
//! camera_linux.cpp defines the hal::camera_* functions once and hands each
//! call to the backend camera_open chose (CameraConfig::ppm_directory):
//! V4L2 streaming (camera_v4l2.cpp) or PPM files (camera_ppm.cpp).
//! Each backend has the contract of hal/camera.hpp, function for function.
#pragma once

#include "hal/camera.hpp"

namespace hal {
namespace linux_camera {

OpenResult v4l2_open(const CameraConfig& config, CameraFormat* format_out);
Status v4l2_try_dequeue(FrameRef* frame_out, int32_t* os_error_out);
void v4l2_release(const FrameRef& frame);
CameraWaiting v4l2_frame_waiting();
const uint8_t* v4l2_frame_pixels(const FrameRef& frame);
OpenResult v4l2_restart();
void v4l2_close();
CameraCounters v4l2_counters();
const char* v4l2_error_text();

OpenResult ppm_open(const CameraConfig& config, CameraFormat* format_out);
Status ppm_try_dequeue(FrameRef* frame_out, int32_t* os_error_out);
void ppm_release(const FrameRef& frame);
CameraWaiting ppm_frame_waiting();
const uint8_t* ppm_frame_pixels(const FrameRef& frame);
OpenResult ppm_restart();
void ppm_close();
CameraCounters ppm_counters();
const char* ppm_error_text();

}  // namespace linux_camera
}  // namespace hal
