// The fake camera: a queue of pushed frames and injected faults (see
// camera_fake.hpp).
#include "fakes/camera_fake.hpp"

#include <cerrno>
#include <string>

namespace {

struct PushedFrame {
    std::vector<uint8_t> bytes;
    uint32_t sequence;
};

struct FakeCamera {
    hal::CameraFormat format{160, 120, 480, hal::PixelFormat::rgb24};
    bool open = false;
    int failing_opens = 0;
    int32_t open_error = 0;
    std::string text;
    std::vector<PushedFrame> queue;  // a vector: an empty one holds no heap memory
    PushedFrame lent;
    bool is_lent = false;
    bool injected = false;
    hal::Status injected_status = hal::Status::ok;
    int32_t injected_error = 0;
    bool hung_up = false;
    int32_t restart_error = 0;
    int opens = 0;
    int closes = 0;
    int restarts = 0;
    int releases = 0;
    int pixel_reads = 0;
    bool fail_pixels = false;
    hal::CameraConfig config;
    hal::CameraCounters counters{};
};

FakeCamera g_camera;

}  // namespace

namespace fake {
namespace camera {

void reset() {
    // Give the heap back explicitly: moving an empty string into a long one
    // keeps the long one's buffer (and CppUTest would see a leak).
    g_camera.text.clear();
    g_camera.text.shrink_to_fit();
    g_camera = FakeCamera{};
}
void set_format(const hal::CameraFormat& format) { g_camera.format = format; }
void fail_opens(int count, int32_t os_error, const char* text) {
    g_camera.failing_opens = count;
    g_camera.open_error = os_error;
    g_camera.text = text;
}
void push_frame(const std::vector<uint8_t>& bytes, uint32_t sequence) {
    g_camera.queue.push_back(PushedFrame{bytes, sequence});
}
std::vector<uint8_t> solid_frame(const hal::CameraFormat& format, uint8_t r, uint8_t g, uint8_t b) {
    std::vector<uint8_t> bytes(static_cast<size_t>(format.bytes_per_line) * format.height, 0xEE);
    for (uint32_t row = 0; row < format.height; ++row) {
        uint8_t* line = &bytes[static_cast<size_t>(row) * format.bytes_per_line];
        for (uint32_t col = 0; col < format.width; ++col) {
            switch (format.format) {
                case hal::PixelFormat::rgb24:
                    line[3 * col] = r; line[3 * col + 1] = g; line[3 * col + 2] = b;
                    break;
                case hal::PixelFormat::bgr24:
                    line[3 * col] = b; line[3 * col + 1] = g; line[3 * col + 2] = r;
                    break;
                case hal::PixelFormat::yuyv: {
                    // BT.601 limited range, the inverse of the driver's conversion.
                    const int y = ((66 * r + 129 * g + 25 * b + 128) >> 8) + 16;
                    const int u = ((-38 * r - 74 * g + 112 * b + 128) >> 8) + 128;
                    const int v = ((112 * r - 94 * g - 18 * b + 128) >> 8) + 128;
                    line[2 * col] = static_cast<uint8_t>(y);
                    line[2 * col + 1] = static_cast<uint8_t>(col % 2 == 0 ? u : v);
                    break;
                }
            }
        }
    }
    return bytes;
}
void push_solid(uint8_t r, uint8_t g, uint8_t b, uint32_t sequence) {
    push_frame(solid_frame(g_camera.format, r, g, b), sequence);
}
void inject_dequeue(hal::Status status, int32_t os_error) {
    g_camera.injected = true;
    g_camera.injected_status = status;
    g_camera.injected_error = os_error;
}
void hang_up() { g_camera.hung_up = true; }
void fail_next_restart(int32_t os_error) { g_camera.restart_error = os_error; }
bool is_open() { return g_camera.open; }
int opens() { return g_camera.opens; }
int closes() { return g_camera.closes; }
int restarts() { return g_camera.restarts; }
int releases() { return g_camera.releases; }
int pixel_reads() { return g_camera.pixel_reads; }
void fail_next_pixels() { g_camera.fail_pixels = true; }
bool frame_lent() { return g_camera.is_lent; }
const hal::CameraConfig& last_config() { return g_camera.config; }

}  // namespace camera
}  // namespace fake

namespace hal {

OpenResult camera_open(const CameraConfig& config, CameraFormat* format_out) {
    ++g_camera.opens;
    g_camera.config = config;
    g_camera.open = false;
    if (g_camera.failing_opens > 0) {
        --g_camera.failing_opens;
        return {Status::error, g_camera.open_error};
    }
    g_camera.open = true;
    g_camera.hung_up = false;
    g_camera.is_lent = false;
    g_camera.counters = CameraCounters{};
    g_camera.text.clear();
    *format_out = g_camera.format;
    return {Status::ok, 0};
}

Status camera_try_dequeue(FrameRef* frame_out, int32_t* os_error_out) {
    *frame_out = FrameRef{nullptr, 0, 0, 0, -1};
    *os_error_out = 0;
    if (!g_camera.open) {
        *os_error_out = EBADF;
        return Status::error;
    }
    if (g_camera.is_lent) {
        *os_error_out = EBUSY;
        return Status::error;
    }
    if (g_camera.hung_up) {
        *os_error_out = ENODEV;
        return Status::hang_up;
    }
    if (g_camera.injected) {
        g_camera.injected = false;
        *os_error_out = g_camera.injected_error;
        return g_camera.injected_status;
    }
    if (g_camera.queue.empty()) {
        return Status::would_block;
    }
    g_camera.counters.dropped += static_cast<uint32_t>(g_camera.queue.size() - 1);
    g_camera.lent = g_camera.queue.back();
    g_camera.queue.clear();
    g_camera.is_lent = true;
    ++g_camera.counters.frames;
    // No data pointer, as the simulator's frames: the pixels come only
    // through camera_frame_pixels (which counts the reads).
    *frame_out = FrameRef{nullptr, g_camera.lent.bytes.size(), g_camera.lent.sequence, 0, 0};
    return Status::ok;
}

void camera_release(const FrameRef& frame) {
    if (frame.buffer_index == 0 && g_camera.is_lent) {
        g_camera.is_lent = false;
        ++g_camera.releases;
    }
}

CameraWaiting camera_frame_waiting() {
    if (!g_camera.open || g_camera.hung_up || g_camera.injected) {
        return CameraWaiting::trouble;
    }
    return g_camera.queue.empty() ? CameraWaiting::nothing : CameraWaiting::frame;
}

const uint8_t* camera_frame_pixels(const FrameRef& frame) {
    if (!g_camera.open || !g_camera.is_lent || frame.buffer_index != 0) {
        return nullptr;
    }
    if (g_camera.fail_pixels) {
        g_camera.fail_pixels = false;
        return nullptr;
    }
    ++g_camera.pixel_reads;
    return g_camera.lent.bytes.data();
}

OpenResult camera_restart() {
    ++g_camera.restarts;
    if (g_camera.restart_error != 0) {
        const int32_t error = g_camera.restart_error;
        g_camera.restart_error = 0;
        return {Status::error, error};
    }
    g_camera.is_lent = false;
    ++g_camera.counters.restarts;
    return {Status::ok, 0};
}

void camera_close() {
    if (g_camera.open) {
        ++g_camera.closes;
    }
    g_camera.open = false;
    g_camera.is_lent = false;
}

CameraCounters camera_counters() { return g_camera.counters; }

const char* camera_error_text() { return g_camera.text.c_str(); }

}  // namespace hal
