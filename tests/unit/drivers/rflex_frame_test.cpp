// rFLEX framing: the encoder and the streaming decoder (fact sheet sections
// 2 and 2.1), checked against the worked examples' wire bytes (section 6).
#include <CppUTest/TestHarness.h>

#include <cstdlib>
#include <vector>

#include "rflex/frame.hpp"
#include "unit/drivers/rflex_test_bytes.hpp"

using rflex_test::Bytes;
using rflex_test::hex;
using rflex_test::to_hex;
using rflex_test::operator+;

namespace {

struct Fed {
    std::vector<drv::rflex::Frame> frames;
    std::vector<uint32_t> garbage_before;  // garbage bytes taken just before each frame
};

Fed feed_all(drv::rflex::FrameDecoder& decoder, const Bytes& bytes) {
    Fed fed;
    for (uint8_t b : bytes) {
        if (decoder.feed(b) == drv::rflex::FrameDecoder::Event::frame) {
            fed.garbage_before.push_back(decoder.take_garbage_bytes());
            fed.frames.push_back(decoder.frame());
        }
    }
    return fed;
}

const Bytes kDefaults = hex("1B 02 02 00 0A 00 08 1B 03");          // MOT_SET_DEFAULTS, section 6
const Bytes kBrakeOn = hex("1B 02 02 00 0B 00 09 1B 03");           // section 6 (b)
const Bytes kOdometryOn = hex("1B 02 02 00 22 08 00 01 86 A0 00 00 00 03 0C 1B 03");

}  // namespace

TEST_GROUP(RflexFrame) {
    drv::rflex::FrameDecoder decoder;
};

TEST(RflexFrame, EncodesTheBrakeOnFrameOfTheWorkedExample) {
    uint8_t out[drv::rflex::kMaxFrame_bytes];
    const size_t n = drv::rflex::encode_frame(2, 0, 0x0B, nullptr, 0, out, sizeof out);
    STRCMP_EQUAL(to_hex(kBrakeOn).c_str(), to_hex(Bytes(out, out + n)).c_str());
}

TEST(RflexFrame, EncodesDataAndTheXorOfPortThroughData) {
    const uint8_t data[] = {0x00, 0x01, 0x86, 0xA0, 0x00, 0x00, 0x00, 0x03};
    uint8_t out[32];
    const size_t n = drv::rflex::encode_frame(2, 0, 0x22, data, sizeof data, out, sizeof out);
    STRCMP_EQUAL(to_hex(kOdometryOn).c_str(), to_hex(Bytes(out, out + n)).c_str());
}

TEST(RflexFrame, EncodeRefusesABufferTooSmallForTheFrame) {
    uint8_t out[8];
    LONGS_EQUAL(0, drv::rflex::encode_frame(2, 0, 0x0B, nullptr, 0, out, sizeof out));
}

TEST(RflexFrame, ReadsAndWritesBigEndianFields) {
    uint8_t b[4];
    drv::rflex::put_u32(b, 0x000186A0u);
    STRCMP_EQUAL("00 01 86 A0", to_hex(Bytes(b, b + 4)).c_str());
    LONGS_EQUAL(100000, drv::rflex::get_u32(b));
    const uint8_t minus_two[] = {0xFF, 0xFF, 0xFF, 0xFE};
    LONGS_EQUAL(-2, drv::rflex::get_s32(minus_two));
    drv::rflex::put_u16(b, 0x1234);
    LONGS_EQUAL(0x1234, drv::rflex::get_u16(b));
}

TEST(RflexFrame, DecodesAFrameWithoutData) {
    const Fed fed = feed_all(decoder, kDefaults);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(2, fed.frames[0].port);
    LONGS_EQUAL(0, fed.frames[0].id);
    LONGS_EQUAL(10, fed.frames[0].opcode);
    LONGS_EQUAL(0, fed.frames[0].length);
    CHECK_TRUE(fed.frames[0].checksum_ok);
    LONGS_EQUAL(1, decoder.counters().frames_ok);
}

TEST(RflexFrame, DecodesTheDataOfAFrame) {
    const Fed fed = feed_all(decoder, kOdometryOn);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(8, fed.frames[0].length);
    LONGS_EQUAL(100000, drv::rflex::get_u32(fed.frames[0].data));
    LONGS_EQUAL(3, drv::rflex::get_u32(fed.frames[0].data + 4));
}

TEST(RflexFrame, ReportsABadChecksumAndCountsIt) {
    Bytes bad = kBrakeOn;
    bad[6] = 0x0A;
    const Fed fed = feed_all(decoder, bad);
    LONGS_EQUAL(1, fed.frames.size());
    CHECK_FALSE(fed.frames[0].checksum_ok);
    LONGS_EQUAL(1, decoder.counters().checksum_errors);
    LONGS_EQUAL(0, decoder.counters().frames_ok);
}

TEST(RflexFrame, UnstuffsEscNulIntoADataByte) {
    // LEN 1, data 1B sent as 1B 00; checksum 06^00^01^01^1B = 1D.
    const Fed fed = feed_all(decoder, hex("1B 02 06 00 01 01 1B 00 1D 1B 03"));
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(1, fed.frames[0].length);
    LONGS_EQUAL(0x1B, fed.frames[0].data[0]);
    CHECK_TRUE(fed.frames[0].checksum_ok);
}

