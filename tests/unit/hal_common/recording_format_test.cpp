// The recording file's format (hal/recording_format.hpp): what the writer
// puts down the reader gets back, field for field and byte for byte, and a
// file that is not a whole recording answers with what is wrong, naming the
// file and the offset.
#include <CppUTest/TestHarness.h>

#include <cstring>
#include <string>
#include <vector>

#include "hal/recording_format.hpp"

using hal::recording::Kind;
using hal::recording::ReadStatus;
using hal::recording::Reader;
using hal::recording::Record;
using hal::recording::Writer;

namespace {

bool append_to(void* context, const uint8_t* bytes, size_t length) {
    static_cast<std::string*>(context)->append(reinterpret_cast<const char*>(bytes), length);
    return true;
}

bool refuse(void*, const uint8_t*, size_t) { return false; }

struct Source {
    const std::string* bytes;
    size_t at;
};

// Hands out at most 7 bytes a call, so the reader's loops are exercised.
bool read_from(void* context, uint8_t* dst, size_t max, size_t* got) {
    auto& source = *static_cast<Source*>(context);
    size_t n = source.bytes->size() - source.at;
    n = n < max ? n : max;
    n = n < 7 ? n : 7;
    std::memcpy(dst, source.bytes->data() + source.at, n);
    source.at += n;
    *got = n;
    return true;
}

uint64_t s64(int64_t value) { return static_cast<uint64_t>(value); }

// A small recording: a header, a few calls, a frame bigger than the
// writer's buffer, the end.
std::string small_recording(size_t buffer_bytes = 256) {
    std::string file;
    std::vector<uint8_t> buffer(buffer_bytes);
    Writer writer;
    writer.begin(buffer.data(), buffer.size(), append_to, &file);
    const char header[] = "program=test\n";
    CHECK_TRUE(writer.write_header(header, sizeof header - 1));
    const uint64_t now[] = {1000000};
    CHECK_TRUE(writer.append(Kind::clock_now, now, 1, nullptr, 0));
    const uint8_t rx[] = {0x1B, 0x02, 0x00, 0xFF};
    const uint64_t read[] = {0, 256, 0, 0};
    CHECK_TRUE(writer.append(Kind::serial_read, read, 4, rx, sizeof rx));
    const uint64_t later[] = {1010000};
    CHECK_TRUE(writer.append(Kind::clock_now, later, 1, nullptr, 0));
    const uint64_t failed[] = {s64(-1), 256, 3, s64(-5)};  // port -1, status error, errno -5
    CHECK_TRUE(writer.append(Kind::serial_read, failed, 4, nullptr, 0));
    std::vector<uint8_t> frame(1000);
    for (size_t i = 0; i < frame.size(); ++i) {
        frame[i] = static_cast<uint8_t>(i * 7);
    }
    const uint64_t dequeue[] = {0, 0, 42, 1005000, 2, frame.size()};  // a timestamp before the last clock reading
    CHECK_TRUE(writer.append(Kind::camera_dequeue, dequeue, 6, nullptr, 0));
    const uint64_t pixels[] = {2, 1};
    CHECK_TRUE(writer.append(Kind::camera_pixels, pixels, 2, frame.data(), frame.size()));
    const uint64_t sleep[] = {1020000};
    CHECK_TRUE(writer.append(Kind::clock_sleep, sleep, 1, nullptr, 0));
    const uint64_t end[] = {writer.records()};
    CHECK_TRUE(writer.append(Kind::end, end, 1, nullptr, 0));
    CHECK_TRUE(writer.flush());
    return file;
}

struct Opened {
    std::string file;
    Source source;
    std::vector<uint8_t> chunk;
    Reader reader;
    char text[256];
    size_t text_bytes;
    ReadStatus header_status;

    explicit Opened(const std::string& bytes, size_t chunk_bytes = 4096)
        : file(bytes), source{&file, 0}, chunk(chunk_bytes), reader(), text{}, text_bytes(0) {
        reader.begin("run.rec", chunk.data(), chunk.size(), read_from, &source);
        header_status = reader.read_header(text, sizeof text, &text_bytes);
    }
    ReadStatus read_all() {
        Record record{};
        ReadStatus status = ReadStatus::ok;
        while ((status = reader.next(&record)) == ReadStatus::ok) {
        }
        return status;
    }
};

void put_u32(std::string* file, size_t at, uint32_t value) {
    for (int i = 0; i < 4; ++i) {
        (*file)[at + static_cast<size_t>(i)] = static_cast<char>(value >> (8 * i));
    }
}

// Where the first chunk begins: after the magic, version, length, text and crc.
size_t first_chunk_offset(const std::string& file) {
    const auto text_bytes = static_cast<uint8_t>(file[12]);
    return 16u + text_bytes + 4u;
}

}  // namespace

TEST_GROUP(RecordingFormat){};

