// The camera driver against the fake camera HAL: conversion of every format,
// stride and size; the generation handoff; the retry policy.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "camera/camera_driver.hpp"
#include "fakes/camera_fake.hpp"

using drv::camera::CameraDriver;
using drv::camera::CameraDriverConfig;
using drv::camera::CameraState;
using drv::camera::ConvertStatus;

namespace {

constexpr uint64_t kStart_us = 1000000;
constexpr uint64_t kSecond_us = 1000000;

// The driver is 58 KB: static, as in the firmware.
CameraDriver g_driver;
app::vision::FrameImage g_copy;

bool near(int a, int b, int tolerance) { return std::abs(a - b) <= tolerance; }

bool frame_is(const app::vision::FrameImage& image, int r, int g, int b, int tolerance) {
    for (int i = 0; i < image.width * image.height; ++i) {
        const app::vision::Rgb p = image.pixels[i];
        if (!near(p.r, r, tolerance) || !near(p.g, g, tolerance) || !near(p.b, b, tolerance)) return false;
    }
    return true;
}

// The driver's latest frame, which must be there.
const app::vision::FrameImage& latest_frame() {
    const app::vision::FrameImage* frame = g_driver.latest();
    CHECK_TRUE(frame != nullptr);
    return *frame;
}

}  // namespace

TEST_GROUP(CameraDriver) {
    CameraDriverConfig config;
    uint64_t now_us = kStart_us;

    void setup() override { fake::camera::reset(); }
    void teardown() override {
        g_driver.end();
        fake::camera::reset();
    }
    void start() {
        g_driver.begin(config, now_us);
        g_driver.poll(now_us);
    }
    void tick(uint64_t advance_us = 10000) {
        now_us += advance_us;
        g_driver.poll(now_us);
    }
};

TEST(CameraDriver, OpensOnTheFirstPollAndPublishesFramesWithAGeneration) {
    config.camera.device = "/dev/video3";
    start();
    CHECK_TRUE(g_driver.state() == CameraState::ok);
    STRCMP_EQUAL("", g_driver.reason());
    STRCMP_EQUAL("/dev/video3", fake::camera::last_config().device);
    LONGS_EQUAL(0, g_driver.generation());
    CHECK_FALSE(g_driver.updated(0));
    tick();  // nothing yet: would_block
    LONGS_EQUAL(0, g_driver.generation());
    fake::camera::push_solid(200, 100, 50, 7);
    tick();
    LONGS_EQUAL(1, g_driver.generation());
    CHECK_TRUE(g_driver.updated(0));
    LONGS_EQUAL(7, g_driver.frame_sequence());
    CHECK_TRUE(fake::camera::frame_lent());  // held until read
    LONGS_EQUAL(1, g_driver.copy(&g_copy));
    LONGS_EQUAL(160, g_copy.width);
    LONGS_EQUAL(120, g_copy.height);
    CHECK_TRUE(frame_is(g_copy, 200, 100, 50, 0));
    CHECK_FALSE(fake::camera::frame_lent());  // given back once read
    LONGS_EQUAL(1, g_driver.stats().frames);
    LONGS_EQUAL(1, g_driver.stats().hal.frames);
}

TEST(CameraDriver, BgrIsSwappedIntoRgb) {
    fake::camera::set_format(hal::CameraFormat{160, 120, 480, hal::PixelFormat::bgr24});
    start();
    fake::camera::push_solid(10, 20, 30);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 10, 20, 30, 0));
}

TEST(CameraDriver, YuyvIsConvertedWithBt601) {
    fake::camera::set_format(hal::CameraFormat{160, 120, 320, hal::PixelFormat::yuyv});
    start();
    fake::camera::push_solid(255, 0, 0);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 255, 0, 0, 3));
    fake::camera::push_solid(0, 0, 255);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 0, 0, 255, 3));
    fake::camera::push_solid(128, 128, 128);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 128, 128, 128, 2));
    LONGS_EQUAL(3, g_driver.generation());
}

