// hal::camera_* on Linux: one definition of each, handing every call to the
// backend camera_open chose (camera_backends.hpp): V4L2 streaming, or PPM
// files from a directory when CameraConfig::ppm_directory.
#include "camera_backends.hpp"

#include <cerrno>

namespace hal {
namespace {

enum class Backend : uint8_t { none, v4l2, ppm, };

Backend g_open = Backend::none;   // the backend holding the camera
Backend g_last = Backend::v4l2;   // the last one used, for error texts and counters

}  // namespace

OpenResult camera_open(const CameraConfig& config, CameraFormat* format_out) {
    camera_close();  // a second open replaces the first
    g_last = config.ppm_directory ? Backend::ppm : Backend::v4l2;
    const OpenResult result = config.ppm_directory ? linux_camera::ppm_open(config, format_out)
                                                   : linux_camera::v4l2_open(config, format_out);
    g_open = result.status == Status::ok ? g_last : Backend::none;
    return result;
}

Status camera_try_dequeue(FrameRef* frame_out, int32_t* os_error_out) {
    switch (g_open) {
        case Backend::v4l2: return linux_camera::v4l2_try_dequeue(frame_out, os_error_out);
        case Backend::ppm: return linux_camera::ppm_try_dequeue(frame_out, os_error_out);
        case Backend::none: break;
    }
    *frame_out = FrameRef{nullptr, 0, 0, 0, -1};
    *os_error_out = EBADF;  // nothing is open
    return Status::error;
}

void camera_release(const FrameRef& frame) {
    switch (g_open) {
        case Backend::v4l2: linux_camera::v4l2_release(frame); break;
        case Backend::ppm: linux_camera::ppm_release(frame); break;
        case Backend::none: break;
    }
}

CameraWaiting camera_frame_waiting() {
    switch (g_open) {
        case Backend::v4l2: return linux_camera::v4l2_frame_waiting();
        case Backend::ppm: return linux_camera::ppm_frame_waiting();
        case Backend::none: break;
    }
    return CameraWaiting::trouble;  // try_dequeue says what is wrong (EBADF)
}

const uint8_t* camera_frame_pixels(const FrameRef& frame) {
    switch (g_open) {
        case Backend::v4l2: return linux_camera::v4l2_frame_pixels(frame);
        case Backend::ppm: return linux_camera::ppm_frame_pixels(frame);
        case Backend::none: break;
    }
    return nullptr;
}

OpenResult camera_restart() {
    switch (g_open) {
        case Backend::v4l2: return linux_camera::v4l2_restart();
        case Backend::ppm: return linux_camera::ppm_restart();
        case Backend::none: break;
    }
    return {Status::error, EBADF};
}

void camera_close() {
    switch (g_open) {
        case Backend::v4l2: linux_camera::v4l2_close(); break;
        case Backend::ppm: linux_camera::ppm_close(); break;
        case Backend::none: break;
    }
    g_open = Backend::none;
}

CameraCounters camera_counters() {
    return g_last == Backend::ppm ? linux_camera::ppm_counters() : linux_camera::v4l2_counters();
}

const char* camera_error_text() {
    return g_last == Backend::ppm ? linux_camera::ppm_error_text() : linux_camera::v4l2_error_text();
}

}  // namespace hal
