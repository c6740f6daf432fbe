// The ppm:DIR camera (hal/linux/camera_ppm.cpp) on real temporary
// directories: name order, delivered once, draining to the newest, replay of
// every file, bad files counted and skipped with the reason kept.
#include <CppUTest/TestHarness.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "hal/camera.hpp"

namespace {

std::string p6(uint32_t width, uint32_t height, uint8_t fill) {
    std::string file = "P6\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
    file += std::string(static_cast<size_t>(width) * height * 3, static_cast<char>(fill));
    return file;
}

bool text_has(const char* part) { return std::strstr(hal::camera_error_text(), part) != nullptr; }

}  // namespace

TEST_GROUP(CameraPpm) {
    char directory[64] = {};
    hal::CameraConfig config;
    hal::CameraFormat format{};
    hal::FrameRef frame{};
    int32_t os_error = 0;

    void setup() override {
        std::snprintf(directory, sizeof directory, "/tmp/b21r-ppm-XXXXXX");
        CHECK_TRUE(mkdtemp(directory) != nullptr);
        config.device = directory;
        config.ppm_directory = true;
    }
    void teardown() override {
        hal::camera_close();
        const std::string command = std::string("rm -rf ") + directory;
        CHECK_EQUAL(0, std::system(command.c_str()));
    }
    // Written as a live writer does: a temporary name, then rename.
    void write(const std::string& name, const std::string& contents) {
        const std::string path = std::string(directory) + "/" + name;
        const std::string temporary = path + ".tmp";
        FILE* file = std::fopen(temporary.c_str(), "wb");
        CHECK_TRUE(file != nullptr);
        CHECK_EQUAL(contents.size(), std::fwrite(contents.data(), 1, contents.size(), file));
        CHECK_EQUAL(0, std::fclose(file));
        CHECK_EQUAL(0, std::rename(temporary.c_str(), path.c_str()));
    }
    void open_ok() {
        const hal::OpenResult r = hal::camera_open(config, &format);
        if (r.status != hal::Status::ok) FAIL(hal::camera_error_text());
    }
    hal::Status dequeue() { return hal::camera_try_dequeue(&frame, &os_error); }
    // Dequeues one frame and releases it; its first byte.
    int take() {
        const hal::Status status = dequeue();
        if (status != hal::Status::ok) return -1;
        const int first = frame.data[0];
        hal::camera_release(frame);
        return first;
    }
};

TEST(CameraPpm, AMissingDirectoryIsAnOpenError) {
    config.device = "/tmp/b21r-no-such-directory";
    const hal::OpenResult r = hal::camera_open(config, &format);
    CHECK_TRUE(r.status == hal::Status::error);
    LONGS_EQUAL(ENOENT, r.os_error);
    CHECK_TRUE(text_has("cannot open the directory"));
}

TEST(CameraPpm, AnEmptyDirectoryOpensAtTheAskedSizeAndWouldBlock) {
    open_ok();
    LONGS_EQUAL(160, format.width);
    LONGS_EQUAL(120, format.height);
    LONGS_EQUAL(480, format.bytes_per_line);
    CHECK_TRUE(format.format == hal::PixelFormat::rgb24);
    CHECK_TRUE(dequeue() == hal::Status::would_block);
}

TEST(CameraPpm, TheFormatComesFromTheNewestFileAtOpen) {
    write("frame-000001.ppm", p6(320, 240, 9));
    open_ok();
    LONGS_EQUAL(320, format.width);
    LONGS_EQUAL(240, format.height);
    LONGS_EQUAL(9, take());
}

TEST(CameraPpm, DeliversEachFileOnceDrainingToTheNewest) {
    open_ok();
    write("frame-000001.ppm", p6(160, 120, 1));
    LONGS_EQUAL(1, take());
    CHECK_TRUE(dequeue() == hal::Status::would_block);  // at most once
    write("frame-000002.ppm", p6(160, 120, 2));
    write("frame-000003.ppm", p6(160, 120, 3));
    write("frame-000004.ppm", p6(160, 120, 4));
    CHECK_TRUE(dequeue() == hal::Status::ok);
    LONGS_EQUAL(4, frame.data[0]);
    LONGS_EQUAL(4, frame.sequence);  // from the name
    LONGS_EQUAL(160 * 120 * 3, frame.bytes);
    hal::camera_release(frame);
    const hal::CameraCounters c = hal::camera_counters();
    LONGS_EQUAL(2, c.frames);
    LONGS_EQUAL(2, c.dropped);
    LONGS_EQUAL(0, c.sequence_gaps);
}

TEST(CameraPpm, SaysWhetherANewerFileWaitsWithoutTakingIt) {
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::trouble);  // not open
    open_ok();
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::nothing);
    write("frame-000001.ppm", p6(160, 120, 1));
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::frame);
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::frame);  // not taken by asking
    CHECK_TRUE(dequeue() == hal::Status::ok);
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::nothing);
    POINTERS_EQUAL(frame.data, hal::camera_frame_pixels(frame));
    LONGS_EQUAL(1, hal::camera_frame_pixels(frame)[0]);
    hal::camera_release(frame);
    CHECK_TRUE(hal::camera_frame_pixels(frame) == nullptr);  // no longer lent
    const std::string command = std::string("rm -rf ") + directory;
    CHECK_EQUAL(0, std::system(command.c_str()));
    CHECK_TRUE(hal::camera_frame_waiting() == hal::CameraWaiting::trouble);  // the directory is gone
}

