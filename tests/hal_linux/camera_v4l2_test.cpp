// The V4L2 camera (hal/linux/camera_v4l2.cpp) against the fake V4L2 device:
// every error path of opening, negotiating, streaming and recovering.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>

#include "fake_v4l2_device.hpp"
#include "hal/camera.hpp"

namespace {

bool text_has(const char* part) { return std::strstr(hal::camera_error_text(), part) != nullptr; }

}  // namespace

TEST_GROUP(CameraV4l2) {
    fake_v4l2::Config device;
    hal::CameraConfig config;
    hal::CameraFormat format{};
    hal::FrameRef frame{};
    int32_t os_error = 0;

    void setup() override { config.device = device.path; }
    void teardown() override {
        hal::camera_close();
        fake_v4l2::uninstall();
    }
    hal::OpenResult open() {
        fake_v4l2::install(device);
        return hal::camera_open(config, &format);
    }
    void open_ok() {
        const hal::OpenResult r = open();
        if (r.status != hal::Status::ok) FAIL(hal::camera_error_text());
    }
    hal::Status dequeue() { return hal::camera_try_dequeue(&frame, &os_error); }
};

TEST(CameraV4l2, OpensNonBlockingAndStreamsAtTheThesisSize) {
    open_ok();
    const fake_v4l2::State s = fake_v4l2::state();
    CHECK_TRUE((s.open_flags & O_NONBLOCK) != 0);
    CHECK_TRUE((s.open_flags & O_ACCMODE) == O_RDWR);
    LONGS_EQUAL(160, format.width);
    LONGS_EQUAL(120, format.height);
    LONGS_EQUAL(480, format.bytes_per_line);
    CHECK_TRUE(format.format == hal::PixelFormat::rgb24);
    CHECK_TRUE(s.streaming);
    LONGS_EQUAL(4, s.buffers);   // the default ask
    LONGS_EQUAL(4, s.mapped);
    LONGS_EQUAL(4, s.queued);    // every buffer handed to the driver
    LONGS_EQUAL(-1, s.input);    // kept
    LONGS_EQUAL(0, s.standard);  // kept
    STRCMP_EQUAL("", hal::camera_error_text());
}

TEST(CameraV4l2, MissingDeviceIsAnErrorWithErrno) {
    config.device = "/dev/video-missing";
    const hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOENT, r.os_error);
    CHECK_TRUE(text_has("cannot open /dev/video-missing"));
    CHECK_TRUE(hal::camera_try_dequeue(&frame, &os_error) == hal::Status::error);
    LONGS_EQUAL(EBADF, os_error);
}

TEST(CameraV4l2, NotAV4l2DeviceIsRefusedAndClosed) {
    device.querycap_fails = true;
    const hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOTTY, r.os_error);
    CHECK_TRUE(text_has("not a V4L2 device"));
    CHECK_FALSE(fake_v4l2::state().open);
}

TEST(CameraV4l2, NotACaptureDeviceIsRefused) {
    device.device_caps = V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING;
    const hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    CHECK_TRUE(text_has("is not a video capture device"));
    CHECK_FALSE(fake_v4l2::state().open);
}

TEST(CameraV4l2, TheNodesOwnCapsWinOverTheWholeDevices) {
    // The device as a whole captures, this node does not (a metadata node).
    device.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS;
    device.device_caps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
    CHECK_TRUE(open().status == hal::Status::error);
    // Without DEVICE_CAPS the capabilities field is all there is.
    device.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
    device.device_caps = 0;
    open_ok();
}

TEST(CameraV4l2, NoStreamingIsRefused) {
    device.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
    const hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    CHECK_TRUE(text_has("cannot stream"));
}

TEST(CameraV4l2, SelectsTheFramegrabbersInputAndStandard) {
    device.inputs = 4;
    config.input = 2;
    config.standard = hal::VideoStandard::pal;
    open_ok();
    LONGS_EQUAL(2, fake_v4l2::state().input);
    CHECK_TRUE(fake_v4l2::state().standard == V4L2_STD_PAL);
    config.standard = hal::VideoStandard::ntsc;
    open_ok();
    CHECK_TRUE(fake_v4l2::state().standard == V4L2_STD_NTSC);
}

