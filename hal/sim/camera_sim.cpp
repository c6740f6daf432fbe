// The simulated camera: hal::camera_* in-process, frames rendered by a
// SimCamera (sim_device.hpp) on the virtual clock.
//
// Model (see sim_device.hpp): frame k is due at open + k / fps; the poll at
// or after that takes its picture at the poll's virtual time (so the frame
// shows the robot exactly where it is at its timestamp), with sequence
// number k, and camera_frame_pixels renders it on the first read. Due
// frames not polled in time are skipped (dropped: the newest-first rule).
// kSlots static buffers: a frame is lent until camera_release; with every
// slot lent the device has nowhere to capture, and due frames are lost
// (sequence_gaps), as a V4L2 driver loses them with no buffer queued.
// camera_inject_io_error makes the device fail with EIO until
// camera_restart, which restarts streaming: the frame clock and the
// sequence numbers start again, as V4L2's do at STREAMON.
#include <cerrno>

#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/static_memory.hpp"
#include "sim_device.hpp"

namespace hal {
namespace {

// One frame lent to the firmware, one being taken, one spare: the
// firmware holds at most one at a time (camera.hpp: newest first).
constexpr int kSlots = sim::kSimCameraSlots;
constexpr uint64_t kMicrosecondsPerSecond = 1000000;
constexpr uint32_t kMaxFps = 1000;  // one frame a millisecond: far above any camera

struct FrameSlots {
    uint8_t pixels[kSlots][sim::kSimCameraFrameBytes];
};
static_assert(sizeof(FrameSlots) <= kPoolBudget_bytes, "the simulated camera's frames must fit the pool budget");
FW_STATIC FrameSlots g_slots;

struct SimCameraState {
    sim::SimCamera* camera;
    uint32_t fps;
    bool open;
    bool hung_up;
    bool io_error_pending;
    bool failed;          // EIO until camera_restart
    uint64_t origin_us;   // when streaming started: frame k is due k / fps later
    uint64_t last_frame;  // the last frame number handled (0: none yet)
    bool lent[kSlots];
    bool developed[kSlots];  // the slot's pixels are its last capture's
    CameraCounters counters;
    const char* error_text;  // camera_error_text(): a fixed string
};

SimCameraState g_camera{nullptr, sim::kSimCameraDefaultFps, false, false, false, false, 0, 0, {}, {}, {}, ""};

// The number of the newest frame due at now_us (frame k is due k / fps
// after streaming started).
uint64_t due_frame(uint64_t now_us) { return (now_us - g_camera.origin_us) * g_camera.fps / kMicrosecondsPerSecond; }

void start_streaming() {
    g_camera.origin_us = clock_now_us();
    g_camera.last_frame = 0;
    g_camera.failed = false;
}

}  // namespace

namespace sim {
void attach_camera(SimCamera* camera) {
    g_camera.camera = camera;
    g_camera.hung_up = false;
}
void set_camera_fps(uint32_t frames_per_s) {
    g_camera.fps = frames_per_s < 1 ? 1 : (frames_per_s > kMaxFps ? kMaxFps : frames_per_s);
}
void camera_hang_up() { g_camera.hung_up = true; }
void camera_inject_io_error() { g_camera.io_error_pending = true; }
}  // namespace sim

OpenResult camera_open(const CameraConfig&, CameraFormat* format_out) {
    if (g_camera.camera == nullptr || g_camera.hung_up) {
        g_camera.error_text = "sim camera: no frame source attached";
        return {Status::error, ENODEV};
    }
    if (g_camera.open) {
        g_camera.error_text = "sim camera: already open";
        return {Status::error, EBUSY};
    }
    g_camera.open = true;
    g_camera.counters = CameraCounters{};  // camera.hpp: counters since the last camera_open
    g_camera.error_text = "";
    for (bool& lent : g_camera.lent) {
        lent = false;
    }
    start_streaming();
    *format_out = CameraFormat{sim::kSimCameraWidth, sim::kSimCameraHeight, sim::kSimCameraWidth * 3u,
                               PixelFormat::rgb24};
    return {Status::ok, 0};
}

Status camera_try_dequeue(FrameRef* frame_out, int32_t* os_error_out) {
    *frame_out = FrameRef{nullptr, 0, 0, 0, -1};
    *os_error_out = 0;
    if (!g_camera.open) {
        *os_error_out = EBADF;
        return Status::error;
    }
    if (g_camera.camera == nullptr || g_camera.hung_up) {
        g_camera.error_text = "sim camera: the frame source went away";
        *os_error_out = ENODEV;
        return Status::hang_up;
    }
    if (g_camera.failed) {
        *os_error_out = EIO;
        return Status::error;
    }
    const uint64_t now_us = clock_now_us();
    const uint64_t due = due_frame(now_us);
    if (due <= g_camera.last_frame) {
        return Status::would_block;
    }
    if (g_camera.io_error_pending) {
        g_camera.io_error_pending = false;
        g_camera.failed = true;
        g_camera.error_text = "sim camera: injected I/O error (restart streaming)";
        *os_error_out = EIO;
        return Status::error;
    }
    int slot = -1;
    for (int k = 0; k < kSlots; ++k) {
        if (!g_camera.lent[k]) {
            slot = k;
            break;
        }
    }
    if (slot < 0) {
        // Every buffer is lent: the device could capture none of these.
        g_camera.counters.sequence_gaps += static_cast<uint32_t>(due - g_camera.last_frame);
        g_camera.last_frame = due;
        return Status::would_block;
    }
    g_camera.counters.dropped += static_cast<uint32_t>(due - g_camera.last_frame - 1);
    g_camera.last_frame = due;
    uint8_t* pixels = g_slots.pixels[slot];
    g_camera.developed[slot] = false;
    if (!g_camera.camera->capture(now_us, slot, pixels, sim::kSimCameraFrameBytes)) {
        g_camera.error_text = "sim camera: a capture failed (frame skipped)";
        ++g_camera.counters.error_flagged;
        return Status::would_block;
    }
    g_camera.lent[slot] = true;
    ++g_camera.counters.frames;
    // No data pointer: the pixels are rendered on the first camera_frame_pixels.
    *frame_out = FrameRef{nullptr, sim::kSimCameraFrameBytes, static_cast<uint32_t>(due), now_us, slot};
    return Status::ok;
}

CameraWaiting camera_frame_waiting() {
    if (!g_camera.open || g_camera.camera == nullptr || g_camera.hung_up || g_camera.failed) {
        return CameraWaiting::trouble;  // try_dequeue has something to say
    }
    const uint64_t due = due_frame(clock_now_us());
    if (due <= g_camera.last_frame) {
        return CameraWaiting::nothing;
    }
    // An injected EIO comes with the next due frame, as in try_dequeue.
    return g_camera.io_error_pending ? CameraWaiting::trouble : CameraWaiting::frame;
}

const uint8_t* camera_frame_pixels(const FrameRef& frame) {
    const int slot = frame.buffer_index;
    if (!g_camera.open || slot < 0 || slot >= kSlots || !g_camera.lent[slot] || g_camera.camera == nullptr) {
        return nullptr;
    }
    uint8_t* pixels = g_slots.pixels[slot];
    if (!g_camera.developed[slot]) {
        if (!g_camera.camera->develop(slot, pixels, sim::kSimCameraFrameBytes)) {
            return nullptr;
        }
        g_camera.developed[slot] = true;
    }
    return pixels;
}

void camera_release(const FrameRef& frame) {
    if (frame.buffer_index >= 0 && frame.buffer_index < kSlots) {
        g_camera.lent[frame.buffer_index] = false;
    }
}

OpenResult camera_restart() {
    if (!g_camera.open) {
        return {Status::error, EBADF};
    }
    if (g_camera.camera == nullptr || g_camera.hung_up) {
        return {Status::error, ENODEV};
    }
    ++g_camera.counters.restarts;
    start_streaming();
    return {Status::ok, 0};
}

void camera_close() {
    g_camera.open = false;
    for (bool& lent : g_camera.lent) {
        lent = false;
    }
}

CameraCounters camera_counters() { return g_camera.counters; }

const char* camera_error_text() { return g_camera.error_text; }

}  // namespace hal