TEST(RecordingFormat, WhatIsWrittenIsReadBackFieldForFieldAndByteForByte) {
    Opened opened(small_recording());
    CHECK_TRUE(opened.header_status == ReadStatus::ok);
    STRCMP_EQUAL("program=test\n", opened.text);
    Record r{};
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    CHECK_TRUE(r.kind == Kind::clock_now);
    UNSIGNED_LONGLONGS_EQUAL(1000000, r.fields[0]);
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    CHECK_TRUE(r.kind == Kind::serial_read);
    UNSIGNED_LONGLONGS_EQUAL(256, r.fields[1]);
    LONGS_EQUAL(4, r.blob_bytes);
    BYTES_EQUAL(0xFF, r.blob[3]);
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    UNSIGNED_LONGLONGS_EQUAL(1010000, r.fields[0]);
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    LONGLONGS_EQUAL(-1, static_cast<int64_t>(r.fields[0]));
    LONGLONGS_EQUAL(-5, static_cast<int64_t>(r.fields[3]));
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    CHECK_TRUE(r.kind == Kind::camera_dequeue);
    UNSIGNED_LONGLONGS_EQUAL(1005000, r.fields[3]);
    UNSIGNED_LONGLONGS_EQUAL(1000, r.fields[5]);
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    CHECK_TRUE(r.kind == Kind::camera_pixels);
    LONGS_EQUAL(2, static_cast<int64_t>(r.fields[0]));
    LONGS_EQUAL(1000, r.blob_bytes);
    BYTES_EQUAL(static_cast<uint8_t>(999 * 7), r.blob[999]);
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    CHECK_TRUE(r.kind == Kind::clock_sleep);
    UNSIGNED_LONGLONGS_EQUAL(1020000, r.fields[0]);
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ended);
    CHECK_TRUE(r.kind == Kind::end);
    UNSIGNED_LONGLONGS_EQUAL(7, r.index);
}

TEST(RecordingFormat, TheSameRecordsMakeTheSameFileWhateverTheBufferSize) {
    // A frame too big for the buffer goes out as a chunk of its own; the
    // records, their order and their bytes are the same.
    Opened small(small_recording(256));
    Opened large(small_recording(65536));
    Record a{};
    Record b{};
    for (;;) {
        const ReadStatus sa = small.reader.next(&a);
        const ReadStatus sb = large.reader.next(&b);
        CHECK_TRUE(sa == sb);
        CHECK_TRUE(a.kind == b.kind);
        MEMCMP_EQUAL(a.fields, b.fields, sizeof a.fields);
        LONGS_EQUAL(a.blob_bytes, b.blob_bytes);
        if (a.blob_bytes > 0) {
            MEMCMP_EQUAL(a.blob, b.blob, a.blob_bytes);
        }
        if (sa != ReadStatus::ok) {
            break;
        }
    }
}

TEST(RecordingFormat, AClockReadingTenMillisecondsAfterTheLastTakesFiveBytes) {
    std::string file;
    uint8_t buffer[64];
    Writer writer;
    writer.begin(buffer, sizeof buffer, append_to, &file);
    const uint64_t first[] = {123456789012ull};
    const uint64_t second[] = {123456799012ull};
    CHECK_TRUE(writer.append(Kind::clock_now, first, 1, nullptr, 0));
    const size_t before = writer.buffered_bytes();
    CHECK_TRUE(writer.append(Kind::clock_now, second, 1, nullptr, 0));
    LONGS_EQUAL(5, writer.buffered_bytes() - before);  // kind, length, a 3-byte difference
}

TEST(RecordingFormat, AnEmptyFileSaysSoNamingTheFile) {
    Opened opened("");
    CHECK_TRUE(opened.header_status == ReadStatus::truncated);
    STRCMP_EQUAL("run.rec: offset 0: the file is empty", opened.reader.message());
}

TEST(RecordingFormat, AFileThatIsNotARecordingIsRefusedAtOffsetZero) {
    Opened opened("P6\n160 120\n255\n and so on, a picture");
    CHECK_TRUE(opened.header_status == ReadStatus::damaged);
    STRCMP_CONTAINS("run.rec: offset 0: not a B21r recording", opened.reader.message());
}

TEST(RecordingFormat, ARecordingOfAnotherVersionNamesBothVersions) {
    std::string file = small_recording();
    put_u32(&file, 8, 1);
    Opened opened(file);
    CHECK_TRUE(opened.header_status == ReadStatus::wrong_version);
    STRCMP_EQUAL("run.rec: offset 8: recording format version 1; this build reads version 2", opened.reader.message());
}

TEST(RecordingFormat, ADamagedHeaderFailsItsChecksum) {
    std::string file = small_recording();
    file[17] = 'X';  // inside "program=test"
    Opened opened(file);
    CHECK_TRUE(opened.header_status == ReadStatus::damaged);
    STRCMP_CONTAINS("header checksum mismatch", opened.reader.message());
}