TEST(CameraPpm, EveryFileModeReplaysInNameOrder) {
    write("frame-000003.ppm", p6(160, 120, 3));
    write("frame-000001.ppm", p6(160, 120, 1));
    write("frame-000002.ppm", p6(160, 120, 2));
    config.ppm_every_file = true;
    open_ok();
    LONGS_EQUAL(1, take());
    LONGS_EQUAL(2, take());
    LONGS_EQUAL(3, take());
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    LONGS_EQUAL(0, hal::camera_counters().dropped);
}

TEST(CameraPpm, OtherNamesAreIgnored) {
    open_ok();
    write(".hidden.ppm", p6(160, 120, 1));
    write("frame-000001.ppm.tmp", p6(160, 120, 1));
    write("notes.txt", "hello");
    CHECK_EQUAL(0, mkdir((std::string(directory) + "/sub.ppm").c_str(), 0700));
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    LONGS_EQUAL(0, hal::camera_counters().error_flagged);
}

TEST(CameraPpm, SequenceGapsFromTheNumbersInTheNames) {
    config.ppm_every_file = true;
    open_ok();
    write("frame-000001.ppm", p6(160, 120, 1));
    LONGS_EQUAL(1, take());
    write("frame-000005.ppm", p6(160, 120, 5));
    LONGS_EQUAL(5, take());
    LONGS_EQUAL(3, hal::camera_counters().sequence_gaps);
}

TEST(CameraPpm, P3AndOtherMaxvalsAreDecoded) {
    open_ok();
    std::string text = "P3\n# from the grabber\n160 120\n15\n";
    for (int i = 0; i < 160 * 120; ++i) text += "15 0 7\n";
    write("a.ppm", text);
    CHECK_TRUE(dequeue() == hal::Status::ok);
    LONGS_EQUAL(255, frame.data[0]);
    LONGS_EQUAL(0, frame.data[1]);
    LONGS_EQUAL(119, frame.data[2]);
    LONGS_EQUAL(0, frame.sequence);  // no number in the name: the ordinal
    hal::camera_release(frame);
}

TEST(CameraPpm, BadFilesAreCountedAndSkippedWithTheReason) {
    open_ok();
    std::string truncated = p6(160, 120, 1);
    truncated.resize(truncated.size() - 10);
    write("frame-000001.ppm", truncated);
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    CHECK_TRUE(text_has("frame-000001.ppm: truncated pixel data: expected 57600 bytes, got 57590"));
    write("frame-000002.ppm", "GIF89a....");
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    CHECK_TRUE(text_has("frame-000002.ppm: bad magic"));
    write("frame-000003.ppm", p6(80, 60, 3));
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    CHECK_TRUE(text_has("wrong size 80x60, the camera delivers 160x120"));
    write("frame-000004.ppm", std::string("P5\n160 120\n255\n") + std::string(19200, 'x'));
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    CHECK_TRUE(text_has("not a PPM"));
    write("frame-000005.ppm", "");
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    CHECK_TRUE(text_has("empty file"));
    write("frame-000006.ppm", p6(640, 480, 6));
    CHECK_TRUE(dequeue() == hal::Status::would_block);
    CHECK_TRUE(text_has("file too large"));
    LONGS_EQUAL(6, hal::camera_counters().error_flagged);
    // Good frames still come after bad ones.
    write("frame-000007.ppm", p6(160, 120, 7));
    LONGS_EQUAL(7, take());
    LONGS_EQUAL(1, hal::camera_counters().frames);
}

TEST(CameraPpm, ALentFrameMustBeReleasedFirst) {
    open_ok();
    write("frame-000001.ppm", p6(160, 120, 1));
    write("frame-000002.ppm", p6(160, 120, 2));
    config.ppm_every_file = true;
    open_ok();
    CHECK_TRUE(dequeue() == hal::Status::ok);
    const hal::FrameRef lent = frame;
    CHECK_TRUE(dequeue() == hal::Status::error);
    LONGS_EQUAL(EBUSY, os_error);
    hal::camera_release(lent);
    LONGS_EQUAL(2, take());
}

TEST(CameraPpm, TheDirectoryGoingAwayIsAHangUp) {
    open_ok();
    CHECK_EQUAL(0, rmdir(directory));
    CHECK_TRUE(dequeue() == hal::Status::hang_up);
    LONGS_EQUAL(ENOENT, os_error);
    CHECK_EQUAL(0, mkdir(directory, 0700));  // for teardown
}

TEST(CameraPpm, RestartAndCloseAreHarmless) {
    open_ok();
    CHECK_TRUE(hal::camera_restart().status == hal::Status::ok);
    hal::camera_close();
    CHECK_TRUE(dequeue() == hal::Status::error);
    CHECK_TRUE(hal::camera_restart().status == hal::Status::error);
}