TEST(CameraDriver, YuyvKnownValues) {
    // Y=235 U=V=128: white; Y=16: black; the pair shares U and V.
    const hal::CameraFormat format{2, 1, 4, hal::PixelFormat::yuyv};
    const uint8_t white_black[] = {235, 128, 16, 128};
    app::vision::Rgb out[2];
    CHECK_TRUE(drv::camera::convert_frame(format, white_black, 4, app::vision::RgbView{out, 2, 1, 2}) ==
               ConvertStatus::ok);
    LONGS_EQUAL(255, out[0].r);
    LONGS_EQUAL(255, out[0].g);
    LONGS_EQUAL(255, out[0].b);
    LONGS_EQUAL(0, out[1].r);
    LONGS_EQUAL(0, out[1].b);
    // Y=81 U=90 V=240: BT.601 red.
    const uint8_t red[] = {81, 90, 81, 240};
    CHECK_TRUE(drv::camera::convert_frame(format, red, 4, app::vision::RgbView{out, 2, 1, 2}) == ConvertStatus::ok);
    CHECK_TRUE(near(out[0].r, 255, 2));
    CHECK_TRUE(near(out[0].g, 0, 2));
    CHECK_TRUE(near(out[0].b, 0, 2));
}

TEST(CameraDriver, AFrameAlready160x120IsConvertedPixelForPixelInEveryFormat) {
    // A pattern with a different value in every pixel and channel, in rows
    // padded past the width: each output pixel is its own source pixel.
    constexpr uint32_t kWidth = 160, kHeight = 120, kPad = 16;
    static app::vision::FrameImage image;
    std::vector<uint8_t> bytes((kWidth * 3 + kPad) * kHeight, 0xEE);
    auto value = [](uint32_t row, uint32_t col, uint32_t c) { return static_cast<uint8_t>(row * 7 + col * 3 + c * 101); };
    for (uint32_t row = 0; row < kHeight; ++row)
        for (uint32_t col = 0; col < kWidth; ++col)
            for (uint32_t c = 0; c < 3; ++c) bytes[row * (kWidth * 3 + kPad) + col * 3 + c] = value(row, col, c);
    const hal::CameraFormat rgb{kWidth, kHeight, kWidth * 3 + kPad, hal::PixelFormat::rgb24};
    CHECK_TRUE(drv::camera::convert_frame(rgb, bytes.data(), bytes.size(), image.view()) == ConvertStatus::ok);
    const hal::CameraFormat bgr{kWidth, kHeight, kWidth * 3 + kPad, hal::PixelFormat::bgr24};
    static app::vision::FrameImage swapped;
    CHECK_TRUE(drv::camera::convert_frame(bgr, bytes.data(), bytes.size(), swapped.view()) == ConvertStatus::ok);
    for (uint32_t row = 0; row < kHeight; ++row) {
        for (uint32_t col = 0; col < kWidth; ++col) {
            const app::vision::Rgb p = image.pixels[row * kWidth + col];
            const app::vision::Rgb q = swapped.pixels[row * kWidth + col];
            LONGS_EQUAL(value(row, col, 0), p.r);
            LONGS_EQUAL(value(row, col, 1), p.g);
            LONGS_EQUAL(value(row, col, 2), p.b);
            LONGS_EQUAL(value(row, col, 2), q.r);
            LONGS_EQUAL(value(row, col, 0), q.b);
        }
    }
    // YUYV: each pixel its own Y with its pair's U and V (BT.601, as above).
    const hal::CameraFormat yuyv{kWidth, kHeight, kWidth * 2 + kPad, hal::PixelFormat::yuyv};
    CHECK_TRUE(drv::camera::convert_frame(yuyv, bytes.data(), bytes.size(), image.view()) == ConvertStatus::ok);
    auto clamp = [](int v) { return v < 0 ? 0 : (v >> 8) > 255 ? 255 : v >> 8; };
    for (uint32_t row = 0; row < kHeight; ++row) {
        const uint8_t* src = bytes.data() + row * (kWidth * 2 + kPad);
        for (uint32_t col = 0; col < kWidth; ++col) {
            const int c = 298 * (src[2 * col] - 16) + 128;
            const int d = src[(col & ~1u) * 2 + 1] - 128, e = src[(col & ~1u) * 2 + 3] - 128;
            const app::vision::Rgb p = image.pixels[row * kWidth + col];
            LONGS_EQUAL(clamp(c + 409 * e), p.r);
            LONGS_EQUAL(clamp(c - 100 * d - 208 * e), p.g);
            LONGS_EQUAL(clamp(c + 516 * d), p.b);
        }
    }
}

TEST(CameraDriver, PaddedRowsAreSkipped) {
    // 0xEE padding must never leak into the image.
    fake::camera::set_format(hal::CameraFormat{160, 120, 480 + 64, hal::PixelFormat::rgb24});
    start();
    fake::camera::push_solid(1, 2, 3);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 1, 2, 3, 0));
}

