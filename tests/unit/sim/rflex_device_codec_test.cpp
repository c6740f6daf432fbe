// The simulator's own rFLEX frame codec against the fact sheet's wire bytes
// (section 6, the independent reference) and hand-computed frames.
#include <CppUTest/TestHarness.h>

#include "sim_harness.hpp"

using sim::rflex::DecodeResult;
using sim::rflex::FrameDecoder;
using simtest::Bytes;
using simtest::hex;

namespace {

// Feeds bytes; returns the results that were not `none`.
std::vector<DecodeResult> feed(FrameDecoder& d, const Bytes& bytes) {
    std::vector<DecodeResult> out;
    for (uint8_t b : bytes) {
        const DecodeResult r = d.push(b);
        if (r != DecodeResult::none) out.push_back(r);
    }
    return out;
}

struct WorkedExample {
    const char* name;
    const char* bytes;
    uint8_t port, id, opcode, length;
};

// Fact sheet section 6, every frame it gives.
const WorkedExample kExamples[] = {
    {"6(a) frame 1, ROS v=0.1", "1B 02 02 00 07 0E 00 00 00 28 3C 00 01 19 A4 00 00 75 30 01 E7 1B 03", 2, 0, 7, 14},
    {"6(a) frame 2, rotation 0", "1B 02 02 00 07 0E 01 00 00 00 00 00 01 86 A0 00 00 88 B8 01 1C 1B 03", 2, 0, 7, 14},
    {"6(a) PL variant", "1B 02 02 00 07 0E 00 00 00 28 3C 00 00 C9 2C 00 00 75 30 01 BE 1B 03", 2, 0, 7, 14},
    {"6(a) reverse", "1B 02 02 00 07 0E 00 00 00 28 3C 00 01 19 A4 00 00 75 30 00 E6 1B 03", 2, 0, 7, 14},
    {"6(b) brake on", "1B 02 02 00 0B 00 09 1B 03", 2, 0, 11, 0},
    {"6(b) brake off", "1B 02 02 00 0C 00 0E 1B 03", 2, 0, 12, 0},
    {"6(c) sonar on", "1B 02 04 04 00 0D 00 00 75 30 00 00 00 00 00 00 00 00 02 4A 1B 03", 4, 4, 0, 13},
    {"6(c) sonar off", "1B 02 04 04 00 0D 00 00 00 00 00 00 00 00 00 00 00 00 00 0D 1B 03", 4, 4, 0, 13},
    {"6(d) system status", "1B 02 01 00 01 00 00 1B 03", 1, 0, 1, 0},
    {"odometry on", "1B 02 02 00 22 08 00 01 86 A0 00 00 00 03 0C 1B 03", 2, 0, 34, 8},
    {"odometry off", "1B 02 02 00 22 08 00 00 00 00 00 00 00 00 28 1B 03", 2, 0, 34, 8},
    {"DIO on", "1B 02 05 00 00 04 00 01 86 A0 26 1B 03", 5, 0, 0, 4},
    {"MOT_SET_DEFAULTS", "1B 02 02 00 0A 00 08 1B 03", 2, 0, 10, 0},
    {"joystick poll", "1B 02 03 00 00 00 03 1B 03", 3, 0, 0, 0},
    {"IR on", "1B 02 06 00 00 15 00 00 00 00 00 00 00 46 00 00 00 0A 00 00 00 14 00 00 00 96 02 DF 1B 03", 6, 0, 0, 21},
    {"PL init axis 0", "1B 02 02 00 07 0E 00 00 00 00 00 00 00 C9 2C 00 00 00 00 00 EE 1B 03", 2, 0, 7, 14},
    {"PL init axis 1", "1B 02 02 00 07 0E 01 00 00 00 00 00 00 02 53 00 00 00 00 00 5B 1B 03", 2, 0, 7, 14},
};

}  // namespace

TEST_GROUP(DeviceCodec){};

TEST(DeviceCodec, DecodesEveryWorkedExampleOfTheFactSheet) {
    for (const WorkedExample& e : kExamples) {
        FrameDecoder d;
        const std::vector<DecodeResult> r = feed(d, hex(e.bytes));
        LONGS_EQUAL_TEXT(1, r.size(), e.name);
        CHECK_TEXT(r[0] == DecodeResult::frame, e.name);
        LONGS_EQUAL_TEXT(e.port, d.frame().port, e.name);
        LONGS_EQUAL_TEXT(e.id, d.frame().id, e.name);
        LONGS_EQUAL_TEXT(e.opcode, d.frame().opcode, e.name);
        LONGS_EQUAL_TEXT(e.length, d.frame().length, e.name);
    }
}

