// The camera driver (see camera_driver.hpp).
#include "camera/camera_driver.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace drv {
namespace camera {
namespace {

using app::vision::Rgb;
using app::vision::RgbView;

uint32_t bytes_per_pixel(hal::PixelFormat format) { return format == hal::PixelFormat::yuyv ? 2u : 3u; }

uint8_t clamp_shift8(int32_t value) {
    if (value < 0) {
        return 0;
    }
    const int32_t shifted = value >> 8;
    return static_cast<uint8_t>(shifted > 255 ? 255 : shifted);
}

// BT.601 limited range to RGB, coefficients x256: R = 1.164(Y-16) +
// 1.596(V-128), G = 1.164(Y-16) - 0.391(U-128) - 0.813(V-128), B =
// 1.164(Y-16) + 2.018(U-128) (../shared/docs/vision-v4l2.md section 4.3).
Rgb yuv_to_rgb(int32_t y, int32_t u, int32_t v) {
    const int32_t c = 298 * (y - 16) + 128;  // +128: round the >> 8
    const int32_t d = u - 128;
    const int32_t e = v - 128;
    return Rgb{clamp_shift8(c + 409 * e), clamp_shift8(c - 100 * d - 208 * e), clamp_shift8(c + 516 * d)};
}

// One source pixel of a row, per format.
// kSameLayout: the source row is already an array of Rgb (image.hpp packs
// Rgb as the three bytes R, G, B), so a row converts by copying its bytes.
struct RgbReader {
    static constexpr bool kSameLayout = true;
    static Rgb at(const uint8_t* row, uint32_t x) { return Rgb{row[3 * x], row[3 * x + 1], row[3 * x + 2]}; }
};
struct BgrReader {
    static constexpr bool kSameLayout = false;
    static Rgb at(const uint8_t* row, uint32_t x) { return Rgb{row[3 * x + 2], row[3 * x + 1], row[3 * x]}; }
};
struct YuyvReader {
    static constexpr bool kSameLayout = false;
    // Y0 U Y1 V: the pair's U and V serve both pixels.
    static Rgb at(const uint8_t* row, uint32_t x) {
        const uint32_t pair = (x & ~1u) * 2u;
        return yuv_to_rgb(row[2 * x], row[pair + 1], row[pair + 3]);
    }
};

// Output index i of n covers source [first, end) of m (at least one pixel).
struct Span {
    uint32_t first;
    uint32_t end;
};
Span span_of(uint32_t i, uint32_t n, uint32_t m) {
    const uint32_t first = static_cast<uint32_t>(static_cast<uint64_t>(i) * m / n);
    uint32_t end = static_cast<uint32_t>(static_cast<uint64_t>(i + 1u) * m / n);
    if (end <= first) {
        end = first + 1u;
    }
    return Span{first, end};
}

template <typename Reader>
void convert_boxes(const hal::CameraFormat& format, const uint8_t* data, const RgbView& out) {
    const uint32_t out_width = static_cast<uint32_t>(out.width);
    const uint32_t out_height = static_cast<uint32_t>(out.height);
    for (uint32_t row = 0; row < out_height; ++row) {
        const Span rows = span_of(row, out_height, format.height);
        Rgb* out_row = out.row_pointer(static_cast<int>(row));
        for (uint32_t col = 0; col < out_width; ++col) {
            const Span cols = span_of(col, out_width, format.width);
            uint32_t r = 0;
            uint32_t g = 0;
            uint32_t b = 0;
            for (uint32_t y = rows.first; y < rows.end; ++y) {
                const uint8_t* src = data + static_cast<size_t>(y) * format.bytes_per_line;
                for (uint32_t x = cols.first; x < cols.end; ++x) {
                    const Rgb pixel = Reader::at(src, x);
                    r += pixel.r;
                    g += pixel.g;
                    b += pixel.b;
                }
            }
            const uint32_t count = (rows.end - rows.first) * (cols.end - cols.first);
            const uint32_t half = count / 2u;
            out_row[col] = Rgb{static_cast<uint8_t>((r + half) / count), static_cast<uint8_t>((g + half) / count),
                               static_cast<uint8_t>((b + half) / count)};
        }
    }
}

// The same sizes (the thesis' 160x120, which the simulator delivers): every
// box is one pixel, so the frame is converted pixel by pixel in one pass,
// with none of the boxes' spans and divisions (4x faster per frame); rgb24
// rows are copied whole.
template <typename Reader>
void convert_same_size(const hal::CameraFormat& format, const uint8_t* data, const RgbView& out) {
    const uint32_t width = static_cast<uint32_t>(out.width);
    for (uint32_t row = 0; row < static_cast<uint32_t>(out.height); ++row) {
        const uint8_t* src = data + static_cast<size_t>(row) * format.bytes_per_line;
        Rgb* out_row = out.row_pointer(static_cast<int>(row));
        if constexpr (Reader::kSameLayout) {
            // rgb24 (the simulator's format): the same bytes in the same order.
            std::memcpy(out_row, src, static_cast<size_t>(width) * sizeof(Rgb));
            continue;
        }
        for (uint32_t col = 0; col < width; ++col) {
            out_row[col] = Reader::at(src, col);
        }
    }
}

template <typename Reader>
void convert(const hal::CameraFormat& format, const uint8_t* data, const RgbView& out) {
    if (format.width == static_cast<uint32_t>(out.width) && format.height == static_cast<uint32_t>(out.height)) {
        convert_same_size<Reader>(format, data, out);
    } else {
        convert_boxes<Reader>(format, data, out);
    }
}

}  // namespace

const char* camera_state_name(CameraState state) {
    switch (state) {
        case CameraState::off: return "off";
        case CameraState::ok: return "ok";
        case CameraState::no_camera: return "no_camera";
        case CameraState::retrying: return "retrying";
    }
    return "unknown";
}

size_t frame_bytes_needed(const hal::CameraFormat& format) {
    if (format.height == 0) {
        return 0;
    }
    return static_cast<size_t>(format.bytes_per_line) * (format.height - 1u) +
           static_cast<size_t>(format.width) * bytes_per_pixel(format.format);
}

bool format_usable(const hal::CameraFormat& format, const char** why_out) {
    if (format.width == 0 || format.height == 0) {
        *why_out = "the device reports an empty frame size";
        return false;
    }
    if (format.bytes_per_line < format.width * bytes_per_pixel(format.format)) {
        *why_out = "bytes_per_line is shorter than a row";
        return false;
    }
    if (format.format == hal::PixelFormat::yuyv && format.width % 2u != 0) {
        *why_out = "YUYV with an odd width (pixels come in pairs)";
        return false;
    }
    return true;
}

ConvertStatus convert_frame(const hal::CameraFormat& format, const uint8_t* data, size_t bytes,
                            const RgbView& out) {
    const char* why = nullptr;
    if (!format_usable(format, &why) || out.width <= 0 || out.height <= 0) {
        return ConvertStatus::bad_format;
    }
    if (data == nullptr || bytes < frame_bytes_needed(format)) {
        return ConvertStatus::short_frame;
    }
    switch (format.format) {
        case hal::PixelFormat::rgb24: convert<RgbReader>(format, data, out); break;
        case hal::PixelFormat::bgr24: convert<BgrReader>(format, data, out); break;
        case hal::PixelFormat::yuyv: convert<YuyvReader>(format, data, out); break;
    }
    return ConvertStatus::ok;
}

void CameraDriver::begin(const CameraDriverConfig& config, uint64_t now_us) {
    end();
    config_ = config;
    stats_ = CameraStats{};
    hal_base_ = hal::CameraCounters{};
    ever_ok_ = false;
    retry_delay_us_ = config_.first_retry_us;
    next_attempt_us_ = now_us;
    restarts_in_a_row_ = 0;
    generation_ = 0;
    image_generation_ = 0;
    frame_sequence_ = 0;
    frame_timestamp_us_ = 0;
    image_.set_size(app::vision::kFrameWidth, app::vision::kFrameHeight);
    if (!config_.enabled) {
        state_ = CameraState::off;
        set_reason("disabled", "");
        return;
    }
    state_ = CameraState::no_camera;
    set_reason("not opened yet", "");
}

void CameraDriver::end() {
    close_session();
    state_ = CameraState::off;
}

const app::vision::FrameImage* CameraDriver::latest() {
    convert_held();
    return generation_ != 0 && image_generation_ == generation_ ? &image_ : nullptr;
}

uint32_t CameraDriver::copy(app::vision::FrameImage* out) {
    const app::vision::FrameImage* frame = latest();
    if (frame == nullptr) {
        return 0;
    }
    out->set_size(frame->width, frame->height);
    std::memcpy(out->pixels, frame->pixels, sizeof frame->pixels);
    return generation_;
}

// The held frame into image_, and back to the HAL.
void CameraDriver::convert_held() {
    if (!holding_) {
        return;
    }
    const uint8_t* pixels = hal::camera_frame_pixels(held_);
    const ConvertStatus converted = pixels != nullptr ? convert_frame(format_, pixels, held_.bytes, image_.view())
                                                      : ConvertStatus::short_frame;
    give_back_held();
    if (converted != ConvertStatus::ok) {
        ++stats_.bad_frames;
        set_reason("a frame's pixels could not be read, skipped", "");
        return;
    }
    ++stats_.frames_read;
    image_generation_ = generation_;
}

void CameraDriver::give_back_held() {
    if (holding_) {
        hal::camera_release(held_);
        holding_ = false;
    }
}

CameraStats CameraDriver::stats() const {
    CameraStats stats = stats_;
    stats.hal = hal_base_;
    if (session_open_) {
        const hal::CameraCounters now = hal::camera_counters();
        stats.hal.frames += now.frames;
        stats.hal.dropped += now.dropped;
        stats.hal.error_flagged += now.error_flagged;
        stats.hal.sequence_gaps += now.sequence_gaps;
        stats.hal.restarts += now.restarts;
    }
    return stats;
}

void CameraDriver::poll(uint64_t now_us) {
    switch (state_) {
        case CameraState::off: return;
        case CameraState::no_camera:
        case CameraState::retrying:
            if (now_us >= next_attempt_us_) {
                try_open(now_us);
            }
            return;
        case CameraState::ok: service(now_us); return;
    }
}

void CameraDriver::try_open(uint64_t now_us) {
    ++stats_.open_attempts;
    hal::CameraFormat format{};
    const hal::OpenResult opened = hal::camera_open(config_.camera, &format);
    if (opened.status != hal::Status::ok) {
        ++stats_.open_failures;
        const char* text = hal::camera_error_text();
        set_reason("cannot open the camera: ", text[0] != '\0' ? text : hal::os_error_text(opened.os_error));
        state_ = ever_ok_ ? CameraState::retrying : CameraState::no_camera;
        schedule_retry(now_us);
        return;
    }
    session_open_ = true;
    const char* why = nullptr;
    if (!format_usable(format, &why)) {
        ++stats_.open_failures;
        close_session();
        set_reason("unusable camera format: ", why);
        state_ = ever_ok_ ? CameraState::retrying : CameraState::no_camera;
        schedule_retry(now_us);
        return;
    }
    format_ = format;
    state_ = CameraState::ok;
    ever_ok_ = true;
    retry_delay_us_ = config_.first_retry_us;
    restarts_in_a_row_ = 0;
    set_reason("", "");
}

void CameraDriver::service(uint64_t now_us) {
    // One frame lent at a time: the one held goes back unread only for a
    // newer one; before an error or a hang-up it is kept (converted), as the
    // last frame through an outage.
    if (holding_) {
        const hal::CameraWaiting waiting = hal::camera_frame_waiting();
        if (waiting == hal::CameraWaiting::nothing) {
            return;
        }
        if (waiting == hal::CameraWaiting::frame) {
            give_back_held();
            ++stats_.frames_unread;
        } else {
            convert_held();
        }
    }
    hal::FrameRef frame{};
    int32_t os_error = 0;
    const hal::Status status = hal::camera_try_dequeue(&frame, &os_error);
    switch (status) {
        case hal::Status::would_block: return;
        case hal::Status::ok: {
            if (frame.bytes < frame_bytes_needed(format_)) {
                hal::camera_release(frame);
                ++stats_.bad_frames;
                set_reason("frame shorter than its format, skipped", "");
                return;
            }
            held_ = frame;
            holding_ = true;
            ++generation_;
            ++stats_.frames;
            frame_sequence_ = frame.sequence;
            frame_timestamp_us_ = frame.timestamp_us;
            restarts_in_a_row_ = 0;
            reason_[0] = '\0';  // a good frame: nothing to explain
            return;
        }
        case hal::Status::hang_up:
            ++stats_.hang_ups;
            set_reason("camera gone: ", hal::camera_error_text());
            lose(now_us);
            return;
        case hal::Status::error: break;
    }
    if (os_error == EIO) {
        ++stats_.io_errors;
        if (restarts_in_a_row_ >= config_.max_restarts_in_a_row) {
            set_reason("repeated EIO, reopening: ", hal::camera_error_text());
            lose(now_us);
            return;
        }
        const hal::OpenResult restarted = hal::camera_restart();
        if (restarted.status != hal::Status::ok) {
            ++stats_.restart_failures;
            set_reason("restart after EIO failed: ", hal::camera_error_text());
            lose(now_us);
            return;
        }
        ++stats_.restarts;
        ++restarts_in_a_row_;
        set_reason("streaming restarted after EIO", "");
        return;
    }
    ++stats_.other_errors;
    const char* text = hal::camera_error_text();
    set_reason("camera error, reopening: ", text[0] != '\0' ? text : hal::os_error_text(os_error));
    lose(now_us);
}

void CameraDriver::lose(uint64_t now_us) {
    close_session();
    state_ = CameraState::retrying;
    retry_delay_us_ = config_.first_retry_us;
    schedule_retry(now_us);
}

void CameraDriver::schedule_retry(uint64_t now_us) {
    next_attempt_us_ = now_us + retry_delay_us_;
    const uint64_t doubled = retry_delay_us_ * 2u;
    retry_delay_us_ = doubled > config_.max_retry_us ? config_.max_retry_us : doubled;
}

void CameraDriver::close_session() {
    if (!session_open_) {
        return;
    }
    // The last frame taken is kept (a capture tool's, a lost device's).
    convert_held();
    const hal::CameraCounters now = hal::camera_counters();
    hal_base_.frames += now.frames;
    hal_base_.dropped += now.dropped;
    hal_base_.error_flagged += now.error_flagged;
    hal_base_.sequence_gaps += now.sequence_gaps;
    hal_base_.restarts += now.restarts;
    hal::camera_close();
    session_open_ = false;
}

void CameraDriver::set_reason(const char* prefix, const char* detail) {
    (void)std::snprintf(reason_, sizeof reason_, "%s%s", prefix, detail);
}

}  // namespace camera
}  // namespace drv
