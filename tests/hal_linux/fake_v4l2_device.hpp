//! \file fake_v4l2_device.hpp
//! A V4L2 capture device in the test process, behind hal/linux's V4L2 seam
//! (v4l2_ops.hpp): the kernel's side of the state machine (QUERYCAP, inputs
//! and standards, an S_FMT that adjusts like a real driver, REQBUFS/QUERYBUF/
//! mmap into static memory, QBUF/DQBUF queues, STREAMON/OFF) and a back door
//! to push frames and inject faults (libxcam's fake_v4l2_device, and the
//! scenarios of v4l2-compliance; ../shared/docs/vision-v4l2.md section 4.5).
#pragma once

#include <cstddef>
#include <cstdint>
#include <linux/videodev2.h>

namespace fake_v4l2 {

//! The device's descriptor: no real file (poll on it is answered by the fake).
constexpr int kFd = 1000;
//! Buffers the fake can grant: more than the HAL's table, to test its cap.
constexpr uint32_t kMaxBuffers = 10;
//! Room for a 640x480 YUYV frame with up to 1024 bytes of padding per row.
constexpr size_t kBufferBytes = (640 * 2 + 1024) * 480;

struct Config {
    const char* path = "/dev/video-fake";
    bool querycap_fails = false;  //!< ENOTTY: not a V4L2 device
    uint32_t capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS;
    uint32_t device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
    int inputs = 1;                                          //!< S_INPUT beyond: EINVAL
    v4l2_std_id standards = V4L2_STD_PAL | V4L2_STD_NTSC;    //!< 0: no analogue video (ENODATA)
    uint32_t formats[4] = {V4L2_PIX_FMT_RGB24, 0, 0, 0};     //!< the first is the substitute
    int format_count = 1;
    bool s_fmt_rejects_unknown = false;  //!< EINVAL instead of substituting (old drivers)
    uint32_t forced_width = 0;   //!< 0: grant the asked size (clamped to 640x480)
    uint32_t forced_height = 0;
    uint32_t row_padding_bytes = 0;
    uint32_t granted_buffers = 0;  //!< 0: grant what is asked (at most kMaxBuffers)
    int reqbufs_error = 0;
    int streamon_error = 0;
    bool mmap_fails = false;
};

struct State {
    bool open;
    int open_flags;
    int opens;
    int closes;
    bool streaming;
    int stream_ons;
    int stream_offs;
    uint32_t buffers;   //!< allocated by REQBUFS
    int mapped;         //!< mmap'ed and not yet unmapped
    int queued;         //!< owned by the driver, waiting for a frame
    int done;           //!< filled, waiting for DQBUF
    int input;          //!< -1: never set
    v4l2_std_id standard;
    int s_fmt_calls;
    v4l2_pix_format pix;  //!< the current format
};

//! Installs the fake device with `config` (and resets it); uninstall()
//! restores libc.
void install(const Config& config);
void uninstall();
State state();

//! Fills the oldest queued buffer (the driver's FIFO) and moves it to the done
//! queue. bytes_used < 0: a complete frame. False when no buffer is queued
//! (the frame is lost, as on a real device). The fill pattern: byte i of the
//! frame is (fill + i) & 0xFF unless solid.
bool push_frame(uint32_t sequence, uint32_t flags = 0, uint8_t fill = 0x40, long bytes_used = -1);
//! The memory of buffer `index` (what the HAL's mmap points at).
const uint8_t* buffer_memory(uint32_t index);
//! Every DQBUF fails with this errno (EIO: until STREAMOFF, as vb2's q->error).
void fail_dequeue(int error_number);
//! Unplugged: poll answers POLLHUP | POLLERR, every ioctl ENODEV.
void unplug();

}  // namespace fake_v4l2
