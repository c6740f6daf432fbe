// The simulation HAL's camera (hal/sim/camera_sim.cpp) on the fake clock:
// frames at the configured rate in virtual time, sequence numbers and
// timestamps, newest first (dropped), no free buffer (gaps), failed captures
// (error_flagged), EIO until restart, hang-up.
//
// Not in a Makefile binary yet: it needs hal/sim/camera_sim.cpp in
// SIM_TEST_OBJ (the fake clock stands in for the virtual one); then it moves
// to tests/unit/sim/.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <cstring>

#include "fakes/fake_hal.hpp"
#include "hal/camera.hpp"
#include "sim_device.hpp"

namespace {

// Each capture's frame is filled with its capture number, when developed.
class PatternCamera final : public hal::sim::SimCamera {
public:
    bool capture(uint64_t now_us, int slot, uint8_t*, size_t bytes) override {
        ++calls;
        last_now_us = now_us;
        last_bytes = bytes;
        if (fail) {
            return false;
        }
        taken[slot] = calls;
        return true;
    }
    bool develop(int slot, uint8_t* rgb, size_t bytes) override {
        ++develops;
        if (fail_develop) {
            return false;
        }
        std::memset(rgb, taken[slot] & 0xFF, bytes);
        return true;
    }
    int calls = 0;  // captures
    int develops = 0;
    int taken[hal::sim::kSimCameraSlots] = {};
    uint64_t last_now_us = 0;
    size_t last_bytes = 0;
    bool fail = false;
    bool fail_develop = false;
};

constexpr uint64_t kStart_us = 5000000;

}  // namespace

TEST_GROUP(SimCameraHal) {
    PatternCamera camera;
    hal::CameraFormat format{};
    hal::FrameRef frame{};
    int32_t os_error = 0;

    void setup() override {
        fake::clock::reset(kStart_us);
        hal::sim::set_camera_fps(30);
        hal::sim::attach_camera(&camera);
    }
    void teardown() override {
        hal::camera_close();
        hal::sim::attach_camera(nullptr);
    }
    hal::Status dequeue() { return hal::camera_try_dequeue(&frame, &os_error); }
};

TEST(SimCameraHal, OpensOnlyWithAFrameSource) {
    hal::sim::attach_camera(nullptr);
    hal::OpenResult r = hal::camera_open(hal::CameraConfig{}, &format);
    CHECK(r.status == hal::Status::error);
    CHECK_EQUAL(ENODEV, r.os_error);
    STRCMP_CONTAINS("no frame source", hal::camera_error_text());
    hal::sim::attach_camera(&camera);
    hal::CameraConfig config;
    config.width = 640;  // the device answers with its own size
    config.height = 480;
    r = hal::camera_open(config, &format);
    CHECK(r.status == hal::Status::ok);
    CHECK_EQUAL(160u, format.width);
    CHECK_EQUAL(120u, format.height);
    CHECK_EQUAL(480u, format.bytes_per_line);
    CHECK(format.format == hal::PixelFormat::rgb24);
    CHECK_EQUAL(EBUSY, hal::camera_open(config, &format).os_error);
}

TEST(SimCameraHal, DeliversFramesAtTheRateInVirtualTime) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    CHECK(dequeue() == hal::Status::would_block);
    CHECK_EQUAL(-1, frame.buffer_index);
    fake::clock::advance_us(33333);  // frame 1 is due at 33333.3 us
    CHECK(dequeue() == hal::Status::would_block);
    fake::clock::advance_us(1);
    CHECK(dequeue() == hal::Status::ok);
    CHECK_EQUAL(1u, frame.sequence);
    CHECK_EQUAL(kStart_us + 33334, frame.timestamp_us);
    CHECK_EQUAL(kStart_us + 33334, camera.last_now_us);
    CHECK_EQUAL(hal::sim::kSimCameraFrameBytes, frame.bytes);
    CHECK_EQUAL(57600u, camera.last_bytes);
    CHECK(frame.data == nullptr);  // rendered when read
    CHECK_EQUAL(0, camera.develops);
    const uint8_t* pixels = hal::camera_frame_pixels(frame);
    CHECK(pixels != nullptr);
    CHECK_EQUAL(1, pixels[0]);
    CHECK_EQUAL(1, camera.develops);
    hal::camera_release(frame);
    CHECK(dequeue() == hal::Status::would_block);  // one frame per period
    // One second: 30 frames.
    int frames = 1;
    for (int ms = 0; ms < 1000; ++ms) {
        fake::clock::advance_us(1000);
        if (dequeue() == hal::Status::ok) {
            ++frames;
            hal::camera_release(frame);
        }
    }
    CHECK_EQUAL(31, frames);
    CHECK_EQUAL(31u, frame.sequence);
    CHECK_EQUAL(31u, hal::camera_counters().frames);
    CHECK_EQUAL(0u, hal::camera_counters().dropped);
}

