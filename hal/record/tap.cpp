// The tap: every device-facing HAL function, interposed at link time.
//
// The link of b21r-fw and b21r-sim passes `-Wl,--wrap=SYMBOL` for each
// symbol named in a HAL_TAP line below (the Makefile reads them from this
// file), so the firmware's and the drivers' calls of, say, hal::serial_read
// reach tap_serial_read, which calls the implementation linked in (hal/linux
// or hal/sim) through its __real_ name and records the call when
// rec::active(). Neither the firmware nor the implementation changes: the
// same objects run with and without recording. A HAL call made inside
// another (hal/sim's camera reading the clock) passes through the tap too,
// but unrecorded: it is the HAL's own, not the firmware's (rec::Nested).
//
// The symbols are the Itanium C++ ABI's names of the declarations in
// hal/include/hal/{clock,serial,camera,console,system,telemetry_sink,files}.hpp.
// A declaration that changes leaves its __real_ name undefined, and the link
// fails; tests/shell/record_tap.sh fails when a function in those headers has
// no HAL_TAP line here, or no answer in hal/replay.
#include <cstring>

#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/console.hpp"
#include "hal/files.hpp"
#include "hal/serial.hpp"
#include "hal/system.hpp"
#include "hal/telemetry_sink.hpp"
#include "recorder.hpp"

