// The PNM codec: every format, every error (with where it was found), round
// trips, truncated and oversized files, decoding in place.
#include <CppUTest/TestHarness.h>

#include <cstring>
#include <string>
#include <vector>

#include "hal/pnm.hpp"

using hal::pnm::Error;
using hal::pnm::Format;
using hal::pnm::Header;
using hal::pnm::Result;

namespace {

std::vector<uint8_t> bytes_of(const std::string& text) { return std::vector<uint8_t>(text.begin(), text.end()); }

Result rgb(const std::string& file, std::vector<uint8_t>* out, Header* header, size_t capacity = 4096) {
    out->assign(capacity, 0xEE);
    const std::vector<uint8_t> data = bytes_of(file);
    return hal::pnm::decode_rgb(data.data(), data.size(), header, out->data(), out->size());
}

Result gray(const std::string& file, std::vector<uint8_t>* out, Header* header, size_t capacity = 4096) {
    out->assign(capacity, 0xEE);
    const std::vector<uint8_t> data = bytes_of(file);
    return hal::pnm::decode_gray(data.data(), data.size(), header, out->data(), out->size());
}

bool contains(const char* text, const char* part) { return std::strstr(text, part) != nullptr; }

// The message of a failing rgb decode of `file`.
Result rgb_error(const std::string& file) {
    std::vector<uint8_t> out;
    Header header{};
    return rgb(file, &out, &header);
}

}  // namespace

TEST_GROUP(PnmDecode) {};

TEST(PnmDecode, P6BinaryPixmap) {
    std::string file = "P6\n2 1\n255\n";
    file += std::string("\x01\x02\x03\xFF\x80\x00", 6);
    std::vector<uint8_t> out;
    Header header{};
    const Result r = rgb(file, &out, &header);
    CHECK_TRUE(r.ok());
    STRCMP_EQUAL("ok", r.message);
    CHECK_TRUE(header.format == Format::p6_pixmap_raw);
    LONGS_EQUAL(2, header.width);
    LONGS_EQUAL(1, header.height);
    LONGS_EQUAL(255, header.maxval);
    LONGS_EQUAL(11, header.raster_offset);
    const uint8_t expected[] = {1, 2, 3, 255, 128, 0};
    MEMCMP_EQUAL(expected, out.data(), 6);
    LONGS_EQUAL(0xEE, out[6]);  // nothing beyond the image is touched
}

TEST(PnmDecode, P3PlainPixmapWithCommentsAnywhereInTheHeader) {
    const std::string file = "P3 # grabbed by the framegrabber\n# a comment line\n2 # width\n2\n255\n"
                             "255 0 0   0 255 0\n0 0 255\t10 20 30\n";
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(rgb(file, &out, &header).ok());
    CHECK_TRUE(header.format == Format::p3_pixmap_plain);
    const uint8_t expected[] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30};
    MEMCMP_EQUAL(expected, out.data(), sizeof expected);
}

TEST(PnmDecode, P3SamplesMayRunToTheEndOfTheFile) {
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(rgb("P3\n1 1\n255\n1 2 3", &out, &header).ok());
    const uint8_t expected[] = {1, 2, 3};
    MEMCMP_EQUAL(expected, out.data(), 3);
}

TEST(PnmDecode, P5AndP2GraymapsReplicateToRgbAndKeepLevelsAsGray) {
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(rgb(std::string("P5\n3 1\n255\n\x00\x7F\xFF", 14), &out, &header).ok());
    const uint8_t expected_rgb[] = {0, 0, 0, 127, 127, 127, 255, 255, 255};
    MEMCMP_EQUAL(expected_rgb, out.data(), 9);
    CHECK_TRUE(gray("P2\n3 1\n255\n0 127 255\n", &out, &header).ok());
    CHECK_TRUE(header.format == Format::p2_graymap_plain);
    const uint8_t expected_gray[] = {0, 127, 255};
    MEMCMP_EQUAL(expected_gray, out.data(), 3);
}

TEST(PnmDecode, P1PlainBitmapIsAMaskWithBlackAsOneAndDigitsNeedNoSpaces) {
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(gray("P1\n# mask\n4 2\n1001\n0 1 1 0\n", &out, &header).ok());
    CHECK_TRUE(header.format == Format::p1_bitmap_plain);
    LONGS_EQUAL(1, header.maxval);
    const uint8_t expected[] = {1, 0, 0, 1, 0, 1, 1, 0};
    MEMCMP_EQUAL(expected, out.data(), 8);
    CHECK_TRUE(rgb("P1\n2 1\n10\n", &out, &header).ok());
    const uint8_t expected_rgb[] = {0, 0, 0, 255, 255, 255};  // black, white
    MEMCMP_EQUAL(expected_rgb, out.data(), 6);
}