TEST(RflexFrame, UnstuffsALengthByteOf0x1BAsInTheTwoBankIrReport) {
    // Fact sheet 2.1 (2): an IR report with LEN 27 = 0x1B arrives as 1B 00.
    Bytes wire = hex("1B 02 06 00 01 1B 00");
    uint8_t x = 0x06 ^ 0x00 ^ 0x01 ^ 0x1B;
    for (int i = 0; i < 27; ++i) {
        wire.push_back(uint8_t(i + 0x20));
        x ^= uint8_t(i + 0x20);
    }
    wire.push_back(x);
    wire = wire + hex("1B 03");
    const Fed fed = feed_all(decoder, wire);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(27, fed.frames[0].length);
    LONGS_EQUAL(0x20 + 26, fed.frames[0].data[26]);
    CHECK_TRUE(fed.frames[0].checksum_ok);
}

TEST(RflexFrame, DropsEscSohInsideAFrame) {
    const Fed fed = feed_all(decoder, hex("1B 02 02 00 1B 01 0B 00 09 1B 03"));
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(0x0B, fed.frames[0].opcode);
    CHECK_TRUE(fed.frames[0].checksum_ok);
}

TEST(RflexFrame, CountsGarbageBeforeAFrameAndStillDecodesIt) {
    const Fed fed = feed_all(decoder, hex("00 FF 03 1B 05") + kDefaults);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(5, fed.garbage_before[0]);
    LONGS_EQUAL(5, decoder.counters().garbage_bytes);
}

TEST(RflexFrame, SynchronisesOnEscEscStx) {
    const Fed fed = feed_all(decoder, hex("1B") + kDefaults);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(1, decoder.counters().garbage_bytes);
}

TEST(RflexFrame, ResynchronisesOnAnEscStxInsideABrokenFrame) {
    // An odometry frame cut after 4 data bytes, then a whole frame.
    const Bytes cut(kOdometryOn.begin(), kOdometryOn.begin() + 10);
    const Fed fed = feed_all(decoder, cut + kBrakeOn);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(0x0B, fed.frames[0].opcode);
    CHECK_TRUE(fed.frames[0].checksum_ok);
    LONGS_EQUAL(1, decoder.counters().truncated_frames);
    LONGS_EQUAL(10, fed.garbage_before[0]);
}

TEST(RflexFrame, CountsAFrameEndedEarlyByEscEtxAsTruncatedAndDecodesTheNext) {
    const Fed fed = feed_all(decoder, hex("1B 02 02 00 22 08 00 01 1B 03") + kDefaults);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(10, fed.frames[0].opcode);
    LONGS_EQUAL(1, decoder.counters().truncated_frames);
    LONGS_EQUAL(10, decoder.counters().garbage_bytes);
}

TEST(RflexFrame, CountsAFrameLongerThanItsLenAsOversizedAndDecodesTheNext) {
    // LEN 0 but a data byte before the checksum: no ESC ETX where it must be.
    const Fed fed = feed_all(decoder, hex("1B 02 02 00 0B 00 55 09 1B 03") + kDefaults);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(10, fed.frames[0].opcode);
    LONGS_EQUAL(1, decoder.counters().oversized_frames);
    LONGS_EQUAL(10, decoder.counters().garbage_bytes);
}

TEST(RflexFrame, DropsAFrameWithAnUnknownEscapeAndReexaminesTheByte) {
    // ESC ESC inside a frame: the frame is dropped, the second ESC starts the next.
    const Bytes broken = hex("1B 02 02 00 22 08 00 1B");
    const Fed fed = feed_all(decoder, broken + kDefaults);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(10, fed.frames[0].opcode);
    LONGS_EQUAL(1, decoder.counters().truncated_frames);
    LONGS_EQUAL(8, decoder.counters().garbage_bytes);
}

TEST(RflexFrame, FinishTurnsAFrameInProgressIntoGarbage) {
    (void)feed_all(decoder, hex("1B 02 02 00 22"));
    decoder.finish();
    LONGS_EQUAL(5, decoder.take_garbage_bytes());
    LONGS_EQUAL(1, decoder.counters().truncated_frames);
}

TEST(RflexFrame, DecodesAFrameOfTheMaximumLength) {
    Bytes wire = hex("1B 02 04 00 02 FF");
    uint8_t x = 0x04 ^ 0x02 ^ 0xFF;
    for (int i = 0; i < 255; ++i) {
        const uint8_t v = uint8_t(i == 0x1B ? 0x1C : i);
        wire.push_back(v);
        x ^= v;
    }
    wire.push_back(x);
    wire = wire + hex("1B 03");
    const Fed fed = feed_all(decoder, wire);
    LONGS_EQUAL(1, fed.frames.size());
    LONGS_EQUAL(255, fed.frames[0].length);
    LONGS_EQUAL(254, fed.frames[0].data[254]);
    CHECK_TRUE(fed.frames[0].checksum_ok);
}

TEST(RflexFrame, SurvivesRandomBytesAndDecodesTheFrameAfterThem) {
    std::srand(12345);
    Bytes noise;
    for (int i = 0; i < 20000; ++i) {
        noise.push_back(uint8_t(std::rand() & 0xFF));
    }
    // Random bytes may leave a frame open; a frame's own ESC STX restarts it.
    const Fed fed = feed_all(decoder, noise + kDefaults);
    CHECK(!fed.frames.empty());
    const drv::rflex::Frame& last = fed.frames.back();
    LONGS_EQUAL(10, last.opcode);
    CHECK_TRUE(last.checksum_ok);
}