TEST(DeviceCodec, DecodesTheVelocityExampleIntoItsFields) {
    FrameDecoder d;
    feed(d, hex(kExamples[0].bytes));
    const uint8_t* p = d.frame().data;
    LONGS_EQUAL(0, p[0]);                                     // axis 0
    LONGS_EQUAL(10300, sim::rflex::get_u32(p + 1));           // 0.1 m/s x 103000
    LONGS_EQUAL(72100, sim::rflex::get_u32(p + 5));           // 0.7 m/s^2 x 103000
    LONGS_EQUAL(30000, sim::rflex::get_u32(p + 9));           // torque
    LONGS_EQUAL(1, p[13]);                                    // direction: >= 0
}

TEST(DeviceCodec, EncodesTheFactSheetsFramesByteForByte) {
    // The encoder builds the same frames from their fields.
    for (const WorkedExample& e : kExamples) {
        FrameDecoder d;
        feed(d, hex(e.bytes));
        uint8_t out[64];
        const size_t n = sim::rflex::encode_frame(d.frame(), out, sizeof out);
        const Bytes expected = hex(e.bytes);
        LONGS_EQUAL_TEXT(expected.size(), n, e.name);
        MEMCMP_EQUAL_TEXT(expected.data(), out, n, e.name);
    }
}

TEST(DeviceCodec, EncodesAHandComputedDioReport) {
    // DIO_REPORT port 5, id 7, opcode 1, LEN 7: timestamp 0x00000100,
    // address 0x42, data 0x0004. XOR: 05^07=02 ^01=03 ^07=04 ^01=05 ^42=47 ^04=43.
    sim::rflex::Frame f{};
    f.port = 5;
    f.id = 7;
    f.opcode = 1;
    f.length = 7;
    const uint8_t data[7] = {0x00, 0x00, 0x01, 0x00, 0x42, 0x00, 0x04};
    std::memcpy(f.data, data, sizeof data);
    uint8_t out[32];
    const size_t n = sim::rflex::encode_frame(f, out, sizeof out);
    const Bytes expected = hex("1B 02 05 07 01 07 00 00 01 00 42 00 04 43 1B 03");
    LONGS_EQUAL(expected.size(), n);
    MEMCMP_EQUAL(expected.data(), out, n);
}

TEST(DeviceCodec, StuffsADataEscWithANul) {
    sim::rflex::Frame f{};
    f.port = 2;
    f.opcode = 33;
    f.length = 2;
    f.data[0] = 0x1B;
    f.data[1] = 0x05;
    // XOR: 02^00^21^02 = 21, ^1B = 3A, ^05 = 3F.
    uint8_t out[32];
    const size_t n = sim::rflex::encode_frame(f, out, sizeof out);
    const Bytes expected = hex("1B 02 02 00 21 02 1B 00 05 3F 1B 03");
    LONGS_EQUAL(expected.size(), n);
    MEMCMP_EQUAL(expected.data(), out, n);
}

TEST(DeviceCodec, StuffsALengthOf0x1BAsTheIrGhostByteShows) {
    // Fact sheet 2.1 (2): an IR report with LEN 27 = 0x1B carries a 0x00 after it.
    sim::rflex::Frame f{};
    f.port = 6;
    f.opcode = 1;
    f.length = 0x1B;
    uint8_t out[64];
    const size_t n = sim::rflex::encode_frame(f, out, sizeof out);
    LONGS_EQUAL(27 + 9 + 1, n);
    LONGS_EQUAL(0x1B, out[5]);
    LONGS_EQUAL(0x00, out[6]);
}

TEST(DeviceCodec, StuffsAChecksumOf0x1B) {
    sim::rflex::Frame f{};
    f.port = 0x1A;  // XOR 1A ^ 00 ^ 01 ^ 00 = 1B
    f.opcode = 1;
    uint8_t out[16];
    const size_t n = sim::rflex::encode_frame(f, out, sizeof out);
    const Bytes expected = hex("1B 02 1A 00 01 00 1B 00 1B 03");
    LONGS_EQUAL(expected.size(), n);
    MEMCMP_EQUAL(expected.data(), out, n);
}