TEST(PnmDecode, P4RawBitmapRowsArePaddedToWholeBytes) {
    // 10 pixels wide: two bytes per row, MSB first; the last 6 bits are padding.
    std::string file = "P4\n10 2\n";
    file += std::string("\xA0\xC0\xFF\x3F", 4);
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(gray(file, &out, &header).ok());
    const uint8_t expected[] = {1, 0, 1, 0, 0, 0, 0, 0, 1, 1,
                                1, 1, 1, 1, 1, 1, 1, 1, 0, 0};
    MEMCMP_EQUAL(expected, out.data(), 20);
}

TEST(PnmDecode, MaxvalBelow255IsScaledWithRounding) {
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(gray("P2\n4 1\n15\n0 1 8 15\n", &out, &header).ok());
    LONGS_EQUAL(15, header.maxval);
    const uint8_t expected[] = {0, 17, 136, 255};
    MEMCMP_EQUAL(expected, out.data(), 4);
    CHECK_TRUE(gray("P2\n2 1\n1\n0 1\n", &out, &header).ok());
    LONGS_EQUAL(255, out[1]);
}

TEST(PnmDecode, SixteenBitSamplesAreBigEndianAndScaled) {
    std::string file = "P6\n1 1\n65535\n";
    file += std::string("\xFF\xFF\x00\x00\x80\x00", 6);
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(rgb(file, &out, &header).ok());
    LONGS_EQUAL(255, out[0]);
    LONGS_EQUAL(0, out[1]);
    LONGS_EQUAL(128, out[2]);  // 32768 of 65535
    std::string grey16 = "P5\n2 1\n1000\n";
    grey16 += std::string("\x03\xE8\x01\xF4", 4);  // 1000, 500
    CHECK_TRUE(gray(grey16, &out, &header).ok());
    LONGS_EQUAL(255, out[0]);
    LONGS_EQUAL(128, out[1]);
}

TEST(PnmDecode, PpmToGrayIsBt601Luma) {
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(gray("P3\n3 1\n255\n255 0 0 0 255 0 255 255 255\n", &out, &header).ok());
    LONGS_EQUAL(77, out[0]);
    LONGS_EQUAL(149, out[1]);
    LONGS_EQUAL(255, out[2]);
}

TEST(PnmDecode, TrailingBytesAfterTheRasterAreIgnored) {
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(rgb(std::string("P6\n1 1\n255\n\x01\x02\x03P6\n1 1\n255\n...", 24), &out, &header).ok());
    const uint8_t expected[] = {1, 2, 3};
    MEMCMP_EQUAL(expected, out.data(), 3);
}

TEST(PnmDecode, DecodesP6AndP3InPlace) {
    std::string file6 = "P6\n2 2\n255\n";
    for (int i = 0; i < 12; ++i) file6.push_back(static_cast<char>(i * 20));
    std::vector<uint8_t> buffer = bytes_of(file6);
    Header header{};
    CHECK_TRUE(hal::pnm::decode_rgb(buffer.data(), buffer.size(), &header, buffer.data(), buffer.size()).ok());
    for (int i = 0; i < 12; ++i) LONGS_EQUAL(i * 20, buffer[static_cast<size_t>(i)]);

    buffer = bytes_of("P3\n2 1\n255\n9 8 7 200 100 0\n");
    CHECK_TRUE(hal::pnm::decode_rgb(buffer.data(), buffer.size(), &header, buffer.data(), buffer.size()).ok());
    const uint8_t expected[] = {9, 8, 7, 200, 100, 0};
    MEMCMP_EQUAL(expected, buffer.data(), 6);

    buffer = bytes_of("P2\n3 1\n255\n1 2 3\n");
    CHECK_TRUE(hal::pnm::decode_gray(buffer.data(), buffer.size(), &header, buffer.data(), buffer.size()).ok());
    const uint8_t expected_gray[] = {1, 2, 3};
    MEMCMP_EQUAL(expected_gray, buffer.data(), 3);
}

TEST(PnmDecode, TheThesisFrameSize) {
    std::string file = "P6\n160 120\n255\n";
    file += std::string(160 * 120 * 3, '\x42');
    std::vector<uint8_t> out;
    Header header{};
    CHECK_TRUE(rgb(file, &out, &header, 160 * 120 * 3).ok());
    LONGS_EQUAL(0x42, out[160 * 120 * 3 - 1]);
}