TEST(CameraV4l2, AMissingInputOrStandardIsAnError) {
    device.inputs = 1;
    config.input = 3;
    hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(EINVAL, r.os_error);
    CHECK_TRUE(text_has("cannot select input 3"));
    CHECK_FALSE(fake_v4l2::state().open);
    config.input = -1;
    device.standards = 0;  // a webcam: no analogue standards
    config.standard = hal::VideoStandard::ntsc;
    r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENODATA, r.os_error);
    CHECK_TRUE(text_has("NTSC"));
}

TEST(CameraV4l2, PrefersRgbThenBgrThenYuyv) {
    device.formats[0] = V4L2_PIX_FMT_YUYV;
    device.formats[1] = V4L2_PIX_FMT_BGR24;
    device.format_count = 2;
    open_ok();
    CHECK_TRUE(format.format == hal::PixelFormat::bgr24);
    LONGS_EQUAL(V4L2_PIX_FMT_BGR24, fake_v4l2::state().pix.pixelformat);
    device.format_count = 1;  // YUYV only
    open_ok();
    CHECK_TRUE(format.format == hal::PixelFormat::yuyv);
    LONGS_EQUAL(320, format.bytes_per_line);
}

TEST(CameraV4l2, AnOldDriverThatRefusesInsteadOfSubstitutingStillNegotiates) {
    device.formats[0] = V4L2_PIX_FMT_YUYV;
    device.s_fmt_rejects_unknown = true;
    open_ok();
    CHECK_TRUE(format.format == hal::PixelFormat::yuyv);
}

TEST(CameraV4l2, UnsupportedFormatsAreRefusedByName) {
    device.formats[0] = V4L2_PIX_FMT_MJPEG;
    const hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(EINVAL, r.os_error);
    STRCMP_EQUAL("/dev/video-fake: unsupported pixel format 'MJPG': the driver offers none of RGB3, BGR3, YUYV",
                 hal::camera_error_text());
    CHECK_FALSE(fake_v4l2::state().open);
    LONGS_EQUAL(0, fake_v4l2::state().mapped);
}

TEST(CameraV4l2, TheAdjustedFormatIsHonoured) {
    device.formats[0] = V4L2_PIX_FMT_YUYV;
    device.forced_width = 640;
    device.forced_height = 480;
    device.row_padding_bytes = 64;
    open_ok();
    LONGS_EQUAL(640, format.width);
    LONGS_EQUAL(480, format.height);
    LONGS_EQUAL(640 * 2 + 64, format.bytes_per_line);  // the stride padding
    CHECK_TRUE(format.format == hal::PixelFormat::yuyv);
    CHECK_TRUE(fake_v4l2::push_frame(0, 0, 7));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    LONGS_EQUAL((640 * 2 + 64) * 480, frame.bytes);
}

TEST(CameraV4l2, StridePaddingIsReportedAndTheFrameIsComplete) {
    device.row_padding_bytes = 32;
    open_ok();
    LONGS_EQUAL(160 * 3 + 32, format.bytes_per_line);
    CHECK_TRUE(fake_v4l2::push_frame(5, 0, 1));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    CHECK_TRUE(frame.bytes >= static_cast<size_t>(format.bytes_per_line) * 119 + 160 * 3);
}

TEST(CameraV4l2, EmptyQueueIsWouldBlock) {
    open_ok();
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    LONGS_EQUAL(0, os_error);
    LONGS_EQUAL(-1, frame.buffer_index);
    CHECK_TRUE(frame.data == nullptr);
}

TEST(CameraV4l2, AFrameIsLentUntilReleasedAndThenRequeued) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(0, 0, 0x11));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    CHECK_TRUE(frame.buffer_index >= 0);
    CHECK_TRUE(frame.data == fake_v4l2::buffer_memory(static_cast<uint32_t>(frame.buffer_index)));
    LONGS_EQUAL(0x11, frame.data[0]);
    LONGS_EQUAL(0, frame.sequence);
    LONGS_EQUAL(12000000, frame.timestamp_us);
    LONGS_EQUAL(3, fake_v4l2::state().queued);
    const hal::FrameRef lent = frame;
    // A second dequeue while lent is the caller's mistake, reported.
    CHECK_TRUE(dequeue() == hal::Status::error);
    LONGS_EQUAL(EBUSY, os_error);
    hal::camera_release(lent);
    LONGS_EQUAL(4, fake_v4l2::state().queued);
    hal::camera_release(lent);  // twice: ignored
    LONGS_EQUAL(4, fake_v4l2::state().queued);
    LONGS_EQUAL(1, hal::camera_counters().frames);
}

