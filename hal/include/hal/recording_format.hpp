//! \file recording_format.hpp
//! The recording file (b21r-fw --record, b21r-sim --record, b21r-replay):
//! every value that crossed the HAL boundary into the firmware, and every
//! value the firmware sent out, in the order the calls happened.
//!
//! Pure code: no OS headers, no heap. The writer and the reader work on
//! caller buffers and move bytes through a caller's sink or source function,
//! so hal/record (a file), hal/replay (a file) and the unit tests (memory)
//! share one implementation of the format.
//!
//! Layout, version 2 (all fixed-size integers little-endian):
//!
//!   file    := header chunk*                 (the last record is `end`)
//!   header  := "B21RREC\n"  u32 version  u32 text_bytes  text  u32 crc32(version .. text)
//!   chunk   := "CHNK"  u32 payload_bytes  u32 crc32(payload)  payload
//!   payload := record*                        (a record never spans chunks)
//!   record  := u8 kind  varint body_bytes  varint field[N(kind)]  blob
//!
//! `text` is the host program's description of the run (key=value lines:
//! the program, the firmware's setup and every parameter; firmware/recording.hpp).
//! Varints are LEB128; signed fields are zigzag-coded; time fields (the
//! clock's readings, sleep deadlines, frame timestamps) are coded as the
//! signed difference from the last clock reading, so a record is a few bytes.
//! The blob is the rest of the body: bytes read or written, a frame, a path.
//! crc32 is IEEE 802.3 (zlib's). Chunks let a reader tell a damaged file
//! from a firmware that behaved differently, and name the offset of either.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hal {
namespace recording {

constexpr uint8_t kMagic[8] = {'B', '2', '1', 'R', 'R', 'E', 'C', '\n'};
//! 2: a frame's pixels are a record of their own (camera_pixels), written
//! only for the frames the firmware read, and camera_waiting asks before a
//! held frame is given back; version 1 recorded every frame at its dequeue.
constexpr uint32_t kVersion = 2;
constexpr uint8_t kChunkSync[4] = {'C', 'H', 'N', 'K'};
constexpr size_t kChunkHeader_bytes = 12;
//! The header text's limit: the parameter table is about 4 KiB.
constexpr size_t kMaxHeaderText_bytes = 16384;
//! The largest chunk (and so the largest record) a reader accepts: a
//! 1920x1080 RGB frame and room to spare. The firmware asks for 160x120.
constexpr size_t kMaxChunk_bytes = size_t{8} << 20;
constexpr size_t kMaxFields = 12;
//! A record's kind, body length and fields encode in at most this.
constexpr size_t kMaxRecordHead_bytes = 1 + 10 + kMaxFields * 10;

//! What a record is: one HAL call (its inputs and outputs), or a mark of the
//! host program (main) driving the firmware. The fields of each, in order,
//! are listed beside it; `blob` says what the bytes after the fields are.
enum class Kind : uint8_t {
    clock_now = 1,         //!< now_us (time)
    clock_sleep = 2,       //!< deadline_us (time)
    serial_open = 3,       //!< baud_hz, status, os_error, port; blob: the path
    serial_read = 4,       //!< port, max_bytes, status, os_error; blob: the bytes read
    serial_write = 5,      //!< port, status, accepted, os_error; blob: the bytes offered
    serial_settings = 6,   //!< port, status, baud_in, baud_out, data_bits, parity, stop_bits, flags (hw, sw, raw)
    serial_close = 7,      //!< port
    camera_open = 8,       //!< status, os_error, width, height, input, standard, buffer_count, flags
                           //!< (ppm_directory, ppm_every_file), then the format: width, height,
                           //!< bytes_per_line, pixel format; blob: the device
    camera_dequeue = 9,    //!< status, os_error, sequence, timestamp_us (time), buffer_index, bytes
    camera_release = 10,   //!< buffer_index
    camera_restart = 11,   //!< status, os_error
    camera_close = 12,     //!< (none)
    camera_counters = 13,  //!< frames, dropped, error_flagged, sequence_gaps, restarts
    camera_error_text = 14,  //!< blob: the text
    console_open = 15,     //!< status, os_error; blob: the spec
    console_read = 16,     //!< max_bytes, status, os_error; blob: the bytes read
    console_write = 17,    //!< accepted; blob: the bytes offered
    console_flush = 18,    //!< (none)
    console_dropped = 19,  //!< bytes
    console_close = 20,    //!< (none)
    stop_requested = 21,   //!< value
    stop_signal = 22,      //!< signal number
    telemetry_open = 23,   //!< truncate, status, os_error, was_empty; blob: the path
    telemetry_write = 24,  //!< status, accepted, os_error; blob: the bytes offered
    telemetry_is_open = 25,  //!< value
    telemetry_close = 26,  //!< (none)
    file_write = 27,       //!< status, os_error, path_bytes; blob: the path, then the data
    file_remove = 28,      //!< blob: the path
    camera_waiting = 29,   //!< what is waiting (hal::CameraWaiting: nothing, frame, trouble)
    camera_pixels = 30,    //!< buffer_index, readable; blob: the frame's bytes (none when not readable)
    host_call = 40,        //!< call, a0, a1, a2 (doubles as their bit patterns); blob: its text
    host_stop = 41,        //!< value: the host's stop check said stop
    checkpoint = 42,       //!< control_cycle, state, pose_known, x, y, theta, v, omega (doubles as bits)
    end = 63,              //!< records before this one
};

//! "serial_read", ...; "unknown" for a value not in the list.
const char* kind_name(Kind kind);
//! Fields of a kind, or -1 when the kind is unknown.
int field_count(Kind kind);

//! One decoded record. Fields are absolute (times are times, not deltas);
//! a signed field holds its int64 value cast to uint64.
struct Record {
    Kind kind;
    uint64_t fields[kMaxFields];
    const uint8_t* blob;  //!< into the reader's chunk buffer: valid until the next read
    size_t blob_bytes;
    uint64_t offset;      //!< file offset of the record's kind byte
    uint64_t index;       //!< 0-based record number in the file
};

uint32_t crc32(const uint8_t* bytes, size_t length, uint32_t crc = 0);

//! Where the writer's bytes go. False: the write failed (the writer stops).
using SinkFunction = bool (*)(void* context, const uint8_t* bytes, size_t length);

//! Encodes records into `buffer` (one chunk's payload) and hands whole
//! chunks to the sink. A record larger than the buffer goes out as a chunk
//! of its own, its blob straight from the caller's memory (no copy).
class Writer {
public:
    void begin(uint8_t* buffer, size_t capacity, SinkFunction sink, void* context);
    //! The file header. Call once, first.
    bool write_header(const char* text, size_t length);
    //! Appends a record; `count` must be field_count(kind). The blob is
    //! `blob` then `tail` (a path and a file's data). False once the sink has
    //! failed or the record cannot be written (over kMaxChunk_bytes).
    bool append(Kind kind, const uint64_t* fields, size_t count, const uint8_t* blob, size_t blob_bytes,
                const uint8_t* tail = nullptr, size_t tail_bytes = 0);
    //! Sends the buffered records as one chunk (nothing when empty).
    bool flush();