TEST(CameraDriver, LargerFramesAreAveragedDownTo160x120) {
    const hal::CameraFormat vga{640, 480, 640 * 2 + 128, hal::PixelFormat::yuyv};
    fake::camera::set_format(vga);
    start();
    fake::camera::push_solid(0, 255, 0);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 0, 255, 0, 4));
    // A checkerboard of 4x4 blocks... each output pixel is one block's mean:
    // alternate black and white source columns average to grey.
    const hal::CameraFormat rgb_vga{640, 480, 1920, hal::PixelFormat::rgb24};
    fake::camera::set_format(rgb_vga);
    g_driver.begin(config, now_us);
    g_driver.poll(now_us);
    std::vector<uint8_t> stripes(1920 * 480);
    for (size_t row = 0; row < 480; ++row)
        for (size_t col = 0; col < 640; ++col)
            for (size_t c = 0; c < 3; ++c) stripes[row * 1920 + col * 3 + c] = col % 2 == 0 ? 0 : 255;
    fake::camera::push_frame(stripes);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 128, 128, 128, 0));
}

TEST(CameraDriver, NonIntegerAndSmallerSizesFillEveryPixel) {
    const hal::CameraFormat odd{250, 170, 750, hal::PixelFormat::rgb24};
    std::vector<uint8_t> bytes = fake::camera::solid_frame(odd, 9, 8, 7);
    static app::vision::FrameImage image;
    CHECK_TRUE(drv::camera::convert_frame(odd, bytes.data(), bytes.size(), image.view()) == ConvertStatus::ok);
    CHECK_TRUE(frame_is(image, 9, 8, 7, 0));
    const hal::CameraFormat small{80, 60, 240, hal::PixelFormat::rgb24};
    bytes = fake::camera::solid_frame(small, 4, 5, 6);
    CHECK_TRUE(drv::camera::convert_frame(small, bytes.data(), bytes.size(), image.view()) == ConvertStatus::ok);
    CHECK_TRUE(frame_is(image, 4, 5, 6, 0));
}

TEST(CameraDriver, PositionsArePreservedWhenDecimating) {
    // A 320x240 frame, white only in its top-left 2x2 block: output (0,0).
    const hal::CameraFormat format{320, 240, 960, hal::PixelFormat::rgb24};
    std::vector<uint8_t> bytes(960 * 240, 0);
    for (int row = 0; row < 2; ++row)
        for (int col = 0; col < 2; ++col)
            for (int c = 0; c < 3; ++c) bytes[static_cast<size_t>(row * 960 + col * 3 + c)] = 255;
    static app::vision::FrameImage image;
    CHECK_TRUE(drv::camera::convert_frame(format, bytes.data(), bytes.size(), image.view()) == ConvertStatus::ok);
    LONGS_EQUAL(255, image.pixels[0].r);
    LONGS_EQUAL(0, image.pixels[1].r);
    LONGS_EQUAL(0, image.pixels[160].r);
}

TEST(CameraDriver, ShortFramesAreCountedAndNotPublished) {
    start();
    fake::camera::push_frame(std::vector<uint8_t>(1000, 1));
    tick();
    LONGS_EQUAL(0, g_driver.generation());
    LONGS_EQUAL(1, g_driver.stats().bad_frames);
    CHECK_TRUE(g_driver.state() == CameraState::ok);
    CHECK_FALSE(fake::camera::frame_lent());
}

TEST(CameraDriver, UnusableFormatsAreRefused) {
    const char* why = nullptr;
    CHECK_FALSE(drv::camera::format_usable(hal::CameraFormat{161, 120, 322, hal::PixelFormat::yuyv}, &why));
    CHECK_FALSE(drv::camera::format_usable(hal::CameraFormat{160, 120, 300, hal::PixelFormat::rgb24}, &why));
    CHECK_FALSE(drv::camera::format_usable(hal::CameraFormat{0, 120, 300, hal::PixelFormat::rgb24}, &why));
    fake::camera::set_format(hal::CameraFormat{160, 120, 100, hal::PixelFormat::rgb24});
    start();
    CHECK_TRUE(g_driver.state() == CameraState::no_camera);
    CHECK_TRUE(std::strstr(g_driver.reason(), "unusable camera format") != nullptr);
    CHECK_FALSE(fake::camera::is_open());
    LONGS_EQUAL(1, g_driver.stats().open_failures);
}