TEST_GROUP(PnmErrors) {};

TEST(PnmErrors, BadMagic) {
    Result r = rgb_error("");
    CHECK_TRUE(r.error == Error::bad_magic);
    r = rgb_error("P7\n1 1\n255\n");
    CHECK_TRUE(r.error == Error::bad_magic);
    CHECK_TRUE(contains(r.message, "bad magic"));
    CHECK_TRUE(contains(r.message, "'P7'"));
    CHECK_TRUE(rgb_error("Q6\n1 1\n255\n").error == Error::bad_magic);
    CHECK_TRUE(rgb_error("\xFF\xD8\xFF\xE0").error == Error::bad_magic);  // a JPEG
    r = rgb_error("P61 1 255\n...");
    CHECK_TRUE(r.error == Error::bad_magic);
    LONGS_EQUAL(2, r.offset);
    CHECK_TRUE(contains(r.message, "followed by whitespace"));
}

TEST(PnmErrors, WidthMissingSaysWhereAndWhat) {
    Result r = rgb_error("P6\n");
    CHECK_TRUE(r.error == Error::width_missing);
    CHECK_TRUE(contains(r.message, "width missing"));
    CHECK_TRUE(contains(r.message, "ends at byte 3"));
    r = rgb_error("P6\n# comment\nx 1\n255\n");
    CHECK_TRUE(r.error == Error::width_missing);
    LONGS_EQUAL(13, r.offset);
    LONGS_EQUAL(3, r.line);
    STRCMP_EQUAL("width missing: expected a decimal number at byte 13 (line 3), found 'x'", r.message);
    r = rgb_error("P6 -5 1 255\n");
    CHECK_TRUE(r.error == Error::width_missing);
}

TEST(PnmErrors, HeightAndMaxvalMissing) {
    Result r = rgb_error("P6 4\n");
    CHECK_TRUE(r.error == Error::height_missing);
    CHECK_TRUE(contains(r.message, "height missing"));
    r = rgb_error("P5 4 4 \n# no maxval\n");
    CHECK_TRUE(r.error == Error::maxval_missing);
    CHECK_TRUE(contains(r.message, "maxval missing"));
    CHECK_TRUE(rgb_error("P3 4 4 abc").error == Error::maxval_missing);
}

TEST(PnmErrors, ZeroSizeAndTooLarge) {
    CHECK_TRUE(rgb_error("P6 0 4 255\n").error == Error::zero_size);
    CHECK_TRUE(rgb_error("P6 4 0 255\n").error == Error::zero_size);
    Result r = rgb_error("P6 16385 1 255\n");
    CHECK_TRUE(r.error == Error::number_too_large);
    CHECK_TRUE(contains(r.message, "16385x1"));
    CHECK_TRUE(rgb_error("P6 99999999999999999999999 1 255\n").error == Error::number_too_large);
}

TEST(PnmErrors, BadMaxval) {
    Result r = rgb_error("P6 1 1 0\n...");
    CHECK_TRUE(r.error == Error::bad_maxval);
    CHECK_TRUE(contains(r.message, "bad maxval 0"));
    r = rgb_error("P6 1 1 65536\n......");
    CHECK_TRUE(r.error == Error::bad_maxval);
    CHECK_TRUE(contains(r.message, "65536"));
}

TEST(PnmErrors, TheHeaderMustEndInOneWhitespaceByte) {
    Result r = rgb_error("P6 1 1 255#comment\n...");
    CHECK_TRUE(r.error == Error::no_separator);
    LONGS_EQUAL(10, r.offset);
    r = rgb_error("P6 1 1 255");
    CHECK_TRUE(r.error == Error::truncated);
    CHECK_TRUE(contains(r.message, "ends after the header"));
    r = rgb_error("P4 8 1");
    CHECK_TRUE(r.error == Error::truncated);
}

TEST(PnmErrors, TruncatedBinaryPixelDataNamesExpectedAndGotBytes) {
    std::string file = "P6\n160 120\n255\n";
    file += std::string(57599, '\x10');
    Result r = rgb_error(file);  // the 4096-byte buffer is checked first
    CHECK_TRUE(r.error == Error::buffer_too_small);
    std::vector<uint8_t> out;
    Header header{};
    r = rgb(file, &out, &header, 57600);
    CHECK_TRUE(r.error == Error::truncated);
    STRCMP_EQUAL("truncated pixel data: expected 57600 bytes, got 57599", r.message);
    r = gray(std::string("P5 4 1 65535\n\x00\x01\x00\x02\x00\x03\x00", 20), &out, &header);
    CHECK_TRUE(r.error == Error::truncated);
    STRCMP_EQUAL("truncated pixel data: expected 8 bytes, got 7", r.message);
    r = gray(std::string("P4 9 2\n\x00\x00\x00", 10), &out, &header);
    CHECK_TRUE(r.error == Error::truncated);
    STRCMP_EQUAL("truncated pixel data: expected 4 bytes, got 3", r.message);
}

