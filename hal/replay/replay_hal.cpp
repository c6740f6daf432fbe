// The replay HAL: the device-facing HAL answered from a recording. See
// replay.hpp for the rules and hal/record.hpp for what was recorded.
//
// b21r-replay is a desk tool, not the robot's firmware: its two large
// buffers (a chunk, a frame) are ordinary zero-initialised statics, outside
// the link-time budget of b21r-fw.
#include "replay.hpp"

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <fcntl.h>
#include <unistd.h>

#include "hal/camera.hpp"
#include "hal/clock.hpp"
#include "hal/console.hpp"
#include "hal/files.hpp"
#include "hal/recording_format.hpp"
#include "hal/serial.hpp"
#include "hal/system.hpp"
#include "hal/telemetry_sink.hpp"

namespace hal {
namespace {

using recording::Kind;
using recording::Record;
using recording::ReadStatus;

uint8_t g_chunk[recording::kMaxChunk_bytes];
uint8_t g_frame[recording::kMaxChunk_bytes];
char g_camera_text[1024];
char g_host_text[1024];  // a host call's text, kept past the record it came in
// The trajectory files' stdio buffers, given at open: stdio would otherwise
// allocate them at the first row, inside the run.
char g_csv_buffers[2][65536];

struct Replay {
    int fd = -1;
    const char* path = "";
    recording::Reader reader;
    Record next{};
    bool have_next = false;
    bool live = false;        // records are being served
    bool scope = false;       // inside the firmware (record_scope)
    bool clock_seen = false;
    uint64_t time_us = 0;
    uint64_t serial_out_bytes = 0;   // the link's output so far, for messages
    uint64_t console_out_bytes = 0;
    uint64_t telemetry_out_bytes = 0;
    std::FILE* replayed_csv = nullptr;
    std::FILE* recorded_csv = nullptr;
    int32_t read_errno = 0;
    replay::Summary summary{};
};

Replay g;

bool read_file(void* context, uint8_t* dst, size_t max, size_t* got) {
    auto& replay = *static_cast<Replay*>(context);
    for (;;) {
        const ssize_t n = ::read(replay.fd, dst, max);
        if (n >= 0) {
            *got = static_cast<size_t>(n);
            return true;
        }
        if (errno != EINTR) {
            replay.read_errno = errno;
            return false;
        }
    }
}

void copy_text(char* dst, size_t capacity, const char* text) { (void)std::snprintf(dst, capacity, "%s", text); }

void input_failed() {
    g.live = false;
    if (g.summary.input_failed) {
        return;
    }
    g.summary.input_failed = true;
    if (g.reader.status() == ReadStatus::read_error) {
        (void)std::snprintf(g.summary.input_error, sizeof g.summary.input_error, "%s: %s", g.reader.message(),
                            hal::os_error_text(g.read_errno));
    } else {
        copy_text(g.summary.input_error, sizeof g.summary.input_error, g.reader.message());
    }
}

// The next record, not consumed; nullptr once nothing more is served.
const Record* peek() {
    if (!g.live) {
        return nullptr;
    }
    if (!g.have_next) {
        const ReadStatus status = g.reader.next(&g.next);
        if (status != ReadStatus::ok && status != ReadStatus::ended) {
            input_failed();
            return nullptr;
        }
        g.have_next = true;
    }
    return &g.next;
}

void diverge_at(uint64_t record, uint64_t offset, const char* format, ...) __attribute__((format(printf, 3, 4)));
void diverge_at(uint64_t record, uint64_t offset, const char* format, ...) {
    replay::Summary& s = g.summary;
    ++s.divergences;
    if (s.divergences > 1) {
        return;
    }
    s.first.record = record;
    s.first.offset = offset;
    s.first.time_us = g.time_us;
    va_list args;
    va_start(args, format);
    (void)std::vsnprintf(s.first.what, sizeof s.first.what, format, args);
    va_end(args);
}

// The firmware called `call` where the recording has something else: it
// took another path. Stop serving records.
void out_of_step_at(const Record& r, const char* call) {
    if (r.kind == Kind::end) {
        diverge_at(r.index, r.offset, "the firmware called %s after the recorded run had ended", call);
    } else {
        diverge_at(r.index, r.offset, "the firmware called %s where the recording has %s", call,
                   recording::kind_name(r.kind));
    }
    g.live = false;
}

// The next record, which must be of `kind`; nullptr when it is not (a
// divergence), outside the firmware's scope, or past the recording.
const Record* take(Kind kind, const char* call) {
    if (!g.scope) {
        return nullptr;
    }
    const Record* r = peek();
    if (r == nullptr) {
        return nullptr;
    }
    if (r->kind != kind) {
        out_of_step_at(*r, call);
        return nullptr;
    }
    g.have_next = false;
    ++g.summary.records;
    return r;
}

int64_t signed_field(const Record& r, int i) { return static_cast<int64_t>(r.fields[i]); }
int32_t int_field(const Record& r, int i) { return static_cast<int32_t>(signed_field(r, i)); }
Status status_field(const Record& r, int i) { return static_cast<Status>(r.fields[i]); }

// A path the firmware passed must be the recorded one.
void check_path(const Record& r, const char* call, const char* path, size_t recorded_bytes) {
    const size_t length = path != nullptr ? std::strlen(path) : 0;
    if (length != recorded_bytes || (length > 0 && std::memcmp(r.blob, path, length) != 0)) {
        diverge_at(r.index, r.offset, "%s: path '%s', recorded '%.*s'", call, path != nullptr ? path : "",
                   static_cast<int>(recorded_bytes), reinterpret_cast<const char*>(r.blob));
    }
}

// An argument the firmware passed must be the recorded one.
void check_argument(const Record& r, const char* call, const char* what, uint64_t recorded, uint64_t replayed) {
    if (recorded != replayed) {
        diverge_at(r.index, r.offset, "%s: %s %lld, recorded %lld", call, what, static_cast<long long>(replayed),
                   static_cast<long long>(recorded));
    }
}

// Bytes the firmware sent out against the recorded ones; the first
// difference names its offset in the stream.
void compare_output(const Record& r, const char* stream, uint64_t* stream_offset, const uint8_t* got, size_t got_bytes,
                    size_t recorded_accepted, uint64_t* compared) {
    const size_t want = r.blob_bytes;
    const size_t n = want < got_bytes ? want : got_bytes;
    size_t k = 0;
    while (k < n && r.blob[k] == got[k]) {
        ++k;
    }
    *compared += n;
    if (k < n) {
        diverge_at(r.index, r.offset, "%s byte %llu: recorded 0x%02x, replayed 0x%02x", stream,
                   static_cast<unsigned long long>(*stream_offset + k), r.blob[k], got[k]);
    } else if (want != got_bytes) {
        diverge_at(r.index, r.offset, "%s write at byte %llu: recorded %zu bytes, replayed %zu", stream,
                   static_cast<unsigned long long>(*stream_offset), want, got_bytes);
    }
    *stream_offset += recorded_accepted;
}

const char* field_name(int i) {
    static const char* const kNames[] = {"control_cycle", "state", "pose_known", "x_m",
                                         "y_m",           "theta_rad", "v_mps",  "omega_radps"};
    return i >= 0 && i < 8 ? kNames[i] : "?";
}

void write_csv_row(std::FILE* file, const uint64_t* fields) {
    if (file == nullptr) {
        return;
    }
    using recording::bits_double;
    (void)std::fprintf(file, "%llu,%llu,%llu,%llu,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                       static_cast<unsigned long long>(fields[0]), static_cast<unsigned long long>(g.time_us),
                       static_cast<unsigned long long>(fields[1]), static_cast<unsigned long long>(fields[2]),
                       bits_double(fields[3]), bits_double(fields[4]), bits_double(fields[5]), bits_double(fields[6]),
                       bits_double(fields[7]));
}

const char kCsvHeader[] = "control_cycle,t_us,state,pose_known,x_m,y_m,theta_rad,v_mps,omega_radps\n";

}  // namespace

// ---- the back door -----------------------------------------------------------------------

namespace replay {

OpenOutcome open(const char* path, char* text_out, size_t capacity, size_t* length_out) {
    close();
    g = Replay{};
    g.path = path;
    OpenOutcome outcome{OpenError::none, 0, {}};
    g.fd = ::open(path, O_RDONLY | O_CLOEXEC);
    if (g.fd < 0) {
        outcome.error = OpenError::system;
        outcome.os_error = errno;
        (void)std::snprintf(outcome.message, sizeof outcome.message, "cannot open %s: %s", path,
                            hal::os_error_text(outcome.os_error));
        return outcome;
    }
    g.reader.begin(path, g_chunk, sizeof g_chunk, read_file, &g);
    const ReadStatus status = g.reader.read_header(text_out, capacity, length_out);
    if (status != ReadStatus::ok) {
        outcome.error = status == ReadStatus::read_error ? OpenError::system : OpenError::recording;
        outcome.os_error = g.read_errno;
        if (status == ReadStatus::read_error) {
            (void)std::snprintf(outcome.message, sizeof outcome.message, "%s: %s", g.reader.message(),
                                hal::os_error_text(g.read_errno));
        } else {
            copy_text(outcome.message, sizeof outcome.message, g.reader.message());
        }
        return outcome;
    }
    g.live = true;
    return outcome;
}

bool set_trajectory_files(const char* replayed_path, const char* recorded_path, char* why, size_t capacity) {
    const char* paths[] = {replayed_path, recorded_path};
    std::FILE** files[] = {&g.replayed_csv, &g.recorded_csv};
    for (int i = 0; i < 2; ++i) {
        if (paths[i] == nullptr) {
            continue;
        }
        *files[i] = std::fopen(paths[i], "w");
        if (*files[i] == nullptr) {
            (void)std::snprintf(why, capacity, "cannot write %s: %s", paths[i], hal::os_error_text(errno));
            return false;
        }
        (void)std::setvbuf(*files[i], g_csv_buffers[i], _IOFBF, sizeof g_csv_buffers[i]);
        (void)std::fputs(kCsvHeader, *files[i]);
    }
    return true;
}

HostNext peek_host(HostCall* call_out, bool* stop_out) {
    const Record* r = peek();
    if (r == nullptr) {
        return HostNext::other;
    }
    if (r->kind == Kind::host_call) {
        const size_t n = r->blob_bytes < sizeof g_host_text - 1 ? r->blob_bytes : sizeof g_host_text - 1;
        std::memcpy(g_host_text, r->blob, n);
        g_host_text[n] = '\0';
        *call_out = HostCall{static_cast<uint32_t>(r->fields[0]), {r->fields[1], r->fields[2], r->fields[3]},
                             r->blob_bytes > 0 ? g_host_text : nullptr};
        return HostNext::call;
    }
    if (r->kind == Kind::host_stop) {
        *stop_out = r->fields[0] != 0;
        return HostNext::stop;
    }
    return HostNext::other;
}

void out_of_step(const char* where) {
    const Record* r = peek();
    if (r != nullptr) {
        out_of_step_at(*r, where);
    }
}

void finish() {
    const Record* r = peek();
    if (r == nullptr) {
        return;
    }
    if (r->kind != Kind::end) {
        diverge_at(r->index, r->offset, "the replayed run ended where the recording goes on (next: %s)",
                   recording::kind_name(r->kind));
        g.live = false;
        return;
    }
    g.have_next = false;
    g.live = false;
    g.summary.finished = true;
}

const Summary& summary() {
    g.summary.last_time_us = g.time_us;
    return g.summary;
}

bool close_trajectory_files(char* why, size_t capacity) {
    bool ok = true;
    for (std::FILE** file : {&g.replayed_csv, &g.recorded_csv}) {
        if (*file == nullptr) {
            continue;
        }
        const bool failed = std::ferror(*file) != 0;
        if ((std::fclose(*file) != 0 || failed) && ok) {
            (void)std::snprintf(why, capacity, "writing the %s trajectory failed: %s",
                                file == &g.replayed_csv ? "replayed" : "recorded", hal::os_error_text(errno));
            ok = false;
        }
        *file = nullptr;
    }
    return ok;
}

void close() {
    char why[8];
    (void)close_trajectory_files(why, sizeof why);
    if (g.fd >= 0) {
        (void)::close(g.fd);
        g.fd = -1;
    }
    g.live = false;
}

}  // namespace replay

// ---- hal/record.hpp: b21r-replay checks a recording, it does not make one -------------------

OpenResult record_open(const char*, const char*, size_t) { return {Status::error, ENOTSUP}; }
void record_close() {}
void record_flush() {}
RecordStats record_stats() { return RecordStats{}; }

// ---- the firmware side of hal/record.hpp -------------------------------------------------

bool record_scope(bool firmware) {
    const bool previous = g.scope;
    g.scope = firmware;
    return previous;
}

void record_host_call(const HostCall& call) {
    const Record* r = take(Kind::host_call, "a host call");
    if (r == nullptr) {
        return;
    }
    const uint64_t got[] = {call.call, call.args[0], call.args[1], call.args[2]};
    for (int i = 0; i < 4; ++i) {
        if (r->fields[i] != got[i]) {
            diverge_at(r->index, r->offset, "host call %llu: argument %d differs from the recorded call %llu's",
                       static_cast<unsigned long long>(call.call), i, static_cast<unsigned long long>(r->fields[0]));
            return;
        }
    }
    const size_t text_bytes = call.text != nullptr ? std::strlen(call.text) : 0;
    if (text_bytes != r->blob_bytes || (text_bytes > 0 && std::memcmp(call.text, r->blob, text_bytes) != 0)) {
        diverge_at(r->index, r->offset, "host call %llu: its text differs from the recorded one",
                   static_cast<unsigned long long>(call.call));
    }
}

void record_host_stop(bool stop) {
    const Record* r = take(Kind::host_stop, "the host's stop check");
    if (r != nullptr && (r->fields[0] != 0) != stop) {
        diverge_at(r->index, r->offset, "the host's stop check said %s, recorded %s", stop ? "stop" : "go on",
                   r->fields[0] != 0 ? "stop" : "go on");
    }
}

void record_checkpoint(const Checkpoint& c) {
    using recording::double_bits;
    const uint64_t got[] = {c.control_cycle,      c.state,          c.pose_known ? 1u : 0u, double_bits(c.x_m),
                            double_bits(c.y_m), double_bits(c.theta_rad), double_bits(c.v_mps),
                            double_bits(c.omega_radps)};
    write_csv_row(g.replayed_csv, got);
    const Record* r = take(Kind::checkpoint, "a checkpoint");
    if (r == nullptr) {
        return;
    }
    write_csv_row(g.recorded_csv, r->fields);
    ++g.summary.checkpoints_compared;
    for (int i = 0; i < 8; ++i) {
        if (r->fields[i] == got[i]) {
            continue;
        }
        if (i >= 3) {
            diverge_at(r->index, r->offset, "control cycle %llu: %s replayed %.17g, recorded %.17g",
                       static_cast<unsigned long long>(c.control_cycle), field_name(i), recording::bits_double(got[i]),
                       recording::bits_double(r->fields[i]));
        } else {
            diverge_at(r->index, r->offset, "control cycle %llu: %s replayed %llu, recorded %llu",
                       static_cast<unsigned long long>(c.control_cycle), field_name(i),
                       static_cast<unsigned long long>(got[i]), static_cast<unsigned long long>(r->fields[i]));
        }
        return;
    }
}

// ---- the clock ---------------------------------------------------------------------------------

uint64_t clock_now_us() {
    const Record* r = take(Kind::clock_now, "clock_now_us");
    if (r != nullptr) {
        g.time_us = r->fields[0];
        if (!g.clock_seen) {
            g.clock_seen = true;
            g.summary.first_time_us = g.time_us;
        }
    }
    return g.time_us;
}

void clock_sleep_until_us(uint64_t deadline_us) {
    const Record* r = take(Kind::clock_sleep, "clock_sleep_until_us");
    if (r != nullptr) {
        check_argument(*r, "clock_sleep_until_us", "deadline_us", r->fields[0], deadline_us);
    } else if (deadline_us > g.time_us) {
        g.time_us = deadline_us;  // past the recording: time still moves, so the shut-down ends
    }
}

// ---- the serial port --------------------------------------------------------------------------

OpenResult serial_open(const char* path, const SerialConfig& config, SerialPort* port_out) {
    *port_out = kNoSerialPort;
    const Record* r = take(Kind::serial_open, "serial_open");
    if (r == nullptr) {
        return {Status::error, ENODEV};
    }
    check_argument(*r, "serial_open", "baud_hz", r->fields[0], config.baud_hz);
    check_path(*r, "serial_open", path, r->blob_bytes);
    port_out->index = static_cast<int8_t>(signed_field(*r, 3));
    return {status_field(*r, 1), int_field(*r, 2)};
}

IoResult serial_read(SerialPort port, uint8_t* dst, size_t max_bytes) {
    const Record* r = take(Kind::serial_read, "serial_read");
    if (r == nullptr) {
        return {Status::would_block, 0, 0};
    }
    check_argument(*r, "serial_read", "port", r->fields[0], static_cast<uint64_t>(static_cast<int64_t>(port.index)));
    check_argument(*r, "serial_read", "max_bytes", r->fields[1], max_bytes);
    const size_t n = r->blob_bytes < max_bytes ? r->blob_bytes : max_bytes;
    if (n > 0) {
        std::memcpy(dst, r->blob, n);
    }
    g.summary.serial_bytes_read += n;
    return {status_field(*r, 2), n, int_field(*r, 3)};
}

IoResult serial_write(SerialPort port, const uint8_t* src, size_t bytes) {
    const Record* r = take(Kind::serial_write, "serial_write");
    if (r == nullptr) {
        return {Status::ok, bytes, 0};
    }
    check_argument(*r, "serial_write", "port", r->fields[0], static_cast<uint64_t>(static_cast<int64_t>(port.index)));
    const auto accepted = static_cast<size_t>(r->fields[2]);
    compare_output(*r, "rFLEX output", &g.serial_out_bytes, src, bytes, accepted, &g.summary.serial_bytes_compared);
    return {status_field(*r, 1), accepted < bytes ? accepted : bytes, int_field(*r, 3)};
}

Status serial_settings(SerialPort port, SerialSettings* settings_out) {
    const Record* r = take(Kind::serial_settings, "serial_settings");
    if (r == nullptr) {
        return Status::error;
    }
    check_argument(*r, "serial_settings", "port", r->fields[0], static_cast<uint64_t>(static_cast<int64_t>(port.index)));
    const Status status = status_field(*r, 1);
    if (status == Status::ok) {
        const uint64_t flags = r->fields[7];
        *settings_out = SerialSettings{static_cast<uint32_t>(r->fields[2]), static_cast<uint32_t>(r->fields[3]),
                                       static_cast<uint8_t>(r->fields[4]),  static_cast<Parity>(r->fields[5]),
                                       static_cast<uint8_t>(r->fields[6]),  (flags & 1u) != 0,
                                       (flags & 2u) != 0,                   (flags & 4u) != 0};
    }
    return status;
}

void serial_close(SerialPort port) {
    const Record* r = take(Kind::serial_close, "serial_close");
    if (r != nullptr) {
        check_argument(*r, "serial_close", "port", r->fields[0], static_cast<uint64_t>(static_cast<int64_t>(port.index)));
    }
}

// ---- the camera -----------------------------------------------------------------------------------

OpenResult camera_open(const CameraConfig& config, CameraFormat* format_out) {
    const Record* r = take(Kind::camera_open, "camera_open");
    if (r == nullptr) {
        return {Status::error, ENODEV};
    }
    check_argument(*r, "camera_open", "width", r->fields[2], config.width);
    check_argument(*r, "camera_open", "height", r->fields[3], config.height);
    *format_out = CameraFormat{static_cast<uint32_t>(r->fields[8]), static_cast<uint32_t>(r->fields[9]),
                               static_cast<uint32_t>(r->fields[10]), static_cast<PixelFormat>(r->fields[11])};
    return {status_field(*r, 0), int_field(*r, 1)};
}

Status camera_try_dequeue(FrameRef* frame_out, int32_t* os_error_out) {
    *frame_out = FrameRef{nullptr, 0, 0, 0, -1};
    *os_error_out = 0;
    const Record* r = take(Kind::camera_dequeue, "camera_try_dequeue");
    if (r == nullptr) {
        return Status::would_block;
    }
    *os_error_out = int_field(*r, 1);
    const Status status = status_field(*r, 0);
    if (status == Status::ok) {
        // The pixels come with the camera_pixels record, if the firmware read them.
        *frame_out = FrameRef{nullptr, static_cast<size_t>(r->fields[5]), static_cast<uint32_t>(r->fields[2]),
                              r->fields[3], int_field(*r, 4)};
        ++g.summary.frames;
    }
    return status;
}

void camera_release(const FrameRef& frame) {
    const Record* r = take(Kind::camera_release, "camera_release");
    if (r != nullptr) {
        check_argument(*r, "camera_release", "buffer_index", r->fields[0],
                       static_cast<uint64_t>(static_cast<int64_t>(frame.buffer_index)));
    }
}

CameraWaiting camera_frame_waiting() {
    const Record* r = take(Kind::camera_waiting, "camera_frame_waiting");
    if (r == nullptr || r->fields[0] > static_cast<uint64_t>(CameraWaiting::trouble)) {
        return CameraWaiting::nothing;  // past the recording (or out of step: reported)
    }
    return static_cast<CameraWaiting>(r->fields[0]);
}

const uint8_t* camera_frame_pixels(const FrameRef& frame) {
    const Record* r = take(Kind::camera_pixels, "camera_frame_pixels");
    if (r == nullptr) {
        return nullptr;
    }
    check_argument(*r, "camera_frame_pixels", "buffer_index", r->fields[0],
                   static_cast<uint64_t>(static_cast<int64_t>(frame.buffer_index)));
    if (r->fields[1] == 0 || r->blob_bytes != frame.bytes) {
        return nullptr;
    }
    std::memcpy(g_frame, r->blob, r->blob_bytes);
    return g_frame;
}

OpenResult camera_restart() {
    const Record* r = take(Kind::camera_restart, "camera_restart");
    return r == nullptr ? OpenResult{Status::error, ENODEV} : OpenResult{status_field(*r, 0), int_field(*r, 1)};
}

void camera_close() { (void)take(Kind::camera_close, "camera_close"); }

CameraCounters camera_counters() {
    const Record* r = take(Kind::camera_counters, "camera_counters");
    if (r == nullptr) {
        return CameraCounters{};
    }
    return CameraCounters{static_cast<uint32_t>(r->fields[0]), static_cast<uint32_t>(r->fields[1]),
                          static_cast<uint32_t>(r->fields[2]), static_cast<uint32_t>(r->fields[3]),
                          static_cast<uint32_t>(r->fields[4])};
}

const char* camera_error_text() {
    const Record* r = take(Kind::camera_error_text, "camera_error_text");
    g_camera_text[0] = '\0';
    if (r != nullptr) {
        const size_t n = r->blob_bytes < sizeof g_camera_text - 1 ? r->blob_bytes : sizeof g_camera_text - 1;
        std::memcpy(g_camera_text, r->blob, n);
        g_camera_text[n] = '\0';
    }
    return g_camera_text;
}

// ---- the console -----------------------------------------------------------------------------------

OpenResult console_open(const char*) {
    const Record* r = take(Kind::console_open, "console_open");
    return r == nullptr ? OpenResult{Status::ok, 0} : OpenResult{status_field(*r, 0), int_field(*r, 1)};
}

IoResult console_read(char* dst, size_t max_bytes) {
    const Record* r = take(Kind::console_read, "console_read");
    if (r == nullptr) {
        return {Status::would_block, 0, 0};
    }
    check_argument(*r, "console_read", "max_bytes", r->fields[0], max_bytes);
    const size_t n = r->blob_bytes < max_bytes ? r->blob_bytes : max_bytes;
    if (n > 0) {
        std::memcpy(dst, r->blob, n);
    }
    return {status_field(*r, 1), n, int_field(*r, 2)};
}

size_t console_write(const char* src, size_t bytes) {
    const Record* r = take(Kind::console_write, "console_write");
    if (r == nullptr) {
        return bytes;
    }
    const auto accepted = static_cast<size_t>(r->fields[0]);
    compare_output(*r, "console output", &g.console_out_bytes, reinterpret_cast<const uint8_t*>(src), bytes, accepted,
                   &g.summary.console_bytes_compared);
    return accepted < bytes ? accepted : bytes;
}

void console_flush() { (void)take(Kind::console_flush, "console_flush"); }

uint32_t console_dropped_bytes() {
    const Record* r = take(Kind::console_dropped, "console_dropped_bytes");
    return r == nullptr ? 0u : static_cast<uint32_t>(r->fields[0]);
}

void console_close() { (void)take(Kind::console_close, "console_close"); }

// ---- the telemetry sink and the saved files: answered, never written -------------------------
// (a replay must not overwrite the recorded run's files; its output is compared instead)

OpenResult telemetry_sink_open(const char* path, bool truncate, bool* was_empty) {
    *was_empty = true;
    const Record* r = take(Kind::telemetry_open, "telemetry_sink_open");
    if (r == nullptr) {
        return {Status::error, ENODEV};
    }
    check_path(*r, "telemetry_sink_open", path, r->blob_bytes);
    check_argument(*r, "telemetry_sink_open", "truncate", r->fields[0], truncate ? 1u : 0u);
    *was_empty = r->fields[3] != 0;
    return {status_field(*r, 1), int_field(*r, 2)};
}

IoResult telemetry_sink_write(const char* src, size_t bytes) {
    const Record* r = take(Kind::telemetry_write, "telemetry_sink_write");
    if (r == nullptr) {
        return {Status::ok, bytes, 0};
    }
    const auto accepted = static_cast<size_t>(r->fields[1]);
    compare_output(*r, "telemetry output", &g.telemetry_out_bytes, reinterpret_cast<const uint8_t*>(src), bytes, accepted,
                   &g.summary.telemetry_bytes_compared);
    return {status_field(*r, 0), accepted < bytes ? accepted : bytes, int_field(*r, 2)};
}

bool telemetry_sink_is_open() {
    const Record* r = take(Kind::telemetry_is_open, "telemetry_sink_is_open");
    return r != nullptr && r->fields[0] != 0;
}

void telemetry_sink_close() { (void)take(Kind::telemetry_close, "telemetry_sink_close"); }

OpenResult file_write_whole(const char* path, const void* data, size_t bytes) {
    const Record* r = take(Kind::file_write, "file_write_whole");
    if (r == nullptr) {
        return {Status::ok, 0};
    }
    const auto path_bytes = static_cast<size_t>(r->fields[2]);
    if (path_bytes + 1 > r->blob_bytes) {
        diverge_at(r->index, r->offset, "file_write_whole: the record's path is longer than its blob");
        return {Status::error, EINVAL};
    }
    check_path(*r, "file_write_whole", path, path_bytes);
    const uint8_t* recorded = r->blob + path_bytes + 1;
    const size_t recorded_bytes = r->blob_bytes - path_bytes - 1;
    if (recorded_bytes != bytes || std::memcmp(recorded, data, bytes) != 0) {
        diverge_at(r->index, r->offset, "file_write_whole %s: %zu bytes differ from the %zu recorded", path, bytes,
                   recorded_bytes);
    }
    return {status_field(*r, 0), int_field(*r, 1)};
}

void file_remove(const char* path) {
    const Record* r = take(Kind::file_remove, "file_remove");
    if (r != nullptr) {
        check_path(*r, "file_remove", path, r->blob_bytes);
    }
}

// ---- the stop request -----------------------------------------------------------------------------

// b21r-replay keeps the default signal actions: Ctrl-C simply ends it.
void system_init() {}

bool stop_requested() {
    const Record* r = take(Kind::stop_requested, "stop_requested");
    return r == nullptr || r->fields[0] != 0;  // past the recording: stop
}

int stop_signal() {
    const Record* r = take(Kind::stop_signal, "stop_signal");
    return r == nullptr ? 0 : int_field(*r, 0);
}

}  // namespace hal