TEST(CameraDriver, AMissingCameraIsRetriedWithDoublingBackOff) {
    fake::camera::fail_opens(100, ENOENT, "cannot open /dev/video0: No such file or directory");
    start();
    CHECK_TRUE(g_driver.state() == CameraState::no_camera);
    CHECK_TRUE(std::strstr(g_driver.reason(), "No such file") != nullptr);
    LONGS_EQUAL(1, fake::camera::opens());
    // Attempts at +1 s, +2 s, +4 s, +8 s, +8 s after the previous one.
    const uint64_t delays_s[] = {1, 2, 4, 8, 8};
    int expected_opens = 1;
    for (uint64_t delay : delays_s) {
        tick(delay * kSecond_us - 1);
        LONGS_EQUAL(expected_opens, fake::camera::opens());  // not yet
        tick(1);
        ++expected_opens;
        LONGS_EQUAL(expected_opens, fake::camera::opens());
    }
    LONGS_EQUAL(6, g_driver.stats().open_failures);
    CHECK_TRUE(g_driver.state() == CameraState::no_camera);
}

TEST(CameraDriver, ACameraThatAppearsLaterIsPickedUp) {
    fake::camera::fail_opens(2, ENOENT);
    start();
    tick(kSecond_us);
    CHECK_TRUE(g_driver.state() == CameraState::no_camera);
    tick(2 * kSecond_us);
    CHECK_TRUE(g_driver.state() == CameraState::ok);
    STRCMP_EQUAL("", g_driver.reason());
    CHECK_TRUE(std::strcmp(drv::camera::camera_state_name(g_driver.state()), "ok") == 0);
}

TEST(CameraDriver, EioRestartsTheStream) {
    start();
    fake::camera::inject_dequeue(hal::Status::error, EIO);
    tick();
    CHECK_TRUE(g_driver.state() == CameraState::ok);
    LONGS_EQUAL(1, fake::camera::restarts());
    LONGS_EQUAL(1, g_driver.stats().io_errors);
    LONGS_EQUAL(1, g_driver.stats().restarts);
    CHECK_TRUE(std::strstr(g_driver.reason(), "restarted after EIO") != nullptr);
    fake::camera::push_solid(1, 1, 1);
    tick();
    LONGS_EQUAL(1, g_driver.generation());
    STRCMP_EQUAL("", g_driver.reason());
}

TEST(CameraDriver, RepeatedEioWithoutFramesReopensTheDevice) {
    config.max_restarts_in_a_row = 2;
    start();
    for (int i = 0; i < 3; ++i) {
        fake::camera::inject_dequeue(hal::Status::error, EIO);
        tick();
    }
    LONGS_EQUAL(2, fake::camera::restarts());
    CHECK_TRUE(g_driver.state() == CameraState::retrying);
    CHECK_FALSE(fake::camera::is_open());
    tick(kSecond_us);
    CHECK_TRUE(g_driver.state() == CameraState::ok);
    LONGS_EQUAL(2, fake::camera::opens());
}

TEST(CameraDriver, AFailedRestartReopensTheDevice) {
    start();
    fake::camera::inject_dequeue(hal::Status::error, EIO);
    fake::camera::fail_next_restart(EBUSY);
    tick();
    CHECK_TRUE(g_driver.state() == CameraState::retrying);
    LONGS_EQUAL(1, g_driver.stats().restart_failures);
    LONGS_EQUAL(1, fake::camera::closes());
}

TEST(CameraDriver, AHangUpClosesAndReopensWithBackOff) {
    start();
    fake::camera::push_solid(5, 5, 5);
    tick();
    fake::camera::hang_up();
    tick();
    CHECK_TRUE(g_driver.state() == CameraState::retrying);
    CHECK_TRUE(std::strstr(g_driver.reason(), "camera gone") != nullptr);
    LONGS_EQUAL(1, fake::camera::closes());
    LONGS_EQUAL(1, g_driver.stats().hang_ups);
    fake::camera::fail_opens(1, ENOENT);
    tick(kSecond_us);  // first retry after 1 s: still gone
    CHECK_TRUE(g_driver.state() == CameraState::retrying);
    tick(kSecond_us);  // 2 s after that: not yet
    LONGS_EQUAL(2, fake::camera::opens());
    tick(kSecond_us);
    CHECK_TRUE(g_driver.state() == CameraState::ok);
    // The last frame stays available through the outage.
    LONGS_EQUAL(1, g_driver.generation());
    CHECK_TRUE(frame_is(latest_frame(), 5, 5, 5, 0));
    LONGS_EQUAL(1, g_driver.stats().hal.frames);  // summed over both sessions
}