TEST(PnmErrors, TruncatedTextPixelDataCountsSamples) {
    Result r = rgb_error("P3\n2 1\n255\n1 2 3\n4 5\n");
    CHECK_TRUE(r.error == Error::truncated);
    STRCMP_EQUAL("truncated pixel data: expected 6 samples, got 5 (line 6)", r.message);
    r = rgb_error("P1\n3 1\n01");
    CHECK_TRUE(r.error == Error::truncated);
}

TEST(PnmErrors, BadTextSamples) {
    Result r = rgb_error("P3\n1 1\n255\n1 x 3\n");
    CHECK_TRUE(r.error == Error::bad_sample);
    LONGS_EQUAL(13, r.offset);
    LONGS_EQUAL(4, r.line);
    STRCMP_EQUAL("bad sample at byte 13 (line 4): expected a decimal number, found 'x'", r.message);
    r = rgb_error("P3\n1 1\n255\n1 2x 3\n");
    CHECK_TRUE(r.error == Error::bad_sample);
    CHECK_TRUE(contains(r.message, "'x' after a number"));
    r = rgb_error("P1\n2 1\n12\n");
    CHECK_TRUE(r.error == Error::bad_sample);
    CHECK_TRUE(contains(r.message, "expected 0 or 1, found '2'"));
}

TEST(PnmErrors, SamplesAboveMaxval) {
    Result r = rgb_error("P3\n1 1\n100\n1 101 3\n");
    CHECK_TRUE(r.error == Error::sample_above_maxval);
    STRCMP_EQUAL("sample 101 above maxval 100 at byte 13", r.message);
    r = rgb_error(std::string("P5\n1 1\n200\n\xC9", 12));
    CHECK_TRUE(r.error == Error::sample_above_maxval);
    CHECK_TRUE(rgb_error("P2\n1 1\n255\n99999999999\n").error == Error::sample_above_maxval);
}

TEST(PnmErrors, OversizedImagesDoNotFitTheCallersBuffer) {
    std::string file = "P6\n640 480\n255\n";
    file += std::string(640 * 480 * 3, '\x01');
    std::vector<uint8_t> out;
    Header header{};
    Result r = rgb(file, &out, &header, 160 * 120 * 3);
    CHECK_TRUE(r.error == Error::buffer_too_small);
    STRCMP_EQUAL("image 640x480 needs 921600 bytes, the buffer holds 57600", r.message);
    LONGS_EQUAL(0xEE, out[0]);  // nothing written
    LONGS_EQUAL(640, header.width);  // but the header is reported
    r = gray("P5 2 2 255\n....", &out, &header, 3);
    CHECK_TRUE(r.error == Error::buffer_too_small);
}

TEST(PnmErrors, ErrorNamesAreDistinct) {
    STRCMP_EQUAL("truncated", hal::pnm::error_name(Error::truncated));
    STRCMP_EQUAL("bad_magic", hal::pnm::error_name(Error::bad_magic));
    STRCMP_EQUAL("none", hal::pnm::error_name(Error::none));
}