TEST(DeviceCodec, RefusesABufferTooSmallForTheFrame) {
    sim::rflex::Frame f{};
    f.port = 1;
    f.opcode = 1;
    uint8_t out[8];
    LONGS_EQUAL(0, sim::rflex::encode_frame(f, out, sizeof out));  // 9 bytes needed
}

TEST(DeviceCodec, RoundTripsEveryByteValueThroughStuffing) {
    sim::rflex::Frame f{};
    f.port = 2;
    f.opcode = 33;
    f.length = 255;
    for (int i = 0; i < 255; ++i) f.data[i] = static_cast<uint8_t>(i + 1);  // 1..255: ESC, STX, ETX, SOH among them
    uint8_t out[sim::rflex::kMaxWireFrame_bytes];
    const size_t n = sim::rflex::encode_frame(f, out, sizeof out);
    FrameDecoder d;
    const std::vector<DecodeResult> r = feed(d, Bytes(out, out + n));
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::frame);
    MEMCMP_EQUAL(f.data, d.frame().data, 255);
}

TEST(DeviceCodec, AcceptsAHostEscNulAsADataEsc) {
    // Velocity 0x00001B00 stuffed by a careful host: 1B 00 in the data.
    // XOR: 02^00^07^0E = 0B, ^01 = 0A, ^1B = 11, ^01 = 10.
    FrameDecoder d;
    const std::vector<DecodeResult> r =
        feed(d, hex("1B 02 02 00 07 0E 01 00 00 1B 00 00 00 00 00 00 00 00 00 00 01 10 1B 03"));
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::frame);
    LONGS_EQUAL(0x1B00, sim::rflex::get_u32(d.frame().data + 1));
}

TEST(DeviceCodec, RejectsAFrameWithARawEscInItsDataLikeTheRealController) {
    // The same velocity sent unstuffed: 1B 00 reads as one data byte, so the
    // frame is a byte short of its LEN (fact sheet 2.1 (3): the bug behind
    // the drivers' 0x1B workaround).
    FrameDecoder d;
    const std::vector<DecodeResult> r =
        feed(d, hex("1B 02 02 00 07 0E 01 00 00 1B 00 00 00 00 00 00 00 00 00 01 10 1B 03"));
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::bad_length);
}

TEST(DeviceCodec, ReportsABadChecksum) {
    FrameDecoder d;
    const std::vector<DecodeResult> r = feed(d, hex("1B 02 02 00 0B 00 08 1B 03"));
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::bad_checksum);
}

TEST(DeviceCodec, ReportsALengthThatDisagreesWithTheBytes) {
    FrameDecoder d;
    const std::vector<DecodeResult> r = feed(d, hex("1B 02 02 00 0B 01 0A 1B 03"));  // LEN 1, no data
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::bad_length);
}

TEST(DeviceCodec, SkipsGarbageAndRepeatedEscsBeforeAFrame) {
    FrameDecoder d;
    const std::vector<DecodeResult> r = feed(d, hex("00 FF 03 1B 1B 1B 02 01 00 01 00 00 1B 03"));
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::frame);
    LONGS_EQUAL(1, d.frame().port);
    CHECK(d.garbage_bytes() >= 3);
}

TEST(DeviceCodec, ResynchronisesOnAFrameThatStartsInsideAnother) {
    FrameDecoder d;
    const std::vector<DecodeResult> r = feed(d, hex("1B 02 02 00 07 0E 00 00 1B 02 01 00 01 00 00 1B 03"));
    LONGS_EQUAL(2, r.size());
    CHECK(r[0] == DecodeResult::bad_framing);
    CHECK(r[1] == DecodeResult::frame);
    LONGS_EQUAL(1, d.frame().port);
}

TEST(DeviceCodec, DropsEscSohInsideAFrame) {
    FrameDecoder d;
    const std::vector<DecodeResult> r = feed(d, hex("1B 02 01 00 1B 01 01 00 00 1B 03"));
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::frame);
}

TEST(DeviceCodec, RejectsEscFollowedByAnUnexpectedByte) {
    FrameDecoder d;
    const std::vector<DecodeResult> r = feed(d, hex("1B 02 01 00 1B 07 01 00 00 1B 03"));
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::bad_framing);
}

TEST(DeviceCodec, GivesUpOnABodyLongerThanAnyFrame) {
    FrameDecoder d;
    Bytes b = {0x1B, 0x02};
    b.insert(b.end(), 300, 0x11);
    const std::vector<DecodeResult> r = feed(d, b);
    LONGS_EQUAL(1, r.size());
    CHECK(r[0] == DecodeResult::bad_framing);
}