    bool failed() const { return m_failed; }
    size_t buffered_bytes() const { return m_used; }
    uint64_t bytes_written() const { return m_written; }
    uint64_t records() const { return m_records; }
    uint64_t chunks() const { return m_chunks; }

private:
    bool emit(const uint8_t* bytes, size_t length);
    bool emit_chunk_header(size_t payload_bytes, uint32_t crc);

    uint8_t* m_buffer = nullptr;
    size_t m_capacity = 0;
    size_t m_used = 0;
    SinkFunction m_sink = nullptr;
    void* m_context = nullptr;
    uint64_t m_time_us = 0;  // the last clock reading: times are coded against it
    uint64_t m_written = 0;
    uint64_t m_records = 0;
    uint64_t m_chunks = 0;
    bool m_failed = false;
};

//! Where the reader's bytes come from: up to max bytes into dst, the count
//! in *got (0 at the end of the file). False: a read error.
using SourceFunction = bool (*)(void* context, uint8_t* dst, size_t max, size_t* got);

enum class ReadStatus : uint8_t {
    ok,          //!< a record was read
    ended,       //!< the end record was read, and nothing follows it
    truncated,   //!< the file stops early: in a chunk, or after the last chunk without the end record
    damaged,     //!< bad magic, a checksum mismatch, a malformed record
    wrong_version,
    read_error,  //!< the source failed
};

//! Decodes a recording; every failure names the file and the offset
//! ("run.rec: offset 1234: chunk checksum mismatch ...").
class Reader {
public:
    //! `name` is used in messages and must outlive the reader.
    void begin(const char* name, uint8_t* chunk_buffer, size_t capacity, SourceFunction source, void* context);
    //! Reads and checks the header; its text (NUL-terminated) into text_out.
    ReadStatus read_header(char* text_out, size_t capacity, size_t* length_out);
    //! The next record. After a status other than ok, every call repeats it.
    ReadStatus next(Record* out);

    ReadStatus status() const { return m_status; }
    //! What went wrong ("" while ok).
    const char* message() const { return m_message; }
    uint32_t version() const { return m_version; }
    uint64_t records() const { return m_records; }
    uint64_t offset() const { return m_offset; }  //!< bytes taken from the source so far

private:
    ReadStatus fail(ReadStatus status, uint64_t offset, const char* format, ...) __attribute__((format(printf, 4, 5)));
    bool read_exact(uint8_t* dst, size_t length, size_t* got);
    ReadStatus load_chunk();

    const char* m_name = "";
    uint8_t* m_chunk = nullptr;
    size_t m_capacity = 0;
    SourceFunction m_source = nullptr;
    void* m_context = nullptr;
    size_t m_chunk_bytes = 0;     // payload of the current chunk
    size_t m_position = 0;        // next record in it
    uint64_t m_chunk_offset = 0;  // file offset of its payload
    uint64_t m_offset = 0;
    uint64_t m_time_us = 0;
    uint64_t m_records = 0;
    uint32_t m_version = 0;
    ReadStatus m_status = ReadStatus::ok;
    char m_message[256] = {};
};

//! Bit patterns of doubles in fields (exact: a recording keeps every bit).
uint64_t double_bits(double value);
double bits_double(uint64_t bits);

}  // namespace recording
}  // namespace hal