TEST(RecordingFormat, AFlippedByteInAChunkIsAChecksumMismatchAtTheChunksOffset) {
    std::string file = small_recording();
    const size_t chunk = first_chunk_offset(file);
    file[chunk + 12 + 3] = static_cast<char>(file[chunk + 12 + 3] ^ 0x10);
    Opened opened(file);
    CHECK_TRUE(opened.header_status == ReadStatus::ok);
    CHECK_TRUE(opened.read_all() == ReadStatus::damaged);
    STRCMP_CONTAINS(("run.rec: offset " + std::to_string(chunk) + ": chunk checksum mismatch").c_str(),
                    opened.reader.message());
}

TEST(RecordingFormat, AFileCutInsideAChunkIsTruncatedNamingTheChunk) {
    std::string file = small_recording();
    const size_t chunk = first_chunk_offset(file);
    file.resize(chunk + 20);
    Opened opened(file);
    CHECK_TRUE(opened.read_all() == ReadStatus::truncated);
    STRCMP_CONTAINS(("run.rec: offset " + std::to_string(chunk) + ": truncated chunk").c_str(), opened.reader.message());
}

TEST(RecordingFormat, AFileEndingBetweenChunksLacksItsEndRecord) {
    // What a killed run leaves: whole chunks, no end record.
    std::string file;
    uint8_t buffer[64];
    Writer writer;
    writer.begin(buffer, sizeof buffer, append_to, &file);
    CHECK_TRUE(writer.write_header("program=test\n", 13));
    const uint64_t now[] = {5};
    CHECK_TRUE(writer.append(Kind::clock_now, now, 1, nullptr, 0));
    CHECK_TRUE(writer.flush());
    Opened opened(file);
    Record r{};
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::ok);
    CHECK_TRUE(opened.reader.next(&r) == ReadStatus::truncated);
    STRCMP_CONTAINS(("offset " + std::to_string(file.size()) + ": the recording stops after 1 records without its end record")
                        .c_str(),
                    opened.reader.message());
}

TEST(RecordingFormat, AnUnknownRecordKindIsDamageNamingItsOffset) {
    std::string file;
    uint8_t buffer[64];
    Writer writer;
    writer.begin(buffer, sizeof buffer, append_to, &file);
    CHECK_TRUE(writer.write_header("", 0));
    const uint64_t now[] = {5};
    CHECK_TRUE(writer.append(Kind::clock_now, now, 1, nullptr, 0));
    CHECK_TRUE(writer.flush());
    const size_t payload = 16 + 4 + 12;
    file[payload] = static_cast<char>(200);
    const uint32_t crc = hal::recording::crc32(reinterpret_cast<const uint8_t*>(file.data()) + payload, file.size() - payload);
    put_u32(&file, payload - 4, crc);
    Opened opened(file);
    CHECK_TRUE(opened.read_all() == ReadStatus::damaged);
    STRCMP_EQUAL(("run.rec: offset " + std::to_string(payload) + ": record 0: unknown kind 200").c_str(),
                 opened.reader.message());
}

TEST(RecordingFormat, BytesAfterTheEndRecordAreDamage) {
    std::string file = small_recording() + "more";
    Opened opened(file);
    CHECK_TRUE(opened.read_all() == ReadStatus::damaged);
    STRCMP_CONTAINS("data after the end record", opened.reader.message());
}

TEST(RecordingFormat, AWriterWhoseSinkFailsStopsAndSaysSo) {
    uint8_t buffer[64];
    Writer writer;
    writer.begin(buffer, sizeof buffer, refuse, nullptr);
    CHECK_FALSE(writer.write_header("x", 1));
    CHECK_TRUE(writer.failed());
    const uint64_t now[] = {5};
    CHECK_FALSE(writer.append(Kind::clock_now, now, 1, nullptr, 0));
}

TEST(RecordingFormat, AWriterRefusesARecordWithTheWrongNumberOfFields) {
    std::string file;
    uint8_t buffer[64];
    Writer writer;
    writer.begin(buffer, sizeof buffer, append_to, &file);
    const uint64_t fields[] = {1, 2};
    CHECK_FALSE(writer.append(Kind::clock_now, fields, 2, nullptr, 0));
    CHECK_TRUE(writer.failed());
}

TEST(RecordingFormat, DoublesKeepEveryBit) {
    const double values[] = {0.1 + 0.2, -0.0, 1e-310, 3.141592653589793};
    for (double v : values) {
        const uint64_t bits = hal::recording::double_bits(v);
        MEMCMP_EQUAL(&v, &bits, sizeof v);
        const double back = hal::recording::bits_double(bits);
        MEMCMP_EQUAL(&v, &back, sizeof v);
    }
}

TEST(RecordingFormat, Crc32IsZlibs) {
    const char text[] = "123456789";
    UNSIGNED_LONGS_EQUAL(0xCBF43926u, hal::recording::crc32(reinterpret_cast<const uint8_t*>(text), 9));
}