TEST(SimCameraHal, SkipsToTheNewestFrameAndCountsTheDropped) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    fake::clock::advance_us(100001);  // frames 1..3 due
    CHECK(dequeue() == hal::Status::ok);
    CHECK_EQUAL(3u, frame.sequence);
    CHECK_EQUAL(1, camera.calls);  // only the newest is taken
    CHECK_EQUAL(0, camera.develops);  // and not yet rendered
    CHECK_EQUAL(2u, hal::camera_counters().dropped);
}

TEST(SimCameraHal, RendersAFrameOnItsFirstReadOnlyAndOnlyWhileLent) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::ok);
    const uint8_t* first = hal::camera_frame_pixels(frame);
    CHECK(first != nullptr);
    POINTERS_EQUAL(first, hal::camera_frame_pixels(frame));
    CHECK_EQUAL(1, camera.develops);
    hal::camera_release(frame);
    CHECK(hal::camera_frame_pixels(frame) == nullptr);
    hal::FrameRef bogus = frame;
    bogus.buffer_index = hal::sim::kSimCameraSlots;
    CHECK(hal::camera_frame_pixels(bogus) == nullptr);
}

TEST(SimCameraHal, AFrameThatCannotBeRenderedHasNoPixels) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::ok);
    camera.fail_develop = true;
    CHECK(hal::camera_frame_pixels(frame) == nullptr);
}

TEST(SimCameraHal, SaysWhatADequeueWouldGiveWithoutTakingIt) {
    using hal::CameraWaiting;
    CHECK(hal::camera_frame_waiting() == CameraWaiting::trouble);  // closed: the dequeue says EBADF
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    CHECK(hal::camera_frame_waiting() == CameraWaiting::nothing);
    fake::clock::advance_us(33334);
    CHECK(hal::camera_frame_waiting() == CameraWaiting::frame);
    CHECK(hal::camera_frame_waiting() == CameraWaiting::frame);  // asking takes nothing
    CHECK(dequeue() == hal::Status::ok);
    hal::camera_release(frame);
    CHECK(hal::camera_frame_waiting() == CameraWaiting::nothing);
    hal::sim::camera_inject_io_error();
    CHECK(hal::camera_frame_waiting() == CameraWaiting::nothing);  // the EIO comes with the next frame
    fake::clock::advance_us(33334);
    CHECK(hal::camera_frame_waiting() == CameraWaiting::trouble);
    CHECK(dequeue() == hal::Status::error);
    CHECK(hal::camera_frame_waiting() == CameraWaiting::trouble);  // EIO until restarted
    CHECK(hal::camera_restart().status == hal::Status::ok);
    CHECK(hal::camera_frame_waiting() == CameraWaiting::nothing);
    hal::sim::camera_hang_up();
    CHECK(hal::camera_frame_waiting() == CameraWaiting::trouble);
}

TEST(SimCameraHal, LosesFramesWhenEveryBufferIsLent) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    hal::FrameRef held[3];
    for (int k = 0; k < 3; ++k) {
        fake::clock::advance_us(33334);
        CHECK(dequeue() == hal::Status::ok);
        held[k] = frame;
    }
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::would_block);
    CHECK_EQUAL(1u, hal::camera_counters().sequence_gaps);
    hal::camera_release(held[0]);
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::ok);
    CHECK_EQUAL(5u, frame.sequence);
    CHECK_EQUAL(held[0].buffer_index, frame.buffer_index);
}

TEST(SimCameraHal, SkipsAFailedCaptureAsErrorFlagged) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    camera.fail = true;
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::would_block);
    CHECK_EQUAL(1u, hal::camera_counters().error_flagged);
    camera.fail = false;
    CHECK(dequeue() == hal::Status::would_block);  // that frame is gone
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::ok);
    CHECK_EQUAL(2u, frame.sequence);
}

TEST(SimCameraHal, FailsWithEioUntilRestarted) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    hal::sim::camera_inject_io_error();
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::error);
    CHECK_EQUAL(EIO, os_error);
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::error);
    CHECK(hal::camera_restart().status == hal::Status::ok);
    CHECK_EQUAL(1u, hal::camera_counters().restarts);
    CHECK(dequeue() == hal::Status::would_block);
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::ok);
    CHECK_EQUAL(1u, frame.sequence);  // streaming restarted: so did the counter
}

TEST(SimCameraHal, HangsUpUntilReattached) {
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    hal::sim::camera_hang_up();
    fake::clock::advance_us(33334);
    CHECK(dequeue() == hal::Status::hang_up);
    CHECK_EQUAL(ENODEV, os_error);
    hal::camera_close();
    CHECK_EQUAL(ENODEV, hal::camera_open(hal::CameraConfig{}, &format).os_error);
    hal::sim::attach_camera(&camera);
    CHECK(hal::camera_open(hal::CameraConfig{}, &format).status == hal::Status::ok);
    CHECK_EQUAL(0u, hal::camera_counters().frames);  // counters since the last open
}

TEST(SimCameraHal, ReportsEbadfWhenClosed) {
    CHECK(dequeue() == hal::Status::error);
    CHECK_EQUAL(EBADF, os_error);
    CHECK_EQUAL(EBADF, hal::camera_restart().os_error);
}
