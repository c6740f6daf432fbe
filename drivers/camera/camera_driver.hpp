//! \file camera_driver.hpp
//! The camera above the HAL: frames into the firmware's 160x120 RGB image,
//! and the policy that keeps a missing or failing camera from ever stopping
//! the superloop.
//!
//! Calling rate: poll() once per camera task tick. Reads only through
//! hal/camera.hpp; time comes in as now_us arguments. Never blocks.
//! Memory: everything inside the object (one FrameImage, 57.6 KB, plus a few
//! hundred bytes): declare it FW_STATIC. No heap. Not reentrant.
//!
//! Frames: whatever the device negotiated (RGB24, BGR24 or YUYV, any
//! bytes_per_line, any size) is converted in one pass into a FrameImage of
//! kFrameWidth x kFrameHeight: each output pixel is the rounded mean of the
//! source pixels its box covers (a 640x480 grabber gives 4x4 boxes; a
//! smaller source repeats pixels). YUYV is BT.601 limited range, in integer
//! arithmetic (x256). The app reads the latest frame PX4-style: keep the
//! generation you last read, check updated(seen), then latest() or copy().
//!
//! Converted when read: poll() takes the newest frame from the HAL and holds
//! it (one at most, lent by the HAL) until the app reads it, when it is
//! converted and given back, or until a newer one is waiting
//! (hal::camera_frame_waiting), when it is given back unread (before an
//! error or a hang-up it is converted instead, and kept). The firmware
//! reads one frame a control cycle (10 Hz) of the camera's 30, so two in three
//! are never converted (a 640x480 YUYV frame's box averaging on the robot; the
//! whole render in the simulator, whose frames are rendered when read).
//! Closing the camera converts a frame still held, so the last one taken is
//! kept.
//!
//! States and the retry policy:
//! - off: disabled (--camera none) or after end().
//! - no_camera: not opened yet, or opening failed (missing device, not a
//!   capture device, unsupported format); retried with back-off.
//! - ok: streaming. EIO: camera_restart() at once (counted); more than
//!   max_restarts_in_a_row restarts without a good frame between, a failed
//!   restart, hang_up or any other error: close, state retrying.
//! - retrying: lost after having worked; reopened with back-off.
//! Back-off: first_retry_us (1 s) after a loss or a first failure, doubled
//! after each failed attempt up to max_retry_us (8 s); reset by success.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/camera.hpp"
#include "vision/image.hpp"

namespace drv {
namespace camera {

enum class CameraState : uint8_t { off, ok, no_camera, retrying, };

const char* camera_state_name(CameraState state);

struct CameraDriverConfig {
    hal::CameraConfig camera;
    bool enabled = true;                 //!< false: --camera none
    uint64_t first_retry_us = 1000000;   //!< 1 s: long enough not to hammer a vanished USB device
    uint64_t max_retry_us = 8000000;     //!< 8 s: a replugged camera is back within this
    //! EIO restarts without a good frame between before giving up on the
    //! stream and reopening the device (vivid's fatal streaming error, a
    //! grabber that lost sync for good).
    uint32_t max_restarts_in_a_row = 3;
};

struct CameraStats {
    uint32_t frames;            //!< taken from the HAL and published (generation)
    uint32_t frames_read;       //!< of those, converted for the app
    uint32_t frames_unread;     //!< of those, given back unread when a newer one came
    uint32_t open_attempts;
    uint32_t open_failures;     //!< camera_open failed, or the format was unusable
    uint32_t hang_ups;
    uint32_t io_errors;         //!< EIO from the device
    uint32_t restarts;          //!< successful camera_restart calls
    uint32_t restart_failures;
    uint32_t other_errors;      //!< any other dequeue error (then a reopen)
    uint32_t bad_frames;        //!< frames shorter than the format says, or whose pixels the HAL
                                //!< could not give when read, skipped
    hal::CameraCounters hal;    //!< the HAL's counters summed over every session
};

//! What convert_frame made of a frame.
enum class ConvertStatus : uint8_t { ok, bad_format, short_frame, };

//! True if frames of `format` can be converted; otherwise *why_out says why.
bool format_usable(const hal::CameraFormat& format, const char** why_out);

//! Converts one frame of `format` (`bytes` long) into `out` (any size), by
//! box averaging as described above.
ConvertStatus convert_frame(const hal::CameraFormat& format, const uint8_t* data, size_t bytes,
                            const app::vision::RgbView& out);

//! The bytes a complete frame of `format` occupies (the last row needs no padding).
size_t frame_bytes_needed(const hal::CameraFormat& format);

class CameraDriver {
public:
    //! Room for the reason text: a HAL message (192) and a prefix.
    static constexpr size_t kReason_bytes = 240;

    //! Starts the driver; the first poll() at or after now_us opens the camera.
    void begin(const CameraDriverConfig& config, uint64_t now_us);
    //! One tick: open or reopen when due, else take at most one frame.
    void poll(uint64_t now_us);
    //! Closes the camera; state off.
    void end();

    //! 0 until the first frame; +1 for every frame published.
    uint32_t generation() const { return generation_; }
    bool updated(uint32_t seen_generation) const { return generation_ != seen_generation; }
    //! The latest frame (generation()), converted on its first read; valid
    //! until the next poll(). nullptr when there is none yet, or when it could
    //! not be read (its pixels lost: counted in bad_frames; a frame given back
    //! unread because the next one was waiting, which then failed to arrive).
    const app::vision::FrameImage* latest();
    //! Copies latest() into `out`; returns its generation, 0 when there is none.
    uint32_t copy(app::vision::FrameImage* out);
    //! The latest frame's (generation()'s) device counter and capture time.
    uint32_t frame_sequence() const { return frame_sequence_; }
    uint64_t frame_timestamp_us() const { return frame_timestamp_us_; }

    CameraState state() const { return state_; }
    //! Why the state is what it is ("" when streaming without trouble).
    const char* reason() const { return reason_; }
    //! What the device delivers (valid while ok).
    const hal::CameraFormat& format() const { return format_; }
    CameraStats stats() const;
    //! When the next open attempt is due (while no_camera or retrying).
    uint64_t next_attempt_us() const { return next_attempt_us_; }

private:
    void try_open(uint64_t now_us);
    void service(uint64_t now_us);
    void lose(uint64_t now_us);
    void schedule_retry(uint64_t now_us);
    void close_session();
    void convert_held();
    void give_back_held();
    void set_reason(const char* prefix, const char* detail);

    CameraDriverConfig config_{};
    CameraState state_ = CameraState::off;
    bool session_open_ = false;
    bool ever_ok_ = false;
    uint64_t next_attempt_us_ = 0;
    uint64_t retry_delay_us_ = 0;
    uint32_t restarts_in_a_row_ = 0;
    hal::CameraFormat format_{};
    CameraStats stats_{};
    hal::CameraCounters hal_base_{};  // closed sessions' HAL counters
    uint32_t generation_ = 0;
    uint32_t image_generation_ = 0;  // the frame image_ holds (0: none)
    bool holding_ = false;           // held_ is lent to us, not converted yet
    hal::FrameRef held_{nullptr, 0, 0, 0, -1};
    uint32_t frame_sequence_ = 0;
    uint64_t frame_timestamp_us_ = 0;
    char reason_[kReason_bytes] = "";
    app::vision::FrameImage image_;
};

}  // namespace camera
}  // namespace drv
