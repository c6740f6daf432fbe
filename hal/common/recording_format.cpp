// The recording file's format: see hal/recording_format.hpp.
#include "hal/recording_format.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace hal {
namespace recording {
namespace {

// Per kind: its name, how many fields, which are signed (zigzag) and which
// are times (coded against the last clock reading). Bit i is field i.
struct KindInfo {
    const char* name;
    int fields;
    uint16_t signed_mask;
    uint16_t time_mask;
};

constexpr uint16_t bit(int i) { return static_cast<uint16_t>(1u << i); }

KindInfo info_of(Kind kind) {
    switch (kind) {
        case Kind::clock_now: return {"clock_now", 1, 0, bit(0)};
        case Kind::clock_sleep: return {"clock_sleep", 1, 0, bit(0)};
        case Kind::serial_open: return {"serial_open", 4, static_cast<uint16_t>(bit(2) | bit(3)), 0};
        case Kind::serial_read: return {"serial_read", 4, static_cast<uint16_t>(bit(0) | bit(3)), 0};
        case Kind::serial_write: return {"serial_write", 4, static_cast<uint16_t>(bit(0) | bit(3)), 0};
        case Kind::serial_settings: return {"serial_settings", 8, bit(0), 0};
        case Kind::serial_close: return {"serial_close", 1, bit(0), 0};
        case Kind::camera_open: return {"camera_open", 12, static_cast<uint16_t>(bit(1) | bit(4)), 0};
        case Kind::camera_dequeue: return {"camera_dequeue", 6, static_cast<uint16_t>(bit(1) | bit(4)), bit(3)};
        case Kind::camera_release: return {"camera_release", 1, bit(0), 0};
        case Kind::camera_restart: return {"camera_restart", 2, bit(1), 0};
        case Kind::camera_close: return {"camera_close", 0, 0, 0};
        case Kind::camera_counters: return {"camera_counters", 5, 0, 0};
        case Kind::camera_error_text: return {"camera_error_text", 0, 0, 0};
        case Kind::console_open: return {"console_open", 2, bit(1), 0};
        case Kind::console_read: return {"console_read", 3, bit(2), 0};
        case Kind::console_write: return {"console_write", 1, 0, 0};
        case Kind::console_flush: return {"console_flush", 0, 0, 0};
        case Kind::console_dropped: return {"console_dropped", 1, 0, 0};
        case Kind::console_close: return {"console_close", 0, 0, 0};
        case Kind::stop_requested: return {"stop_requested", 1, 0, 0};
        case Kind::stop_signal: return {"stop_signal", 1, bit(0), 0};
        case Kind::telemetry_open: return {"telemetry_open", 4, bit(2), 0};
        case Kind::telemetry_write: return {"telemetry_write", 3, bit(2), 0};
        case Kind::telemetry_is_open: return {"telemetry_is_open", 1, 0, 0};
        case Kind::telemetry_close: return {"telemetry_close", 0, 0, 0};
        case Kind::file_write: return {"file_write", 3, bit(1), 0};
        case Kind::file_remove: return {"file_remove", 0, 0, 0};
        case Kind::camera_waiting: return {"camera_waiting", 1, 0, 0};
        case Kind::camera_pixels: return {"camera_pixels", 2, bit(0), 0};
        case Kind::host_call: return {"host_call", 4, 0, 0};
        case Kind::host_stop: return {"host_stop", 1, 0, 0};
        case Kind::checkpoint: return {"checkpoint", 8, 0, 0};
        case Kind::end: return {"end", 1, 0, 0};
    }
    return {"unknown", -1, 0, 0};
}

// zlib's CRC-32 table (reflected polynomial 0xEDB88320), built at compile time.
struct CrcTable {
    uint32_t entry[256];
    constexpr CrcTable() : entry{} {
        for (uint32_t n = 0; n < 256; ++n) {
            uint32_t c = n;
            for (int k = 0; k < 8; ++k) {
                c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            }
            entry[n] = c;
        }
    }
};
constexpr CrcTable kCrc;

size_t put_varint(uint8_t* out, uint64_t value) {
    size_t n = 0;
    while (value >= 0x80u) {
        out[n++] = static_cast<uint8_t>(value | 0x80u);
        value >>= 7;
    }
    out[n++] = static_cast<uint8_t>(value);
    return n;
}

// False when the bytes end first or the number has more than 10 bytes.
bool get_varint(const uint8_t* bytes, size_t available, size_t* used, uint64_t* value) {
    uint64_t result = 0;
    for (size_t i = 0; i < available && i < 10; ++i) {
        result |= static_cast<uint64_t>(bytes[i] & 0x7Fu) << (7 * i);
        if ((bytes[i] & 0x80u) == 0) {
            *used = i + 1;
            *value = result;
            return true;
        }
    }
    return false;
}

uint64_t zigzag(uint64_t value_as_signed) {
    const auto v = static_cast<int64_t>(value_as_signed);
    return (value_as_signed << 1) ^ static_cast<uint64_t>(v >> 63);
}

uint64_t unzigzag(uint64_t coded) { return (coded >> 1) ^ (~(coded & 1u) + 1u); }

void put_u32(uint8_t* out, uint32_t value) {
    for (int i = 0; i < 4; ++i) {
        out[i] = static_cast<uint8_t>(value >> (8 * i));
    }
}

uint32_t get_u32(const uint8_t* bytes) {
    return static_cast<uint32_t>(bytes[0]) | static_cast<uint32_t>(bytes[1]) << 8 |
           static_cast<uint32_t>(bytes[2]) << 16 | static_cast<uint32_t>(bytes[3]) << 24;
}

}  // namespace

const char* kind_name(Kind kind) { return info_of(kind).name; }

int field_count(Kind kind) { return info_of(kind).fields; }

uint32_t crc32(const uint8_t* bytes, size_t length, uint32_t crc) {
    crc = ~crc;
    for (size_t i = 0; i < length; ++i) {
        crc = kCrc.entry[(crc ^ bytes[i]) & 0xFFu] ^ (crc >> 8);
    }
    return ~crc;
}

uint64_t double_bits(double value) {
    uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    return bits;
}

double bits_double(uint64_t bits) {
    double value = 0.0;
    std::memcpy(&value, &bits, sizeof value);
    return value;
}

// ---- the writer ------------------------------------------------------------------

void Writer::begin(uint8_t* buffer, size_t capacity, SinkFunction sink, void* context) {
    *this = Writer{};
    m_buffer = buffer;
    m_capacity = capacity;
    m_sink = sink;
    m_context = context;
}

bool Writer::emit(const uint8_t* bytes, size_t length) {
    if (m_failed) {
        return false;
    }
    if (length > 0 && !m_sink(m_context, bytes, length)) {
        m_failed = true;
        return false;
    }
    m_written += length;
    return true;
}

bool Writer::emit_chunk_header(size_t payload_bytes, uint32_t crc) {
    uint8_t header[kChunkHeader_bytes];
    std::memcpy(header, kChunkSync, sizeof kChunkSync);
    put_u32(header + 4, static_cast<uint32_t>(payload_bytes));
    put_u32(header + 8, crc);
    ++m_chunks;
    return emit(header, sizeof header);
}

bool Writer::write_header(const char* text, size_t length) {
    uint8_t fixed[16];
    std::memcpy(fixed, kMagic, sizeof kMagic);
    put_u32(fixed + 8, kVersion);
    put_u32(fixed + 12, static_cast<uint32_t>(length));
    const auto* text_bytes = reinterpret_cast<const uint8_t*>(text);
    uint8_t crc[4];
    put_u32(crc, crc32(text_bytes, length, crc32(fixed + 8, 8)));
    return emit(fixed, sizeof fixed) && emit(text_bytes, length) && emit(crc, sizeof crc);
}

bool Writer::append(Kind kind, const uint64_t* fields, size_t count, const uint8_t* blob, size_t blob_bytes,
                    const uint8_t* tail, size_t tail_bytes) {
    const KindInfo info = info_of(kind);
    if (m_failed || info.fields < 0 || count != static_cast<size_t>(info.fields)) {
        m_failed = true;  // a programming error in the caller: stop rather than write a bad file
        return false;
    }
    uint8_t coded[kMaxFields * 10];
    size_t coded_bytes = 0;
    for (size_t i = 0; i < count; ++i) {
        uint64_t value = fields[i];
        if ((info.time_mask & (1u << i)) != 0) {
            value = zigzag(value - m_time_us);
        } else if ((info.signed_mask & (1u << i)) != 0) {
            value = zigzag(value);
        }
        coded_bytes += put_varint(coded + coded_bytes, value);
    }
    uint8_t head[kMaxRecordHead_bytes];
    size_t head_bytes = 0;
    head[head_bytes++] = static_cast<uint8_t>(kind);
    head_bytes += put_varint(head + head_bytes, coded_bytes + blob_bytes + tail_bytes);
    std::memcpy(head + head_bytes, coded, coded_bytes);
    head_bytes += coded_bytes;
    const size_t total = head_bytes + blob_bytes + tail_bytes;
    if (total > kMaxChunk_bytes) {
        m_failed = true;  // no reader would take it
        return false;
    }
    if (m_used + total > m_capacity && !flush()) {
        return false;
    }
    if (total > m_capacity) {
        // A record larger than the buffer (a frame): a chunk of its own, the
        // blob straight from the caller's memory.
        const uint32_t crc = crc32(tail, tail_bytes, crc32(blob, blob_bytes, crc32(head, head_bytes)));
        if (!emit_chunk_header(total, crc) || !emit(head, head_bytes) || !emit(blob, blob_bytes) ||
            !emit(tail, tail_bytes)) {
            return false;
        }
    } else {
        std::memcpy(m_buffer + m_used, head, head_bytes);
        if (blob_bytes > 0) {
            std::memcpy(m_buffer + m_used + head_bytes, blob, blob_bytes);
        }
        if (tail_bytes > 0) {
            std::memcpy(m_buffer + m_used + head_bytes + blob_bytes, tail, tail_bytes);
        }
        m_used += total;
    }
    if (kind == Kind::clock_now) {
        m_time_us = fields[0];
    }
    ++m_records;
    return true;
}

bool Writer::flush() {
    if (m_failed) {
        return false;
    }
    if (m_used == 0) {
        return true;
    }
    const size_t payload = m_used;
    m_used = 0;
    return emit_chunk_header(payload, crc32(m_buffer, payload)) && emit(m_buffer, payload);
}

// ---- the reader ------------------------------------------------------------------

void Reader::begin(const char* name, uint8_t* chunk_buffer, size_t capacity, SourceFunction source, void* context) {
    m_name = name;
    m_chunk = chunk_buffer;
    m_capacity = capacity;
    m_source = source;
    m_context = context;
    m_chunk_bytes = 0;
    m_position = 0;
    m_chunk_offset = 0;
    m_offset = 0;
    m_time_us = 0;
    m_records = 0;
    m_version = 0;
    m_status = ReadStatus::ok;
    m_message[0] = '\0';
}

ReadStatus Reader::fail(ReadStatus status, uint64_t offset, const char* format, ...) {
    m_status = status;
    int n = std::snprintf(m_message, sizeof m_message, "%s: offset %llu: ", m_name,
                          static_cast<unsigned long long>(offset));
    if (n < 0) {
        n = 0;
    }
    if (static_cast<size_t>(n) < sizeof m_message) {
        va_list args;
        va_start(args, format);
        (void)std::vsnprintf(m_message + n, sizeof m_message - static_cast<size_t>(n), format, args);
        va_end(args);
    }
    return status;
}

bool Reader::read_exact(uint8_t* dst, size_t length, size_t* got) {
    *got = 0;
    while (*got < length) {
        size_t n = 0;
        if (!m_source(m_context, dst + *got, length - *got, &n)) {
            return false;
        }
        if (n == 0) {
            break;
        }
        *got += n;
        m_offset += n;
    }
    return true;
}

ReadStatus Reader::read_header(char* text_out, size_t capacity, size_t* length_out) {
    *length_out = 0;
    if (capacity == 0) {
        return fail(ReadStatus::damaged, 0, "no room for the header text");  // a caller's mistake, named
    }
    text_out[0] = '\0';
    uint8_t fixed[16];
    size_t got = 0;
    if (!read_exact(fixed, sizeof fixed, &got)) {
        return fail(ReadStatus::read_error, m_offset, "read failed");
    }
    if (got >= sizeof kMagic && std::memcmp(fixed, kMagic, sizeof kMagic) != 0) {
        return fail(ReadStatus::damaged, 0, "not a B21r recording (it does not begin with \"B21RREC\")");
    }
    if (got < sizeof fixed) {
        return got == 0 ? fail(ReadStatus::truncated, 0, "the file is empty")
                        : fail(ReadStatus::truncated, got, "the file ends inside its header (%zu of 16 bytes)", got);
    }
    m_version = get_u32(fixed + 8);
    if (m_version != kVersion) {
        return fail(ReadStatus::wrong_version, 8, "recording format version %lu; this build reads version %lu",
                    static_cast<unsigned long>(m_version), static_cast<unsigned long>(kVersion));
    }
    const uint32_t text_bytes = get_u32(fixed + 12);
    const size_t allowed = capacity - 1 < kMaxHeaderText_bytes ? capacity - 1 : kMaxHeaderText_bytes;
    if (text_bytes > allowed) {
        return fail(ReadStatus::damaged, 12, "a header text of %lu bytes, over the %zu allowed",
                    static_cast<unsigned long>(text_bytes), allowed);
    }
    auto* text = reinterpret_cast<uint8_t*>(text_out);
    if (!read_exact(text, text_bytes, &got)) {
        return fail(ReadStatus::read_error, m_offset, "read failed");
    }
    if (got < text_bytes) {
        return fail(ReadStatus::truncated, m_offset, "the file ends inside its header text (%zu of %lu bytes)", got,
                    static_cast<unsigned long>(text_bytes));
    }
    uint8_t stored[4];
    if (!read_exact(stored, sizeof stored, &got)) {
        return fail(ReadStatus::read_error, m_offset, "read failed");
    }
    if (got < sizeof stored) {
        return fail(ReadStatus::truncated, m_offset, "the file ends inside its header checksum");
    }
    const uint32_t computed = crc32(text, text_bytes, crc32(fixed + 8, 8));
    if (get_u32(stored) != computed) {
        return fail(ReadStatus::damaged, 16u + text_bytes, "header checksum mismatch (stored 0x%08lx, computed 0x%08lx)",
                    static_cast<unsigned long>(get_u32(stored)), static_cast<unsigned long>(computed));
    }
    text_out[text_bytes] = '\0';
    *length_out = text_bytes;
    return ReadStatus::ok;
}

ReadStatus Reader::load_chunk() {
    const uint64_t start = m_offset;
    uint8_t header[kChunkHeader_bytes];
    size_t got = 0;
    if (!read_exact(header, sizeof header, &got)) {
        return fail(ReadStatus::read_error, m_offset, "read failed");
    }
    if (got == 0) {
        return fail(ReadStatus::truncated, start,
                    "the recording stops after %llu records without its end record (the run did not finish: "
                    "killed, crashed, or out of disk)",
                    static_cast<unsigned long long>(m_records));
    }
    if (got < sizeof header) {
        return fail(ReadStatus::truncated, start, "the file ends inside a chunk header (%zu of %zu bytes)", got,
                    sizeof header);
    }
    if (std::memcmp(header, kChunkSync, sizeof kChunkSync) != 0) {
        return fail(ReadStatus::damaged, start, "no chunk begins here (bad sync bytes): the file is damaged");
    }
    const uint32_t length = get_u32(header + 4);
    const uint32_t stored = get_u32(header + 8);
    if (length == 0 || length > m_capacity) {
        return fail(ReadStatus::damaged, start, "a chunk of %lu bytes (this reader takes 1 to %zu): the file is damaged",
                    static_cast<unsigned long>(length), m_capacity);
    }
    if (!read_exact(m_chunk, length, &got)) {
        return fail(ReadStatus::read_error, m_offset, "read failed");
    }
    if (got < length) {
        return fail(ReadStatus::truncated, start, "truncated chunk: its header says %lu bytes, the file ends after %zu",
                    static_cast<unsigned long>(length), got);
    }
    const uint32_t computed = crc32(m_chunk, length);
    if (computed != stored) {
        return fail(ReadStatus::damaged, start,
                    "chunk checksum mismatch (stored 0x%08lx, computed 0x%08lx): the file is damaged",
                    static_cast<unsigned long>(stored), static_cast<unsigned long>(computed));
    }
    m_chunk_offset = start + sizeof header;
    m_chunk_bytes = length;
    m_position = 0;
    return ReadStatus::ok;
}

ReadStatus Reader::next(Record* out) {
    if (m_status != ReadStatus::ok) {
        return m_status;
    }
    if (m_position >= m_chunk_bytes) {
        const ReadStatus loaded = load_chunk();
        if (loaded != ReadStatus::ok) {
            return loaded;
        }
    }
    const uint64_t offset = m_chunk_offset + m_position;
    const uint8_t* bytes = m_chunk + m_position;
    const size_t available = m_chunk_bytes - m_position;
    const auto kind = static_cast<Kind>(bytes[0]);
    const KindInfo info = info_of(kind);
    if (info.fields < 0) {
        return fail(ReadStatus::damaged, offset, "record %llu: unknown kind %u",
                    static_cast<unsigned long long>(m_records), static_cast<unsigned>(bytes[0]));
    }
    size_t used = 0;
    uint64_t body_bytes = 0;
    if (!get_varint(bytes + 1, available - 1, &used, &body_bytes) || body_bytes > available - 1 - used) {
        return fail(ReadStatus::damaged, offset, "record %llu (%s) runs past the end of its chunk",
                    static_cast<unsigned long long>(m_records), info.name);
    }
    const uint8_t* body = bytes + 1 + used;
    const auto body_length = static_cast<size_t>(body_bytes);
    size_t at = 0;
    Record record{};
    record.kind = kind;
    for (int i = 0; i < info.fields; ++i) {
        uint64_t value = 0;
        size_t n = 0;
        if (!get_varint(body + at, body_length - at, &n, &value)) {
            return fail(ReadStatus::damaged, offset, "record %llu (%s) is too short for its %d fields",
                        static_cast<unsigned long long>(m_records), info.name, info.fields);
        }
        at += n;
        if ((info.time_mask & (1u << i)) != 0) {
            value = m_time_us + unzigzag(value);
        } else if ((info.signed_mask & (1u << i)) != 0) {
            value = unzigzag(value);
        }
        record.fields[i] = value;
    }
    record.blob = body + at;
    record.blob_bytes = body_length - at;
    record.offset = offset;
    record.index = m_records;
    m_position += 1 + used + body_length;
    if (kind == Kind::clock_now) {
        m_time_us = record.fields[0];
    }
    ++m_records;
    *out = record;
    if (kind != Kind::end) {
        return ReadStatus::ok;
    }
    if (record.fields[0] != record.index) {
        return fail(ReadStatus::damaged, offset, "the end record counts %llu records before it; the file has %llu",
                    static_cast<unsigned long long>(record.fields[0]), static_cast<unsigned long long>(record.index));
    }
    uint8_t extra = 0;
    size_t got = 0;
    if (m_position < m_chunk_bytes || (read_exact(&extra, 1, &got) && got > 0)) {
        return fail(ReadStatus::damaged, m_position < m_chunk_bytes ? m_chunk_offset + m_position : m_offset - 1,
                    "data after the end record");
    }
    m_status = ReadStatus::ended;
    return ReadStatus::ended;
}

}  // namespace recording
}  // namespace hal