namespace hal {
namespace {

using recording::Kind;

// Declares real_NAME (the implementation) and tap_NAME (the wrapper) for
// one mangled symbol.
#define HAL_TAP(type, name, mangled, parameters)                \
    type real_##name parameters __asm__("__real_" mangled);    \
    type tap_##name parameters __asm__("__wrap_" mangled);

uint64_t s64(int64_t value) { return static_cast<uint64_t>(value); }
uint64_t st(Status status) { return static_cast<uint64_t>(status); }
const uint8_t* bytes_of(const char* text) { return reinterpret_cast<const uint8_t*>(text); }
size_t length_of(const char* text) { return text != nullptr ? std::strlen(text) : 0; }

}  // namespace

// The declarations carry the symbol names; their definitions follow.
HAL_TAP(uint64_t, clock_now_us, "_ZN3hal12clock_now_usEv", ())
HAL_TAP(void, clock_sleep_until_us, "_ZN3hal20clock_sleep_until_usEm", (uint64_t deadline_us))
HAL_TAP(OpenResult, serial_open, "_ZN3hal11serial_openEPKcRKNS_12SerialConfigEPNS_10SerialPortE",
        (const char* path, const SerialConfig& config, SerialPort* port_out))
HAL_TAP(IoResult, serial_read, "_ZN3hal11serial_readENS_10SerialPortEPhm", (SerialPort port, uint8_t* dst, size_t max_bytes))
HAL_TAP(IoResult, serial_write, "_ZN3hal12serial_writeENS_10SerialPortEPKhm",
        (SerialPort port, const uint8_t* src, size_t bytes))
HAL_TAP(Status, serial_settings, "_ZN3hal15serial_settingsENS_10SerialPortEPNS_14SerialSettingsE",
        (SerialPort port, SerialSettings* settings_out))
HAL_TAP(void, serial_close, "_ZN3hal12serial_closeENS_10SerialPortE", (SerialPort port))
HAL_TAP(OpenResult, camera_open, "_ZN3hal11camera_openERKNS_12CameraConfigEPNS_12CameraFormatE",
        (const CameraConfig& config, CameraFormat* format_out))
HAL_TAP(Status, camera_try_dequeue, "_ZN3hal18camera_try_dequeueEPNS_8FrameRefEPi", (FrameRef* frame_out, int32_t* os_error_out))
HAL_TAP(void, camera_release, "_ZN3hal14camera_releaseERKNS_8FrameRefE", (const FrameRef& frame))
HAL_TAP(CameraWaiting, camera_frame_waiting, "_ZN3hal20camera_frame_waitingEv", ())
HAL_TAP(const uint8_t*, camera_frame_pixels, "_ZN3hal19camera_frame_pixelsERKNS_8FrameRefE", (const FrameRef& frame))
HAL_TAP(OpenResult, camera_restart, "_ZN3hal14camera_restartEv", ())
HAL_TAP(void, camera_close, "_ZN3hal12camera_closeEv", ())
HAL_TAP(CameraCounters, camera_counters, "_ZN3hal15camera_countersEv", ())
HAL_TAP(const char*, camera_error_text, "_ZN3hal17camera_error_textEv", ())
HAL_TAP(OpenResult, console_open, "_ZN3hal12console_openEPKc", (const char* spec))
HAL_TAP(IoResult, console_read, "_ZN3hal12console_readEPcm", (char* dst, size_t max_bytes))
HAL_TAP(size_t, console_write, "_ZN3hal13console_writeEPKcm", (const char* src, size_t bytes))
HAL_TAP(void, console_flush, "_ZN3hal13console_flushEv", ())
HAL_TAP(uint32_t, console_dropped_bytes, "_ZN3hal21console_dropped_bytesEv", ())
HAL_TAP(void, console_close, "_ZN3hal13console_closeEv", ())
HAL_TAP(bool, stop_requested, "_ZN3hal14stop_requestedEv", ())
HAL_TAP(int, stop_signal, "_ZN3hal11stop_signalEv", ())
HAL_TAP(OpenResult, telemetry_sink_open, "_ZN3hal19telemetry_sink_openEPKcbPb",
        (const char* path, bool truncate, bool* was_empty))
HAL_TAP(IoResult, telemetry_sink_write, "_ZN3hal20telemetry_sink_writeEPKcm", (const char* src, size_t bytes))
HAL_TAP(bool, telemetry_sink_is_open, "_ZN3hal22telemetry_sink_is_openEv", ())
HAL_TAP(void, telemetry_sink_close, "_ZN3hal20telemetry_sink_closeEv", ())
HAL_TAP(OpenResult, file_write_whole, "_ZN3hal16file_write_wholeEPKcPKvm", (const char* path, const void* data, size_t bytes))
HAL_TAP(void, file_remove, "_ZN3hal11file_removeEPKc", (const char* path))

// ---- the clock ----------------------------------------------------------------------

uint64_t tap_clock_now_us() {
    if (!rec::active()) {
        return real_clock_now_us();
    }
    uint64_t now_us = 0;
    {
        const rec::Nested nested;
        now_us = real_clock_now_us();
    }
    const uint64_t fields[] = {now_us};
    rec::append(Kind::clock_now, fields, 1);
    return now_us;
}

void tap_clock_sleep_until_us(uint64_t deadline_us) {
    if (rec::active()) {
        const uint64_t fields[] = {deadline_us};
        rec::append(Kind::clock_sleep, fields, 1);
        rec::before_sleep();
    }
    const rec::Nested nested;
    real_clock_sleep_until_us(deadline_us);
}

// ---- the serial port -------------------------------------------------------------------

OpenResult tap_serial_open(const char* path, const SerialConfig& config, SerialPort* port_out) {
    if (!rec::active()) {
        return real_serial_open(path, config, port_out);
    }
    OpenResult r{};
    {
        const rec::Nested nested;
        r = real_serial_open(path, config, port_out);
    }
    const uint64_t fields[] = {config.baud_hz, st(r.status), s64(r.os_error), s64(port_out->index)};
    rec::append(Kind::serial_open, fields, 4, bytes_of(path), length_of(path));
    return r;
}

IoResult tap_serial_read(SerialPort port, uint8_t* dst, size_t max_bytes) {
    if (!rec::active()) {
        return real_serial_read(port, dst, max_bytes);
    }
    IoResult r{};
    {
        const rec::Nested nested;
        r = real_serial_read(port, dst, max_bytes);
    }
    const uint64_t fields[] = {s64(port.index), max_bytes, st(r.status), s64(r.os_error)};
    rec::append(Kind::serial_read, fields, 4, dst, r.status == Status::ok ? r.bytes : 0);
    return r;
}

IoResult tap_serial_write(SerialPort port, const uint8_t* src, size_t bytes) {
    if (!rec::active()) {
        return real_serial_write(port, src, bytes);
    }
    IoResult r{};
    {
        const rec::Nested nested;
        r = real_serial_write(port, src, bytes);
    }
    const uint64_t fields[] = {s64(port.index), st(r.status), r.bytes, s64(r.os_error)};
    rec::append(Kind::serial_write, fields, 4, src, bytes);
    return r;
}

Status tap_serial_settings(SerialPort port, SerialSettings* settings_out) {
    if (!rec::active()) {
        return real_serial_settings(port, settings_out);
    }
    Status status = Status::error;
    {
        const rec::Nested nested;
        status = real_serial_settings(port, settings_out);
    }
    // On failure the implementation leaves *settings_out alone: nothing to keep.
    const SerialSettings s = status == Status::ok ? *settings_out : SerialSettings{};
    const uint64_t flags = (s.hardware_flow_control ? 1u : 0u) | (s.software_flow_control ? 2u : 0u) | (s.raw ? 4u : 0u);
    const uint64_t fields[] = {s64(port.index), st(status),  s.baud_in_hz,  s.baud_out_hz,
                               s.data_bits,      static_cast<uint64_t>(s.parity), s.stop_bits, flags};
    rec::append(Kind::serial_settings, fields, 8);
    return status;
}

void tap_serial_close(SerialPort port) {
    if (rec::active()) {
        const uint64_t fields[] = {s64(port.index)};
        rec::append(Kind::serial_close, fields, 1);
    }
    const rec::Nested nested;
    real_serial_close(port);
}

// ---- the camera ----------------------------------------------------------------------------

OpenResult tap_camera_open(const CameraConfig& config, CameraFormat* format_out) {
    if (!rec::active()) {
        return real_camera_open(config, format_out);
    }
    OpenResult r{};
    {
        const rec::Nested nested;
        r = real_camera_open(config, format_out);
    }
    // The format as the call left it (the caller's zeroes when it failed).
    const CameraFormat& f = *format_out;
    const uint64_t flags = (config.ppm_directory ? 1u : 0u) | (config.ppm_every_file ? 2u : 0u);
    const uint64_t fields[] = {st(r.status),    s64(r.os_error), config.width,      config.height,
                               s64(config.input), static_cast<uint64_t>(config.standard), config.buffer_count, flags,
                               f.width,          f.height,        f.bytes_per_line,  static_cast<uint64_t>(f.format)};
    rec::append(Kind::camera_open, fields, 12, bytes_of(config.device), length_of(config.device));
    return r;
}

Status tap_camera_try_dequeue(FrameRef* frame_out, int32_t* os_error_out) {
    if (!rec::active()) {
        return real_camera_try_dequeue(frame_out, os_error_out);
    }
    Status status = Status::error;
    {
        const rec::Nested nested;
        status = real_camera_try_dequeue(frame_out, os_error_out);
    }
    // The pixels are recorded when the firmware reads them (camera_pixels):
    // a frame given back unread is only this record.
    const FrameRef& f = *frame_out;
    const uint64_t fields[] = {st(status),      s64(*os_error_out),      f.sequence,
                               f.timestamp_us,  s64(f.buffer_index),     f.bytes};
    rec::append(Kind::camera_dequeue, fields, 6);
    return status;
}

CameraWaiting tap_camera_frame_waiting() {
    if (!rec::active()) {
        return real_camera_frame_waiting();
    }
    CameraWaiting waiting = CameraWaiting::nothing;
    {
        const rec::Nested nested;
        waiting = real_camera_frame_waiting();
    }
    const uint64_t fields[] = {static_cast<uint64_t>(waiting)};
    rec::append(Kind::camera_waiting, fields, 1);
    return waiting;
}

const uint8_t* tap_camera_frame_pixels(const FrameRef& frame) {
    if (!rec::active()) {
        return real_camera_frame_pixels(frame);
    }
    const uint8_t* pixels = nullptr;
    {
        const rec::Nested nested;
        pixels = real_camera_frame_pixels(frame);
    }
    const uint64_t fields[] = {s64(frame.buffer_index), pixels != nullptr ? 1u : 0u};
    rec::append(Kind::camera_pixels, fields, 2, pixels, pixels != nullptr ? frame.bytes : 0);
    return pixels;
}

void tap_camera_release(const FrameRef& frame) {
    if (rec::active()) {
        const uint64_t fields[] = {s64(frame.buffer_index)};
        rec::append(Kind::camera_release, fields, 1);
    }
    const rec::Nested nested;
    real_camera_release(frame);
}

OpenResult tap_camera_restart() {
    if (!rec::active()) {
        return real_camera_restart();
    }
    OpenResult r{};
    {
        const rec::Nested nested;
        r = real_camera_restart();
    }
    const uint64_t fields[] = {st(r.status), s64(r.os_error)};
    rec::append(Kind::camera_restart, fields, 2);
    return r;
}

void tap_camera_close() {
    if (rec::active()) {
        rec::append(Kind::camera_close, nullptr, 0);
    }
    const rec::Nested nested;
    real_camera_close();
}

CameraCounters tap_camera_counters() {
    if (!rec::active()) {
        return real_camera_counters();
    }
    CameraCounters c{};
    {
        const rec::Nested nested;
        c = real_camera_counters();
    }
    const uint64_t fields[] = {c.frames, c.dropped, c.error_flagged, c.sequence_gaps, c.restarts};
    rec::append(Kind::camera_counters, fields, 5);
    return c;
}

const char* tap_camera_error_text() {
    if (!rec::active()) {
        return real_camera_error_text();
    }
    const char* text = nullptr;
    {
        const rec::Nested nested;
        text = real_camera_error_text();
    }
    rec::append(Kind::camera_error_text, nullptr, 0, bytes_of(text), length_of(text));
    return text;
}

// ---- the console ---------------------------------------------------------------------------

OpenResult tap_console_open(const char* spec) {
    if (!rec::active()) {
        return real_console_open(spec);
    }
    OpenResult r{};
    {
        const rec::Nested nested;
        r = real_console_open(spec);
    }
    const uint64_t fields[] = {st(r.status), s64(r.os_error)};
    rec::append(Kind::console_open, fields, 2, bytes_of(spec), length_of(spec));
    return r;
}

IoResult tap_console_read(char* dst, size_t max_bytes) {
    if (!rec::active()) {
        return real_console_read(dst, max_bytes);
    }
    IoResult r{};
    {
        const rec::Nested nested;
        r = real_console_read(dst, max_bytes);
    }
    const uint64_t fields[] = {max_bytes, st(r.status), s64(r.os_error)};
    rec::append(Kind::console_read, fields, 3, bytes_of(dst), r.status == Status::ok ? r.bytes : 0);
    return r;
}

size_t tap_console_write(const char* src, size_t bytes) {
    if (!rec::active()) {
        return real_console_write(src, bytes);
    }
    size_t accepted = 0;
    {
        const rec::Nested nested;
        accepted = real_console_write(src, bytes);
    }
    const uint64_t fields[] = {accepted};
    rec::append(Kind::console_write, fields, 1, bytes_of(src), bytes);
    return accepted;
}

void tap_console_flush() {
    if (rec::active()) {
        rec::append(Kind::console_flush, nullptr, 0);
    }
    const rec::Nested nested;
    real_console_flush();
}

uint32_t tap_console_dropped_bytes() {
    if (!rec::active()) {
        return real_console_dropped_bytes();
    }
    uint32_t dropped = 0;
    {
        const rec::Nested nested;
        dropped = real_console_dropped_bytes();
    }
    const uint64_t fields[] = {dropped};
    rec::append(Kind::console_dropped, fields, 1);
    return dropped;
}

void tap_console_close() {
    if (rec::active()) {
        rec::append(Kind::console_close, nullptr, 0);
    }
    const rec::Nested nested;
    real_console_close();
}

// ---- the stop request ------------------------------------------------------------------------

bool tap_stop_requested() {
    if (!rec::active()) {
        return real_stop_requested();
    }
    bool stop = false;
    {
        const rec::Nested nested;
        stop = real_stop_requested();
    }
    const uint64_t fields[] = {stop ? 1u : 0u};
    rec::append(Kind::stop_requested, fields, 1);
    return stop;
}

int tap_stop_signal() {
    if (!rec::active()) {
        return real_stop_signal();
    }
    int signal_number = 0;
    {
        const rec::Nested nested;
        signal_number = real_stop_signal();
    }
    const uint64_t fields[] = {s64(signal_number)};
    rec::append(Kind::stop_signal, fields, 1);
    return signal_number;
}

// ---- the telemetry sink and the saved files ---------------------------------------------------

OpenResult tap_telemetry_sink_open(const char* path, bool truncate, bool* was_empty) {
    if (!rec::active()) {
        return real_telemetry_sink_open(path, truncate, was_empty);
    }
    OpenResult r{};
    {
        const rec::Nested nested;
        r = real_telemetry_sink_open(path, truncate, was_empty);
    }
    const uint64_t fields[] = {truncate ? 1u : 0u, st(r.status), s64(r.os_error), *was_empty ? 1u : 0u};
    rec::append(Kind::telemetry_open, fields, 4, bytes_of(path), length_of(path));
    return r;
}

IoResult tap_telemetry_sink_write(const char* src, size_t bytes) {
    if (!rec::active()) {
        return real_telemetry_sink_write(src, bytes);
    }
    IoResult r{};
    {
        const rec::Nested nested;
        r = real_telemetry_sink_write(src, bytes);
    }
    const uint64_t fields[] = {st(r.status), r.bytes, s64(r.os_error)};
    rec::append(Kind::telemetry_write, fields, 3, bytes_of(src), bytes);
    return r;
}

bool tap_telemetry_sink_is_open() {
    if (!rec::active()) {
        return real_telemetry_sink_is_open();
    }
    bool open = false;
    {
        const rec::Nested nested;
        open = real_telemetry_sink_is_open();
    }
    const uint64_t fields[] = {open ? 1u : 0u};
    rec::append(Kind::telemetry_is_open, fields, 1);
    return open;
}

void tap_telemetry_sink_close() {
    if (rec::active()) {
        rec::append(Kind::telemetry_close, nullptr, 0);
    }
    const rec::Nested nested;
    real_telemetry_sink_close();
}

OpenResult tap_file_write_whole(const char* path, const void* data, size_t bytes) {
    if (!rec::active()) {
        return real_file_write_whole(path, data, bytes);
    }
    OpenResult r{};
    {
        const rec::Nested nested;
        r = real_file_write_whole(path, data, bytes);
    }
    // The blob: the path with its NUL, then the data.
    const size_t path_bytes = length_of(path);
    const uint64_t fields[] = {st(r.status), s64(r.os_error), path_bytes};
    rec::append(Kind::file_write, fields, 3, bytes_of(path), path_bytes + 1, static_cast<const uint8_t*>(data), bytes);
    return r;
}

void tap_file_remove(const char* path) {
    if (rec::active()) {
        rec::append(Kind::file_remove, nullptr, 0, bytes_of(path), length_of(path));
    }
    const rec::Nested nested;
    real_file_remove(path);
}

}  // namespace hal