TEST(CameraV4l2, SaysWhatIsWaitingWithoutDequeuing) {
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::trouble);  // not open
    open_ok();
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::nothing);
    CHECK_TRUE(fake_v4l2::push_frame(0, 0, 0x11));
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::frame);
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::frame);  // still there
    CHECK_TRUE(dequeue() == hal::Status::ok);
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::nothing);
    hal::camera_release(frame);
    fake_v4l2::unplug();
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::trouble);
}

TEST(CameraV4l2, ALentFramesPixelsAreItsBuffer) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(0, 0, 0x42));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    POINTERS_EQUAL(frame.data, hal::camera_frame_pixels(frame));
    LONGS_EQUAL(0x42, hal::camera_frame_pixels(frame)[0]);
    hal::camera_release(frame);
    CHECK_TRUE(hal::camera_frame_pixels(frame) == nullptr);  // no longer lent
}

TEST(CameraV4l2, DrainsToTheNewestFrameAndRequeuesTheOlderAtOnce) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(0, 0, 0x10));
    CHECK_TRUE(fake_v4l2::push_frame(1, 0, 0x20));
    CHECK_TRUE(fake_v4l2::push_frame(2, 0, 0x30));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    LONGS_EQUAL(2, frame.sequence);
    LONGS_EQUAL(0x30, frame.data[0]);
    LONGS_EQUAL(3, fake_v4l2::state().queued);  // the two older are back already
    LONGS_EQUAL(2, hal::camera_counters().dropped);
    LONGS_EQUAL(0, hal::camera_counters().sequence_gaps);
    hal::camera_release(frame);
    LONGS_EQUAL(4, fake_v4l2::state().queued);
}

TEST(CameraV4l2, EveryBufferFullStillDrainsWithinOneCall) {
    open_ok();
    for (uint32_t i = 0; i < 4; ++i) CHECK_TRUE(fake_v4l2::push_frame(i));
    CHECK_FALSE(fake_v4l2::push_frame(4));  // no buffer left: lost at the driver
    CHECK_TRUE(dequeue() == hal::Status::ok);
    LONGS_EQUAL(3, frame.sequence);
    LONGS_EQUAL(3, hal::camera_counters().dropped);
}

TEST(CameraV4l2, ErrorFlaggedAndShortFramesAreSkippedAndCounted) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(0, 0, 0x10));
    CHECK_TRUE(fake_v4l2::push_frame(1, V4L2_BUF_FLAG_ERROR, 0x20));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    LONGS_EQUAL(0, frame.sequence);  // the damaged newer one is not the newest good one
    LONGS_EQUAL(1, hal::camera_counters().error_flagged);
    hal::camera_release(frame);
    CHECK_TRUE(fake_v4l2::push_frame(2, V4L2_BUF_FLAG_ERROR));
    CHECK_TRUE(fake_v4l2::push_frame(3, 0, 0, 100));  // short: 100 bytes
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    LONGS_EQUAL(3, hal::camera_counters().error_flagged);
    LONGS_EQUAL(4, fake_v4l2::state().queued);
}

TEST(CameraV4l2, SequenceGapsAreCounted) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(10));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    hal::camera_release(frame);
    CHECK_TRUE(fake_v4l2::push_frame(11));
    CHECK_TRUE(fake_v4l2::push_frame(15));  // 12, 13, 14 never arrived
    CHECK_TRUE(dequeue() == hal::Status::ok);
    hal::camera_release(frame);
    LONGS_EQUAL(3, hal::camera_counters().sequence_gaps);
    LONGS_EQUAL(1, hal::camera_counters().dropped);
}

TEST(CameraV4l2, EioIsReportedAndARestartRecoversWithEveryBufferRequeued) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(0));
    CHECK_TRUE(dequeue() == hal::Status::ok);  // lent across the error
    fake_v4l2::fail_dequeue(EIO);
    hal::camera_release(frame);
    CHECK_TRUE(dequeue() == hal::Status::error);
    LONGS_EQUAL(EIO, os_error);
    CHECK_TRUE(text_has("restart streaming"));
    CHECK_TRUE(hal::camera_restart().status == hal::Status::ok);
    const fake_v4l2::State s = fake_v4l2::state();
    LONGS_EQUAL(1, s.stream_offs);
    LONGS_EQUAL(2, s.stream_ons);
    LONGS_EQUAL(4, s.queued);
    LONGS_EQUAL(1, hal::camera_counters().restarts);
    CHECK_TRUE(fake_v4l2::push_frame(0, 0, 0x77));  // the counter starts again: no gap
    CHECK_TRUE(dequeue() == hal::Status::ok);
    LONGS_EQUAL(0x77, frame.data[0]);
    LONGS_EQUAL(0, hal::camera_counters().sequence_gaps);
}

