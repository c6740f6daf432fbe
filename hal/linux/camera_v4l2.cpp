// The camera on V4L2: a framegrabber or webcam, MMAP streaming, non-blocking.
//
// Open: O_RDWR | O_NONBLOCK (DQBUF then answers EAGAIN instead of waiting);
// QUERYCAP must show VIDEO_CAPTURE and STREAMING (device_caps when the
// driver fills them: the node's own, not the whole device's); S_INPUT and
// S_STD when asked (a Bt848/878 grabber has several inputs and needs PAL or
// NTSC); S_FMT at the asked size in RGB24, else BGR24, else YUYV, and then
// whatever the driver answers is what we use: its size, its format (if it is
// one of the three) and its bytesperline (rows may be padded).
// ../shared/docs/vision-v4l2.md section 4 has the rules this follows.
//
// Streaming: REQBUFS (the asked count, capped by the static table), QUERYBUF
// and mmap each, QBUF all, STREAMON. try_dequeue polls without waiting, then
// dequeues until EAGAIN: the newest good frame is lent to the caller, older
// ones go straight back to the driver (dropped), error-flagged or short ones
// too (error_flagged). EIO: vb2 marks the queue broken until STREAMOFF, so it
// is reported for camera_restart. ENODEV or POLLHUP: the device is gone.
//
// All system calls go through linux_v4l2::ops() (v4l2_ops.hpp), which the
// tests replace with a fake device.
#include "camera_backends.hpp"
#include "v4l2_ops.hpp"

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include "hal/status.hpp"