TEST_GROUP(PnmEncode) {
    // A 7x3 test image with varied values (odd width: P4 padding, text wrap).
    static constexpr uint32_t kWidth = 7;
    static constexpr uint32_t kHeight = 3;
    std::vector<uint8_t> image(uint32_t channels_per_pixel, size_t stride, bool mask) {
        std::vector<uint8_t> pixels(stride * kHeight, 0xAB);  // padding bytes 0xAB
        for (uint32_t row = 0; row < kHeight; ++row) {
            for (uint32_t i = 0; i < kWidth * channels_per_pixel; ++i) {
                const uint8_t value = static_cast<uint8_t>((row * 37 + i * 53) % 256);
                pixels[row * stride + i] = mask ? static_cast<uint8_t>(value & 1) : value;
            }
        }
        return pixels;
    }
    void round_trip(Format format) {
        const uint32_t ch = hal::pnm::channels(format);
        const bool mask = format == Format::p1_bitmap_plain || format == Format::p4_bitmap_raw;
        const size_t stride = kWidth * ch + 5;  // padded rows
        const std::vector<uint8_t> pixels = image(ch, stride, mask);
        std::vector<uint8_t> file(hal::pnm::encoded_size_max(format, kWidth, kHeight));
        size_t bytes = 0;
        const Result written = hal::pnm::encode(format, kWidth, kHeight, pixels.data(), stride, file.data(),
                                                file.size(), &bytes);
        CHECK_TRUE(written.ok());
        CHECK_TRUE(bytes > 0 && bytes <= file.size());
        std::vector<uint8_t> decoded(kWidth * kHeight * ch);
        Header header{};
        const Result read = ch == 3 ? hal::pnm::decode_rgb(file.data(), bytes, &header, decoded.data(), decoded.size())
                                    : hal::pnm::decode_gray(file.data(), bytes, &header, decoded.data(), decoded.size());
        CHECK_TRUE(read.ok());
        CHECK_TRUE(header.format == format);
        LONGS_EQUAL(kWidth, header.width);
        LONGS_EQUAL(kHeight, header.height);
        for (uint32_t row = 0; row < kHeight; ++row) {
            MEMCMP_EQUAL(&pixels[row * stride], &decoded[row * kWidth * ch], kWidth * ch);
        }
        if (!hal::pnm::is_raw(format)) {
            // Text lines stay within 70 characters.
            size_t line = 0;
            for (size_t i = 0; i < bytes; ++i) {
                line = file[i] == '\n' ? 0 : line + 1;
                CHECK_TRUE(line <= 70);
            }
        }
    }
};

TEST(PnmEncode, RoundTripsEveryFormat) {
    round_trip(Format::p1_bitmap_plain);
    round_trip(Format::p2_graymap_plain);
    round_trip(Format::p3_pixmap_plain);
    round_trip(Format::p4_bitmap_raw);
    round_trip(Format::p5_graymap_raw);
    round_trip(Format::p6_pixmap_raw);
}

TEST(PnmEncode, P6IsExactlyHeaderAndRaster) {
    const uint8_t pixels[] = {1, 2, 3, 4, 5, 6};
    uint8_t out[64];
    size_t bytes = 0;
    CHECK_TRUE(hal::pnm::encode(Format::p6_pixmap_raw, 2, 1, pixels, 6, out, sizeof out, &bytes).ok());
    const std::string expected = std::string("P6\n2 1\n255\n") + std::string("\x01\x02\x03\x04\x05\x06", 6);
    LONGS_EQUAL(expected.size(), bytes);
    MEMCMP_EQUAL(expected.data(), out, bytes);
}

TEST(PnmEncode, P3WrapsLongRowsAndEndsEachRowWithANewline) {
    std::vector<uint8_t> pixels(30 * 3, 255);
    std::vector<uint8_t> out(hal::pnm::encoded_size_max(Format::p3_pixmap_plain, 30, 1));
    size_t bytes = 0;
    CHECK_TRUE(hal::pnm::encode(Format::p3_pixmap_plain, 30, 1, pixels.data(), 90, out.data(), out.size(), &bytes).ok());
    const std::string text(out.begin(), out.begin() + static_cast<long>(bytes));
    // 17 samples "255" fit a 70-character line (17 x 4 - 1 = 67).
    CHECK_TRUE(text.find("P3\n30 1\n255\n255 255") == 0);
    LONGS_EQUAL('\n', text.back());
}

TEST(PnmEncode, RefusesSmallBuffersZeroSizesAndShortStrides) {
    const uint8_t pixels[12] = {};
    uint8_t out[16];
    size_t bytes = 99;
    Result r = hal::pnm::encode(Format::p6_pixmap_raw, 2, 2, pixels, 6, out, sizeof out, &bytes);
    CHECK_TRUE(r.error == Error::buffer_too_small);
    LONGS_EQUAL(0, bytes);
    CHECK_TRUE(contains(r.message, "needs 23 bytes, the buffer holds 16"));
    CHECK_TRUE(hal::pnm::encode(Format::p6_pixmap_raw, 0, 2, pixels, 6, out, sizeof out, &bytes).error == Error::zero_size);
    CHECK_TRUE(hal::pnm::encode(Format::p6_pixmap_raw, 2, 2, pixels, 5, out, sizeof out, &bytes).error ==
               Error::buffer_too_small);
    CHECK_TRUE(hal::pnm::encode(Format::p5_graymap_raw, 20000, 1, pixels, 20000, out, sizeof out, &bytes).error ==
               Error::number_too_large);
    LONGS_EQUAL(0, hal::pnm::encoded_size_max(Format::p6_pixmap_raw, 0, 1));
}