TEST(CameraDriver, OtherErrorsReopen) {
    start();
    fake::camera::inject_dequeue(hal::Status::error, EINVAL);
    tick();
    CHECK_TRUE(g_driver.state() == CameraState::retrying);
    LONGS_EQUAL(1, g_driver.stats().other_errors);
}

TEST(CameraDriver, DroppedFramesFromTheHalAreReported) {
    start();
    fake::camera::push_solid(1, 1, 1, 1);
    fake::camera::push_solid(2, 2, 2, 2);
    fake::camera::push_solid(3, 3, 3, 3);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 3, 3, 3, 0));
    LONGS_EQUAL(2, g_driver.stats().hal.dropped);
    LONGS_EQUAL(1, g_driver.generation());
}

TEST(CameraDriver, AFrameIsHeldUnconvertedUntilTheAppReadsIt) {
    start();
    fake::camera::push_solid(4, 5, 6, 1);
    tick();
    tick();
    tick();
    LONGS_EQUAL(1, g_driver.generation());
    CHECK_TRUE(fake::camera::frame_lent());
    LONGS_EQUAL(0, fake::camera::pixel_reads());
    CHECK_TRUE(frame_is(latest_frame(), 4, 5, 6, 0));
    LONGS_EQUAL(1, fake::camera::pixel_reads());
    LONGS_EQUAL(1, g_driver.stats().frames_read);
}

TEST(CameraDriver, AFrameNotReadBeforeTheNextOneWaitsIsGivenBackUnread) {
    start();
    fake::camera::push_solid(1, 1, 1, 1);
    tick();
    fake::camera::push_solid(2, 2, 2, 2);
    tick();
    LONGS_EQUAL(2, g_driver.generation());
    LONGS_EQUAL(2, g_driver.frame_sequence());
    LONGS_EQUAL(1, fake::camera::releases());
    LONGS_EQUAL(1, g_driver.stats().frames_unread);
    CHECK_TRUE(frame_is(latest_frame(), 2, 2, 2, 0));
    LONGS_EQUAL(1, fake::camera::pixel_reads());  // the first frame's pixels were never asked for
}

TEST(CameraDriver, AFrameIsConvertedOnceHoweverOftenItIsRead) {
    start();
    fake::camera::push_solid(7, 7, 7);
    tick();
    (void)latest_frame();
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 7, 7, 7, 0));
    LONGS_EQUAL(1, fake::camera::pixel_reads());
    LONGS_EQUAL(1, g_driver.stats().frames_read);
}

TEST(CameraDriver, PixelsTheHalCannotGiveAreCountedAndGiveNoFrame) {
    start();
    fake::camera::push_solid(3, 3, 3);
    tick();
    fake::camera::fail_next_pixels();
    CHECK_TRUE(g_driver.latest() == nullptr);
    LONGS_EQUAL(1, g_driver.stats().bad_frames);
    CHECK_FALSE(fake::camera::frame_lent());
    CHECK_TRUE(std::strstr(g_driver.reason(), "could not be read") != nullptr);
    fake::camera::push_solid(4, 4, 4);
    tick();
    CHECK_TRUE(frame_is(latest_frame(), 4, 4, 4, 0));
}

TEST(CameraDriver, EndingKeepsTheFrameStillHeld) {
    start();
    fake::camera::push_solid(9, 8, 7);
    tick();
    g_driver.end();
    CHECK_FALSE(fake::camera::frame_lent());
    CHECK_TRUE(frame_is(latest_frame(), 9, 8, 7, 0));
}

TEST(CameraDriver, DisabledDoesNothing) {
    config.enabled = false;
    start();
    CHECK_TRUE(g_driver.state() == CameraState::off);
    tick(10 * kSecond_us);
    LONGS_EQUAL(0, fake::camera::opens());
    STRCMP_EQUAL("disabled", g_driver.reason());
}

TEST(CameraDriver, EndClosesTheCamera) {
    start();
    g_driver.end();
    CHECK_TRUE(g_driver.state() == CameraState::off);
    CHECK_FALSE(fake::camera::is_open());
    tick(10 * kSecond_us);
    LONGS_EQUAL(1, fake::camera::opens());
}