namespace hal {
namespace linux_camera {
namespace {

// Streaming buffers the table holds. The research note recommends 4 (section
// 7); 8 leaves room for a driver that raises the count to its minimum.
constexpr uint32_t kMaxBuffers = 8;
// A message plus a device path.
constexpr size_t kErrorText_bytes = 192;
constexpr size_t kDevicePath_bytes = 128;
// ioctl is retried this often when a signal interrupts it (EINTR).
constexpr int kInterruptRetries = 4;
constexpr uint64_t kMicrosecondsPerSecond = 1000000;

struct FormatChoice {
    uint32_t fourcc;
    PixelFormat format;
    uint32_t bytes_per_pixel;
};

// In order of preference: RGB24 is the thesis' layout; BGR24 is what a bttv
// grabber calls "24 bpp RGB"; YUYV is what most others give.
constexpr FormatChoice kFormats[] = {
    {V4L2_PIX_FMT_RGB24, PixelFormat::rgb24, 3},
    {V4L2_PIX_FMT_BGR24, PixelFormat::bgr24, 3},
    {V4L2_PIX_FMT_YUYV, PixelFormat::yuyv, 2},
};
constexpr size_t kFormatCount = sizeof kFormats / sizeof kFormats[0];

struct MappedBuffer {
    void* start;  // nullptr: not mapped
    size_t length;
};

struct V4l2Camera {
    int fd;
    bool buffers_requested;
    bool streaming;
    uint32_t buffer_count;
    MappedBuffer buffers[kMaxBuffers];
    CameraFormat format;
    size_t frame_bytes;  // the least a complete frame occupies
    int32_t lent_index;  // -1: nothing lent
    bool have_sequence;
    uint32_t last_sequence;
    CameraCounters counters;
    char device[kDevicePath_bytes];
    char error_text[kErrorText_bytes];
};

V4l2Camera g_camera = {};
bool g_initialised = false;

void init_once() {
    if (!g_initialised) {
        g_camera.fd = -1;
        g_camera.lent_index = -1;
        g_initialised = true;
    }
}

__attribute__((format(printf, 1, 2))) void set_text(const char* format, ...);
void set_text(const char* format, ...) {
    va_list args;
    va_start(args, format);
    (void)std::vsnprintf(g_camera.error_text, sizeof g_camera.error_text, format, args);
    va_end(args);
}

// The ioctl through the seam; 0 or the errno.
int call(unsigned long request, void* argument) {
    for (int attempt = 0; attempt < kInterruptRetries; ++attempt) {
        if (linux_v4l2::ops().ioctl(g_camera.fd, request, argument) == 0) {
            return 0;
        }
        if (errno != EINTR) {
            return errno;
        }
    }
    return EINTR;
}

// A fourcc as text ("YUYV"); non-printable bytes as '?'.
struct FourccText {
    char text[5];
};
FourccText fourcc_text(uint32_t fourcc) {
    FourccText out{};
    for (int i = 0; i < 4; ++i) {
        const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFFu);
        out.text[i] = (c >= 0x20 && c < 0x7F) ? c : '?';
    }
    out.text[4] = '\0';
    return out;
}

const FormatChoice* find_format(uint32_t fourcc) {
    for (size_t i = 0; i < kFormatCount; ++i) {
        if (kFormats[i].fourcc == fourcc) {
            return &kFormats[i];
        }
    }
    return nullptr;
}

// Gives everything back: streaming off, buffers unmapped and freed, closed.
void teardown() {
    if (g_camera.fd < 0) {
        return;
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (g_camera.streaming) {
        (void)call(VIDIOC_STREAMOFF, &type);
    }
    for (uint32_t i = 0; i < kMaxBuffers; ++i) {
        if (g_camera.buffers[i].start != nullptr) {
            (void)linux_v4l2::ops().munmap(g_camera.buffers[i].start, g_camera.buffers[i].length);
        }
        g_camera.buffers[i] = MappedBuffer{nullptr, 0};
    }
    if (g_camera.buffers_requested) {
        v4l2_requestbuffers none{};
        none.count = 0;
        none.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        none.memory = V4L2_MEMORY_MMAP;
        (void)call(VIDIOC_REQBUFS, &none);
    }
    (void)linux_v4l2::ops().close(g_camera.fd);
    g_camera.fd = -1;
    g_camera.buffers_requested = false;
    g_camera.streaming = false;
    g_camera.buffer_count = 0;
    g_camera.lent_index = -1;
}

OpenResult fail_open(int32_t error_number) {
    teardown();
    return {Status::error, error_number};
}

int queue_buffer(uint32_t index) {
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    buffer.index = index;
    return call(VIDIOC_QBUF, &buffer);
}

int queue_all_and_stream_on() {
    for (uint32_t i = 0; i < g_camera.buffer_count; ++i) {
        const int error_number = queue_buffer(i);
        if (error_number != 0) {
            set_text("%s: VIDIOC_QBUF %u: %s", g_camera.device, i, os_error_text(error_number));
            return error_number;
        }
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    const int error_number = call(VIDIOC_STREAMON, &type);
    if (error_number != 0) {
        set_text("%s: VIDIOC_STREAMON: %s", g_camera.device, os_error_text(error_number));
        return error_number;
    }
    g_camera.streaming = true;
    g_camera.have_sequence = false;  // vb2 counts from 0 again after STREAMON
    return 0;
}

// S_FMT in order of preference; takes the first exact answer, else the
// first answer in a format we can use; *choice_out says which.
int negotiate_format(const CameraConfig& config, v4l2_format* answer_out, const FormatChoice** choice_out) {
    bool have_substitute = false;
    v4l2_format substitute{};
    uint32_t refused_fourcc = 0;
    for (size_t i = 0; i < kFormatCount; ++i) {
        v4l2_format asked{};
        asked.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        asked.fmt.pix.width = config.width;
        asked.fmt.pix.height = config.height;
        asked.fmt.pix.pixelformat = kFormats[i].fourcc;
        asked.fmt.pix.field = V4L2_FIELD_ANY;
        const int error_number = call(VIDIOC_S_FMT, &asked);
        if (error_number == EINVAL) {
            continue;  // an old driver refusing the format instead of substituting
        }
        if (error_number != 0) {
            set_text("%s: VIDIOC_S_FMT: %s", g_camera.device, os_error_text(error_number));
            return error_number;
        }
        if (asked.fmt.pix.pixelformat == kFormats[i].fourcc) {
            *answer_out = asked;
            *choice_out = &kFormats[i];
            return 0;
        }
        if (find_format(asked.fmt.pix.pixelformat) != nullptr) {
            if (!have_substitute) {
                substitute = asked;
                have_substitute = true;
            }
        } else {
            refused_fourcc = asked.fmt.pix.pixelformat;
        }
    }
    if (!have_substitute) {
        set_text("%s: unsupported pixel format '%s': the driver offers none of RGB3, BGR3, YUYV",
                 g_camera.device, refused_fourcc != 0 ? fourcc_text(refused_fourcc).text : "none");
        return EINVAL;
    }
    // Set the substitute for real (the last S_FMT may have left another).
    const int error_number = call(VIDIOC_S_FMT, &substitute);
    if (error_number != 0) {
        set_text("%s: VIDIOC_S_FMT: %s", g_camera.device, os_error_text(error_number));
        return error_number;
    }
    *choice_out = find_format(substitute.fmt.pix.pixelformat);
    if (*choice_out == nullptr) {
        set_text("%s: unsupported pixel format '%s'", g_camera.device,
                 fourcc_text(substitute.fmt.pix.pixelformat).text);
        return EINVAL;
    }
    *answer_out = substitute;
    return 0;
}

int request_and_map_buffers(const CameraConfig& config) {
    v4l2_requestbuffers request{};
    request.count = config.buffer_count == 0 ? 1u : (config.buffer_count > kMaxBuffers ? kMaxBuffers : config.buffer_count);
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    int error_number = call(VIDIOC_REQBUFS, &request);
    if (error_number != 0) {
        set_text("%s: VIDIOC_REQBUFS (mmap streaming): %s", g_camera.device, os_error_text(error_number));
        return error_number;
    }
    g_camera.buffers_requested = true;
    if (request.count == 0) {
        set_text("%s: the driver granted no streaming buffers", g_camera.device);
        return ENOMEM;
    }
    if (request.count > kMaxBuffers) {
        set_text("%s: the driver insists on %u buffers, the table holds %u", g_camera.device, request.count,
                 kMaxBuffers);
        return ENOMEM;
    }
    g_camera.buffer_count = request.count;
    for (uint32_t i = 0; i < request.count; ++i) {
        v4l2_buffer buffer{};
        buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buffer.memory = V4L2_MEMORY_MMAP;
        buffer.index = i;
        error_number = call(VIDIOC_QUERYBUF, &buffer);
        if (error_number != 0) {
            set_text("%s: VIDIOC_QUERYBUF %u: %s", g_camera.device, i, os_error_text(error_number));
            return error_number;
        }
        if (buffer.length < g_camera.frame_bytes) {
            set_text("%s: buffer %u holds %u bytes, a frame needs %zu", g_camera.device, i, buffer.length,
                     g_camera.frame_bytes);
            return EINVAL;
        }
        void* start = linux_v4l2::ops().mmap(nullptr, buffer.length, PROT_READ | PROT_WRITE, MAP_SHARED,
                                             g_camera.fd, static_cast<off_t>(buffer.m.offset));
        if (start == MAP_FAILED) {
            error_number = errno;
            set_text("%s: mmap of buffer %u: %s", g_camera.device, i, os_error_text(error_number));
            return error_number;
        }
        g_camera.buffers[i] = MappedBuffer{start, buffer.length};
    }
    return 0;
}

}  // namespace

OpenResult v4l2_open(const CameraConfig& config, CameraFormat* format_out) {
    init_once();
    teardown();
    g_camera.counters = CameraCounters{};
    g_camera.error_text[0] = '\0';
    (void)std::snprintf(g_camera.device, sizeof g_camera.device, "%s", config.device != nullptr ? config.device : "");

    const int fd = linux_v4l2::ops().open(g_camera.device, O_RDWR | O_NONBLOCK);
    if (fd < 0) {
        const int error_number = errno;
        set_text("cannot open %s: %s", g_camera.device, os_error_text(error_number));
        return {Status::error, error_number};
    }
    g_camera.fd = fd;

    v4l2_capability capability{};
    int error_number = call(VIDIOC_QUERYCAP, &capability);
    if (error_number != 0) {
        set_text("%s is not a V4L2 device (VIDIOC_QUERYCAP: %s)", g_camera.device, os_error_text(error_number));
        return fail_open(error_number);
    }
    const uint32_t caps = (capability.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? capability.device_caps
                                                                               : capability.capabilities;
    if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) {
        set_text("%s is not a video capture device", g_camera.device);
        return fail_open(EINVAL);
    }
    if ((caps & V4L2_CAP_STREAMING) == 0) {
        set_text("%s cannot stream (no V4L2_CAP_STREAMING; read() capture is not supported)", g_camera.device);
        return fail_open(EINVAL);
    }

    if (config.input >= 0) {
        int input = config.input;
        error_number = call(VIDIOC_S_INPUT, &input);
        if (error_number != 0) {
            set_text("%s: cannot select input %d: %s", g_camera.device, config.input, os_error_text(error_number));
            return fail_open(error_number);
        }
    }
    if (config.standard != VideoStandard::keep) {
        v4l2_std_id standard = config.standard == VideoStandard::pal ? V4L2_STD_PAL : V4L2_STD_NTSC;
        error_number = call(VIDIOC_S_STD, &standard);
        if (error_number != 0) {
            set_text("%s: cannot select the %s standard: %s", g_camera.device,
                     config.standard == VideoStandard::pal ? "PAL" : "NTSC", os_error_text(error_number));
            return fail_open(error_number);
        }
    }

    v4l2_format answer{};
    const FormatChoice* choice = nullptr;
    error_number = negotiate_format(config, &answer, &choice);
    if (error_number != 0) {
        return fail_open(error_number);
    }
    const uint32_t row_bytes = answer.fmt.pix.width * choice->bytes_per_pixel;
    const uint32_t bytes_per_line = answer.fmt.pix.bytesperline == 0 ? row_bytes : answer.fmt.pix.bytesperline;
    if (answer.fmt.pix.width == 0 || answer.fmt.pix.height == 0) {
        set_text("%s: the driver answered a %ux%u format", g_camera.device, answer.fmt.pix.width,
                 answer.fmt.pix.height);
        return fail_open(EINVAL);
    }
    if (bytes_per_line < row_bytes) {
        set_text("%s: bytesperline %u is less than a row of %u bytes", g_camera.device, bytes_per_line, row_bytes);
        return fail_open(EINVAL);
    }
    g_camera.format = CameraFormat{answer.fmt.pix.width, answer.fmt.pix.height, bytes_per_line, choice->format};
    g_camera.frame_bytes = static_cast<size_t>(bytes_per_line) * (answer.fmt.pix.height - 1u) + row_bytes;

    error_number = request_and_map_buffers(config);
    if (error_number != 0) {
        return fail_open(error_number);
    }
    error_number = queue_all_and_stream_on();
    if (error_number != 0) {
        return fail_open(error_number);
    }
    *format_out = g_camera.format;
    return {Status::ok, 0};
}

Status v4l2_try_dequeue(FrameRef* frame_out, int32_t* os_error_out) {
    init_once();
    *frame_out = FrameRef{nullptr, 0, 0, 0, -1};
    *os_error_out = 0;
    if (g_camera.fd < 0) {
        *os_error_out = EBADF;
        set_text("the camera is not open");
        return Status::error;
    }
    if (g_camera.lent_index >= 0) {
        *os_error_out = EBUSY;
        set_text("%s: a frame is still lent (camera_release it first)", g_camera.device);
        return Status::error;
    }
    pollfd poll_fd{g_camera.fd, POLLIN, 0};
    const int ready = linux_v4l2::ops().poll(&poll_fd, 1, 0);
    if (ready < 0) {
        const int error_number = errno;
        if (error_number == EINTR) {
            return Status::would_block;
        }
        *os_error_out = error_number;
        set_text("%s: poll: %s", g_camera.device, os_error_text(error_number));
        return Status::error;
    }
    if (ready == 0) {
        return Status::would_block;
    }
    if ((poll_fd.revents & POLLHUP) != 0) {
        *os_error_out = ENODEV;
        set_text("%s hung up (POLLHUP): the device is gone", g_camera.device);
        return Status::hang_up;
    }
    // POLLIN, or POLLERR: DQBUF says which error it is.
    int32_t newest = -1;
    v4l2_buffer newest_buffer{};
    // Bounded: each buffer can be dequeued at most once before EAGAIN.
    for (uint32_t attempt = 0; attempt <= g_camera.buffer_count; ++attempt) {
        v4l2_buffer buffer{};
        buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buffer.memory = V4L2_MEMORY_MMAP;
        const int error_number = call(VIDIOC_DQBUF, &buffer);
        if (error_number == EAGAIN) {
            break;
        }
        if (error_number != 0) {
            if (newest >= 0) {
                (void)queue_buffer(static_cast<uint32_t>(newest));
                ++g_camera.counters.dropped;
            }
            *os_error_out = error_number;
            if (error_number == ENODEV) {
                set_text("%s: VIDIOC_DQBUF: %s: the device is gone", g_camera.device, os_error_text(error_number));
                return Status::hang_up;
            }
            set_text("%s: VIDIOC_DQBUF: %s%s", g_camera.device, os_error_text(error_number),
                     error_number == EIO ? " (restart streaming)" : "");
            return Status::error;
        }
        if (buffer.index >= g_camera.buffer_count) {
            *os_error_out = EINVAL;
            set_text("%s: the driver returned buffer %u of %u", g_camera.device, buffer.index, g_camera.buffer_count);
            return Status::error;
        }
        if (g_camera.have_sequence && buffer.sequence > g_camera.last_sequence + 1u) {
            g_camera.counters.sequence_gaps += buffer.sequence - g_camera.last_sequence - 1u;
        }
        g_camera.last_sequence = buffer.sequence;
        g_camera.have_sequence = true;
        if ((buffer.flags & V4L2_BUF_FLAG_ERROR) != 0 || buffer.bytesused < g_camera.frame_bytes) {
            ++g_camera.counters.error_flagged;
            (void)queue_buffer(buffer.index);
            continue;
        }
        if (newest >= 0) {
            (void)queue_buffer(static_cast<uint32_t>(newest));
            ++g_camera.counters.dropped;
        }
        newest = static_cast<int32_t>(buffer.index);
        newest_buffer = buffer;
    }
    if (newest < 0) {
        return Status::would_block;
    }
    const uint64_t timestamp_us = static_cast<uint64_t>(newest_buffer.timestamp.tv_sec) * kMicrosecondsPerSecond +
                                  static_cast<uint64_t>(newest_buffer.timestamp.tv_usec);
    *frame_out = FrameRef{static_cast<const uint8_t*>(g_camera.buffers[newest].start), newest_buffer.bytesused,
                          newest_buffer.sequence, timestamp_us, newest};
    g_camera.lent_index = newest;
    ++g_camera.counters.frames;
    return Status::ok;
}

CameraWaiting v4l2_frame_waiting() {
    init_once();
    if (g_camera.fd < 0) {
        return CameraWaiting::trouble;  // try_dequeue says so (EBADF)
    }
    // The same question try_dequeue asks first: a buffer done, or an error
    // or a hang-up to report (POLLERR, POLLHUP come without asking).
    pollfd poll_fd{g_camera.fd, POLLIN, 0};
    const int ready = linux_v4l2::ops().poll(&poll_fd, 1, 0);
    if (ready < 0) {
        return errno == EINTR ? CameraWaiting::nothing : CameraWaiting::trouble;
    }
    if (ready == 0) {
        return CameraWaiting::nothing;
    }
    return (poll_fd.revents & (POLLERR | POLLHUP)) != 0 ? CameraWaiting::trouble : CameraWaiting::frame;
}

const uint8_t* v4l2_frame_pixels(const FrameRef& frame) {
    init_once();
    // The MMAP buffer is the frame: it is in memory from the dequeue on.
    if (g_camera.fd < 0 || frame.buffer_index < 0 || frame.buffer_index != g_camera.lent_index) {
        return nullptr;
    }
    return static_cast<const uint8_t*>(g_camera.buffers[frame.buffer_index].start);
}

void v4l2_release(const FrameRef& frame) {
    init_once();
    // A frame from before a restart or reopen is no longer ours to queue.
    if (g_camera.fd < 0 || frame.buffer_index < 0 || frame.buffer_index != g_camera.lent_index) {
        return;
    }
    g_camera.lent_index = -1;
    const int error_number = queue_buffer(static_cast<uint32_t>(frame.buffer_index));
    if (error_number != 0) {
        set_text("%s: VIDIOC_QBUF %d: %s", g_camera.device, frame.buffer_index, os_error_text(error_number));
    }
}

OpenResult v4l2_restart() {
    init_once();
    if (g_camera.fd < 0) {
        set_text("the camera is not open");
        return {Status::error, EBADF};
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    // STREAMOFF hands every buffer back to us, the lent one included.
    const int error_number = call(VIDIOC_STREAMOFF, &type);
    g_camera.streaming = false;
    g_camera.lent_index = -1;
    if (error_number != 0) {
        set_text("%s: VIDIOC_STREAMOFF: %s", g_camera.device, os_error_text(error_number));
        return {Status::error, error_number};
    }
    const int restart_error = queue_all_and_stream_on();
    if (restart_error != 0) {
        return {Status::error, restart_error};
    }
    ++g_camera.counters.restarts;
    return {Status::ok, 0};
}

void v4l2_close() {
    init_once();
    teardown();
}

CameraCounters v4l2_counters() { return g_camera.counters; }

const char* v4l2_error_text() { return g_camera.error_text; }

}  // namespace linux_camera
}  // namespace hal
