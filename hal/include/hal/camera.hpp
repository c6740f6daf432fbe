//! \file camera.hpp
//! The framegrabber: frames in, non-blocking, newest first.
//!
//! Calling rate: polled from the camera task every tick; no call blocks.
//! The implementation is chosen at link time (hal/linux: V4L2 streaming, or
//! PPM files from a directory; hal/sim: the simulated camera; tests: a fake).
//! Memory: the implementation owns the frame buffers (V4L2 MMAP buffers are
//! the kernel's; the others are static); a FrameRef lends one until released.
//!
//! What a caller sees (the driver above, drivers/camera, turns these into
//! counted events and a retry policy; the firmware never stops for a camera):
//! - camera_try_dequeue: ok (the newest complete frame: older waiting frames
//!   are handed back to the device at once and counted as dropped; frames the
//!   device flagged as damaged are skipped and counted), would_block (none
//!   yet), error with os_error EIO (restart streaming: camera_restart),
//!   hang_up (ENODEV/POLLHUP: the device is gone; close and reopen later).
//! - one frame at most is lent at a time; a caller that holds one it may yet
//!   read asks camera_frame_waiting() whether a newer one (or trouble) is
//!   there before it gives the one it holds back and dequeues;
//! - a lent frame's pixels are read through camera_frame_pixels(). V4L2 and
//!   PPM frames are in memory at dequeue; the simulator takes the picture at
//!   dequeue (the scene and the pose at the timestamp) and renders it in
//!   camera_frame_pixels(), so a frame given back unread costs it nothing.
#pragma once

#include "hal/status.hpp"

namespace hal {

enum class PixelFormat : uint8_t {
    rgb24,  //!< R, G, B bytes
    bgr24,  //!< B, G, R bytes
    yuyv,   //!< 4:2:2, Y0 U Y1 V for two pixels
};

const char* pixel_format_name(PixelFormat format);

enum class VideoStandard : uint8_t { keep, pal, ntsc, };

//! What is asked for. The device may answer with another size, format or
//! stride: camera_open reports what it got, and the frames follow that.
struct CameraConfig {
    const char* device = "/dev/video0";  //!< a V4L2 device, or a directory when ppm_directory
    bool ppm_directory = false;          //!< frames from DIR/*.ppm (replay, or b21r-robot --frames)
    uint32_t width = 160;                //!< the thesis' frames (section 4.1.1)
    uint32_t height = 120;
    int input = -1;                      //!< framegrabber input to select; -1 keeps the current one
    VideoStandard standard = VideoStandard::keep;
    uint32_t buffer_count = 4;           //!< streaming buffers asked for (the HAL caps it)
    //! ppm:DIR only: deliver every file once, in name order (replay of a
    //! recording at the caller's pace) instead of draining to the newest.
    bool ppm_every_file = false;
};

//! What the device delivers.
struct CameraFormat {
    uint32_t width;
    uint32_t height;
    uint32_t bytes_per_line;  //!< >= width x bytes per pixel (padding is allowed)
    PixelFormat format;
};

//! A frame lent by the HAL until camera_release.
struct FrameRef {
    const uint8_t* data;    //!< the pixels where they are in memory at dequeue, else nullptr:
                            //!< read them through camera_frame_pixels()
    size_t bytes;
    uint32_t sequence;      //!< the device's frame counter (gaps mean lost frames)
    uint64_t timestamp_us;  //!< when it was captured, on hal::clock's time base where known
    int32_t buffer_index;   //!< the implementation's own; -1: no frame
};

struct CameraCounters {
    uint32_t frames;           //!< frames handed out
    uint32_t dropped;          //!< older frames skipped to reach the newest
    uint32_t error_flagged;    //!< frames the device marked as damaged (V4L2_BUF_FLAG_ERROR,
                               //!< short frames; ppm:DIR: unreadable files), skipped
    uint32_t sequence_gaps;    //!< frames the device's counter says never reached us
    uint32_t restarts;         //!< streaming restarted after EIO
};

OpenResult camera_open(const CameraConfig& config, CameraFormat* format_out);
Status camera_try_dequeue(FrameRef* frame_out, int32_t* os_error_out);
void camera_release(const FrameRef& frame);
//! What camera_try_dequeue would now answer, without taking anything.
enum class CameraWaiting : uint8_t {
    nothing,  //!< would_block
    frame,    //!< a frame newer than the one lent (the dequeue may yet find it
              //!< damaged, or a simulated capture fail, and skip it)
    trouble,  //!< an error or a hang-up to report
};
CameraWaiting camera_frame_waiting();
//! The `frame.bytes` bytes of a frame that is lent now; nullptr when they
//! cannot be read (`frame` is not the one lent). Cheap after the first call.
const uint8_t* camera_frame_pixels(const FrameRef& frame);
//! After EIO: stop and start streaming again (buffers kept).
OpenResult camera_restart();
void camera_close();
//! Counters since the last camera_open.
CameraCounters camera_counters();
//! The last failure in words ("/dev/video0 is not a video capture device",
//! "frame-000012.ppm: truncated pixel data: ..."), "" when there was none;
//! never null. For the console and the log; valid until the next camera call.
const char* camera_error_text();

}  // namespace hal