TEST(CameraV4l2, ARestartTakesBackALentFrame) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(0));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    const hal::FrameRef stale = frame;
    CHECK_TRUE(hal::camera_restart().status == hal::Status::ok);
    LONGS_EQUAL(4, fake_v4l2::state().queued);
    hal::camera_release(stale);  // from before the restart: ignored, not queued twice
    LONGS_EQUAL(4, fake_v4l2::state().queued);
    CHECK_TRUE(dequeue() == hal::Status::would_block);
}

TEST(CameraV4l2, EnodevIsAHangUp) {
    open_ok();
    fake_v4l2::fail_dequeue(ENODEV);
    CHECK_TRUE(dequeue() == hal::Status::hang_up);
    LONGS_EQUAL(ENODEV, os_error);
}

TEST(CameraV4l2, PollhupIsAHangUpAndCloseGivesEverythingBack) {
    open_ok();
    fake_v4l2::unplug();
    CHECK_TRUE(dequeue() == hal::Status::hang_up);
    LONGS_EQUAL(ENODEV, os_error);
    CHECK_TRUE(text_has("POLLHUP"));
    hal::camera_close();
    const fake_v4l2::State s = fake_v4l2::state();
    CHECK_FALSE(s.open);
    LONGS_EQUAL(0, s.mapped);
    LONGS_EQUAL(1, s.closes);
}

TEST(CameraV4l2, CloseStopsStreamingUnmapsAndFreesTheBuffers) {
    open_ok();
    hal::camera_close();
    const fake_v4l2::State s = fake_v4l2::state();
    LONGS_EQUAL(1, s.stream_offs);
    LONGS_EQUAL(0, s.mapped);
    LONGS_EQUAL(0, s.buffers);
    CHECK_FALSE(s.open);
    hal::camera_close();  // twice: nothing more
    LONGS_EQUAL(1, fake_v4l2::state().closes);
}

TEST(CameraV4l2, ReopeningAfterAHangUpStartsAfresh) {
    open_ok();
    CHECK_TRUE(fake_v4l2::push_frame(0));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    hal::camera_close();
    CHECK_TRUE(hal::camera_open(config, &format).status == hal::Status::ok);
    LONGS_EQUAL(2, fake_v4l2::state().opens);
    LONGS_EQUAL(0, hal::camera_counters().frames);  // counters since this open
    LONGS_EQUAL(4, fake_v4l2::state().queued);
}

TEST(CameraV4l2, BufferCountIsCappedByTheTable) {
    config.buffer_count = 20;
    open_ok();
    LONGS_EQUAL(8, fake_v4l2::state().buffers);
    config.buffer_count = 2;
    device.granted_buffers = 10;  // the driver insists on more than the table holds
    const hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOMEM, r.os_error);
    CHECK_TRUE(text_has("insists on 10 buffers"));
    CHECK_FALSE(fake_v4l2::state().open);
}

TEST(CameraV4l2, StreamingSetupFailuresCleanUp) {
    device.reqbufs_error = EINVAL;  // no MMAP streaming
    hal::OpenResult r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    CHECK_TRUE(text_has("VIDIOC_REQBUFS"));
    device.reqbufs_error = 0;
    device.mmap_fails = true;
    r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOMEM, r.os_error);
    CHECK_TRUE(text_has("mmap"));
    CHECK_FALSE(fake_v4l2::state().open);
    device.mmap_fails = false;
    device.streamon_error = EIO;
    r = open();
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(EIO, r.os_error);
    CHECK_TRUE(text_has("STREAMON"));
    CHECK_FALSE(fake_v4l2::state().open);
    LONGS_EQUAL(0, fake_v4l2::state().mapped);
}

TEST(CameraV4l2, PixelFormatNames) {
    STRCMP_EQUAL("rgb24", hal::pixel_format_name(hal::PixelFormat::rgb24));
    STRCMP_EQUAL("bgr24", hal::pixel_format_name(hal::PixelFormat::bgr24));
    STRCMP_EQUAL("yuyv", hal::pixel_format_name(hal::PixelFormat::yuyv));
}
