// The Netpbm codec (see hal/pnm.hpp for the rules it enforces). Every loop is
// bounded by the input size or by width x height, which the header checks
// keep below kMaxDimension squared.
#include "hal/pnm.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace hal {
namespace pnm {
namespace {

// The formats' text lines "should" stay at most 70 characters (pbm.html).
constexpr uint32_t kMaxTextLine_chars = 70;
// Longest header encode() writes: "P6\n16384 16384\n255\n" is 19 bytes.
constexpr size_t kMaxHeader_bytes = 32;
// A header number is read until it exceeds this, so a run of digits cannot
// overflow the accumulator (any larger value is refused anyway).
constexpr uint64_t kNumberSaturation = 0xFFFFFFFFull;

__attribute__((format(printf, 4, 5))) Result fail(Error error, size_t offset, uint32_t line,
                                                  const char* format, ...);

Result fail(Error error, size_t offset, uint32_t line, const char* format, ...) {
    Result result{};
    result.error = error;
    result.offset = offset;
    result.line = line;
    va_list args;
    va_start(args, format);
    (void)std::vsnprintf(result.message, sizeof result.message, format, args);
    va_end(args);
    return result;
}

Result success() {
    Result result{};
    result.error = Error::none;
    (void)std::snprintf(result.message, sizeof result.message, "ok");
    return result;
}

bool is_space(uint8_t byte) {
    return byte == ' ' || byte == '\t' || byte == '\n' || byte == '\r' || byte == '\v' || byte == '\f';
}

bool is_digit(uint8_t byte) { return byte >= '0' && byte <= '9'; }

// A byte for a message: printable as itself, anything else as '?'.
char shown(uint8_t byte) { return (byte >= 0x20 && byte < 0x7F) ? static_cast<char>(byte) : '?'; }

struct Cursor {
    const uint8_t* data;
    size_t size;
    size_t pos;
    uint32_t line;  // 1-based

    bool at_end() const { return pos >= size; }
    uint8_t peek() const { return data[pos]; }
    void advance() {
        if (data[pos] == '\n') {
            ++line;
        }
        ++pos;
    }
    // Whitespace and '#' comments (to the end of the line).
    void skip_space() {
        while (pos < size) {
            const uint8_t byte = data[pos];
            if (is_space(byte)) {
                advance();
            } else if (byte == '#') {
                while (pos < size && data[pos] != '\n' && data[pos] != '\r') {
                    ++pos;
                }
            } else {
                break;
            }
        }
    }
    // Decimal digits at the cursor; false if there is none. Saturates.
    bool read_digits(uint64_t* value_out) {
        if (pos >= size || !is_digit(data[pos])) {
            return false;
        }
        uint64_t value = 0;
        while (pos < size && is_digit(data[pos])) {
            if (value <= kNumberSaturation) {
                value = value * 10u + static_cast<uint64_t>(data[pos] - '0');
            }
            ++pos;
        }
        *value_out = value;
        return true;
    }
};

// Reads one header number; on failure *result_out says why.
bool read_header_number(Cursor& cursor, const char* what, Error missing, uint64_t* value_out,
                        Result* result_out) {
    cursor.skip_space();
    if (cursor.at_end()) {
        *result_out = fail(missing, cursor.pos, cursor.line,
                           "%s missing: the file ends at byte %zu (line %u)", what, cursor.pos,
                           cursor.line);
        return false;
    }
    const size_t start = cursor.pos;
    if (!cursor.read_digits(value_out)) {
        *result_out = fail(missing, start, cursor.line,
                           "%s missing: expected a decimal number at byte %zu (line %u), found '%c'",
                           what, start, cursor.line, shown(cursor.peek()));
        return false;
    }
    return true;
}

// Scales a sample of 0..maxval to 0..255, rounding to nearest.
uint8_t scale_to_8bit(uint32_t sample, uint32_t maxval) {
    if (maxval == 255u) {
        return static_cast<uint8_t>(sample);
    }
    return static_cast<uint8_t>((sample * 255u + maxval / 2u) / maxval);
}

// BT.601 luma with weights summing to 256: 0.299 R + 0.587 G + 0.114 B.
uint8_t luma(uint8_t r, uint8_t g, uint8_t b) {
    return static_cast<uint8_t>((77u * r + 150u * g + 29u * b + 128u) >> 8);
}

struct Pixel {
    uint8_t r;
    uint8_t g;
    uint8_t b;
    uint8_t level;  // PBM: mask (1 = black); PGM: grey; PPM: luma
};

// Reads the raster pixel by pixel, in order.
class RasterReader {
public:
    RasterReader(const uint8_t* data, size_t size, const Header& header)
        : header_(header),
          cursor_{data, size, header.raster_offset, 1},
          samples_total_(static_cast<size_t>(header.width) * header.height * channels(header.format)),
          bytes_per_sample_(header.maxval > 255u ? 2u : 1u) {}

    void set_line(uint32_t line) { cursor_.line = line; }

    // Checks up front that a raw raster is complete.
    bool check_raw_length(Result* result_out) const {
        size_t needed = 0;
        if (header_.format == Format::p4_bitmap_raw) {
            needed = static_cast<size_t>((header_.width + 7u) / 8u) * header_.height;
        } else if (is_raw(header_.format)) {
            needed = samples_total_ * bytes_per_sample_;
        } else {
            return true;
        }
        const size_t available = cursor_.size - cursor_.pos;
        if (available < needed) {
            *result_out = fail(Error::truncated, cursor_.size, 0,
                               "truncated pixel data: expected %zu bytes, got %zu", needed, available);
            return false;
        }
        return true;
    }

    bool next(Pixel* pixel_out, Result* result_out) {
        Pixel pixel{};
        switch (header_.format) {
            case Format::p1_bitmap_plain:
            case Format::p4_bitmap_raw: {
                uint32_t bit = 0;
                if (!next_bit(&bit, result_out)) {
                    return false;
                }
                const uint8_t level = bit != 0 ? 0u : 255u;
                pixel = Pixel{level, level, level, static_cast<uint8_t>(bit)};
                break;
            }
            case Format::p2_graymap_plain:
            case Format::p5_graymap_raw: {
                uint32_t sample = 0;
                if (!next_sample(&sample, result_out)) {
                    return false;
                }
                const uint8_t level = scale_to_8bit(sample, header_.maxval);
                pixel = Pixel{level, level, level, level};
                break;
            }
            case Format::p3_pixmap_plain:
            case Format::p6_pixmap_raw: {
                uint32_t r = 0;
                uint32_t g = 0;
                uint32_t b = 0;
                if (!next_sample(&r, result_out) || !next_sample(&g, result_out) ||
                    !next_sample(&b, result_out)) {
                    return false;
                }
                pixel.r = scale_to_8bit(r, header_.maxval);
                pixel.g = scale_to_8bit(g, header_.maxval);
                pixel.b = scale_to_8bit(b, header_.maxval);
                pixel.level = luma(pixel.r, pixel.g, pixel.b);
                break;
            }
        }
        *pixel_out = pixel;
        return true;
    }

private:
    bool truncated_text(Result* result_out) const {
        *result_out = fail(Error::truncated, cursor_.pos, cursor_.line,
                           "truncated pixel data: expected %zu samples, got %zu (line %u)",
                           samples_total_, samples_read_, cursor_.line);
        return false;
    }

    bool next_bit(uint32_t* bit_out, Result* result_out) {
        if (header_.format == Format::p4_bitmap_raw) {
            const size_t row_bytes = (header_.width + 7u) / 8u;
            const size_t row = samples_read_ / header_.width;
            const size_t col = samples_read_ % header_.width;
            const uint8_t byte = cursor_.data[header_.raster_offset + row * row_bytes + col / 8u];
            *bit_out = (static_cast<uint32_t>(byte) >> (7u - col % 8u)) & 1u;
            ++samples_read_;
            return true;
        }
        cursor_.skip_space();
        if (cursor_.at_end()) {
            return truncated_text(result_out);
        }
        const uint8_t byte = cursor_.peek();
        if (byte != '0' && byte != '1') {
            *result_out = fail(Error::bad_sample, cursor_.pos, cursor_.line,
                               "bad sample at byte %zu (line %u): expected 0 or 1, found '%c'",
                               cursor_.pos, cursor_.line, shown(byte));
            return false;
        }
        *bit_out = byte == '1' ? 1u : 0u;
        cursor_.advance();
        ++samples_read_;
        return true;
    }

    bool next_sample(uint32_t* sample_out, Result* result_out) {
        uint32_t sample = 0;
        size_t at = cursor_.pos;
        uint32_t line = 0;
        if (is_raw(header_.format)) {
            // check_raw_length guaranteed the bytes are there.
            if (bytes_per_sample_ == 2u) {
                sample = (static_cast<uint32_t>(cursor_.data[at]) << 8) | cursor_.data[at + 1];
            } else {
                sample = cursor_.data[at];
            }
            cursor_.pos += bytes_per_sample_;
        } else {
            cursor_.skip_space();
            if (cursor_.at_end()) {
                return truncated_text(result_out);
            }
            at = cursor_.pos;
            line = cursor_.line;
            uint64_t value = 0;
            if (!cursor_.read_digits(&value)) {
                *result_out = fail(Error::bad_sample, at, line,
                                   "bad sample at byte %zu (line %u): expected a decimal number, found '%c'",
                                   at, line, shown(cursor_.peek()));
                return false;
            }
            if (!cursor_.at_end() && !is_space(cursor_.peek()) && cursor_.peek() != '#') {
                *result_out = fail(Error::bad_sample, cursor_.pos, line,
                                   "bad sample at byte %zu (line %u): '%c' after a number",
                                   cursor_.pos, line, shown(cursor_.peek()));
                return false;
            }
            sample = value > kMaxMaxval ? kMaxMaxval + 1u : static_cast<uint32_t>(value);
        }
        if (sample > header_.maxval) {
            *result_out = fail(Error::sample_above_maxval, at, line,
                               "sample %u above maxval %u at byte %zu", sample, header_.maxval, at);
            return false;
        }
        ++samples_read_;
        *sample_out = sample;
        return true;
    }

    Header header_;
    Cursor cursor_;
    size_t samples_total_;
    size_t samples_read_ = 0;
    uint32_t bytes_per_sample_;
};

// Parses the header and prepares a reader; shared by both decoders.
Result begin_decode(const uint8_t* data, size_t size, Header* header_out, size_t bytes_per_pixel,
                    size_t capacity_bytes, uint32_t* raster_line_out) {
    Result result = parse_header(data, size, header_out);
    if (!result.ok()) {
        return result;
    }
    const size_t needed = static_cast<size_t>(header_out->width) * header_out->height * bytes_per_pixel;
    if (capacity_bytes < needed) {
        return fail(Error::buffer_too_small, capacity_bytes, 0,
                    "image %ux%u needs %zu bytes, the buffer holds %zu", header_out->width,
                    header_out->height, needed, capacity_bytes);
    }
    // The raster's first line, for messages about text samples.
    uint32_t line = 1;
    for (size_t i = 0; i < header_out->raster_offset; ++i) {
        if (data[i] == '\n') {
            ++line;
        }
    }
    *raster_line_out = line;
    return result;
}

class Writer {
public:
    Writer(uint8_t* out, size_t capacity) : out_(out), capacity_(capacity) {}
    void put(uint8_t byte) {
        if (pos_ < capacity_) {
            out_[pos_] = byte;
        } else {
            overflow_ = true;
        }
        ++pos_;
    }
    void put_text(const char* text) {
        for (size_t i = 0; text[i] != '\0'; ++i) {
            put(static_cast<uint8_t>(text[i]));
        }
    }
    size_t pos() const { return pos_; }
    bool overflow() const { return overflow_; }

private:
    uint8_t* out_;
    size_t capacity_;
    size_t pos_ = 0;
    bool overflow_ = false;
};

// Decimal digits of 0..255 into text (no terminator); returns the length.
uint32_t decimal(uint8_t value, char* text) {
    if (value >= 100u) {
        text[0] = static_cast<char>('0' + value / 100u);
        text[1] = static_cast<char>('0' + (value / 10u) % 10u);
        text[2] = static_cast<char>('0' + value % 10u);
        return 3;
    }
    if (value >= 10u) {
        text[0] = static_cast<char>('0' + value / 10u);
        text[1] = static_cast<char>('0' + value % 10u);
        return 2;
    }
    text[0] = static_cast<char>('0' + value);
    return 1;
}

}  // namespace

const char* error_name(Error error) {
    switch (error) {
        case Error::none: return "none";
        case Error::bad_magic: return "bad_magic";
        case Error::width_missing: return "width_missing";
        case Error::height_missing: return "height_missing";
        case Error::maxval_missing: return "maxval_missing";
        case Error::number_too_large: return "number_too_large";
        case Error::zero_size: return "zero_size";
        case Error::bad_maxval: return "bad_maxval";
        case Error::no_separator: return "no_separator";
        case Error::truncated: return "truncated";
        case Error::bad_sample: return "bad_sample";
        case Error::sample_above_maxval: return "sample_above_maxval";
        case Error::buffer_too_small: return "buffer_too_small";
    }
    return "unknown";
}

bool is_raw(Format format) {
    return format == Format::p4_bitmap_raw || format == Format::p5_graymap_raw ||
           format == Format::p6_pixmap_raw;
}

uint32_t channels(Format format) {
    return (format == Format::p3_pixmap_plain || format == Format::p6_pixmap_raw) ? 3u : 1u;
}

Result parse_header(const uint8_t* data, size_t size, Header* header_out) {
    if (size < 2 || data[0] != 'P' || data[1] < '1' || data[1] > '6') {
        const uint8_t first = size > 0 ? data[0] : 0;
        const uint8_t second = size > 1 ? data[1] : 0;
        return fail(Error::bad_magic, 0, 1,
                    "bad magic: expected P1..P6 at byte 0, found 0x%02x 0x%02x ('%c%c')", first,
                    second, shown(first), shown(second));
    }
    Header header{};
    header.format = static_cast<Format>(data[1] - '0');
    if (size > 2 && !is_space(data[2]) && data[2] != '#') {
        return fail(Error::bad_magic, 2, 1,
                    "bad magic: 'P%c' must be followed by whitespace, found '%c' at byte 2",
                    static_cast<char>(data[1]), shown(data[2]));
    }
    Cursor cursor{data, size, 2, 1};
    Result result = success();
    uint64_t width = 0;
    uint64_t height = 0;
    if (!read_header_number(cursor, "width", Error::width_missing, &width, &result)) {
        return result;
    }
    if (!read_header_number(cursor, "height", Error::height_missing, &height, &result)) {
        return result;
    }
    if (width == 0 || height == 0) {
        return fail(Error::zero_size, cursor.pos, cursor.line,
                    "zero size: %llux%llu (line %u)", static_cast<unsigned long long>(width),
                    static_cast<unsigned long long>(height), cursor.line);
    }
    if (width > kMaxDimension || height > kMaxDimension) {
        return fail(Error::number_too_large, cursor.pos, cursor.line,
                    "size %llux%llu exceeds %ux%u (line %u)", static_cast<unsigned long long>(width),
                    static_cast<unsigned long long>(height), kMaxDimension, kMaxDimension, cursor.line);
    }
    header.width = static_cast<uint32_t>(width);
    header.height = static_cast<uint32_t>(height);
    header.maxval = 1;
    const bool bitmap = header.format == Format::p1_bitmap_plain || header.format == Format::p4_bitmap_raw;
    if (!bitmap) {
        uint64_t maxval = 0;
        if (!read_header_number(cursor, "maxval", Error::maxval_missing, &maxval, &result)) {
            return result;
        }
        if (maxval == 0 || maxval > kMaxMaxval) {
            return fail(Error::bad_maxval, cursor.pos, cursor.line,
                        "bad maxval %llu (line %u): must be 1..%u", static_cast<unsigned long long>(maxval),
                        cursor.line, kMaxMaxval);
        }
        header.maxval = static_cast<uint32_t>(maxval);
    }
    if (cursor.at_end()) {
        return fail(Error::truncated, cursor.pos, cursor.line,
                    "truncated pixel data: the file ends after the header at byte %zu", cursor.pos);
    }
    if (!is_space(cursor.peek())) {
        return fail(Error::no_separator, cursor.pos, cursor.line,
                    "expected one whitespace byte after the header at byte %zu (line %u), found '%c'",
                    cursor.pos, cursor.line, shown(cursor.peek()));
    }
    header.raster_offset = cursor.pos + 1;
    *header_out = header;
    return result;
}

namespace {

// The raster of either decoder, pixel by pixel, each handed to `store`.
// One pass front to back: decode_rgb relies on it to decode in place.
template <typename Store>
Result decode_raster(const uint8_t* data, size_t size, Header* header_out, uint32_t channels_out,
                     size_t capacity_bytes, Store store) {
    uint32_t line = 1;
    Result result = begin_decode(data, size, header_out, channels_out, capacity_bytes, &line);
    if (!result.ok()) {
        return result;
    }
    RasterReader reader(data, size, *header_out);
    reader.set_line(line);
    if (!reader.check_raw_length(&result)) {
        return result;
    }
    const size_t pixels = static_cast<size_t>(header_out->width) * header_out->height;
    for (size_t i = 0; i < pixels; ++i) {
        Pixel pixel{};
        if (!reader.next(&pixel, &result)) {
            return result;
        }
        store(i, pixel);
    }
    return result;
}

}  // namespace

Result decode_rgb(const uint8_t* data, size_t size, Header* header_out, uint8_t* rgb_out,
                  size_t capacity_bytes) {
    return decode_raster(data, size, header_out, 3, capacity_bytes, [rgb_out](size_t i, const Pixel& pixel) {
        rgb_out[3 * i] = pixel.r;
        rgb_out[3 * i + 1] = pixel.g;
        rgb_out[3 * i + 2] = pixel.b;
    });
}

Result decode_gray(const uint8_t* data, size_t size, Header* header_out, uint8_t* out,
                   size_t capacity_bytes) {
    return decode_raster(data, size, header_out, 1, capacity_bytes,
                         [out](size_t i, const Pixel& pixel) { out[i] = pixel.level; });
}

size_t encoded_size_max(Format format, uint32_t width, uint32_t height) {
    if (width == 0 || height == 0 || width > kMaxDimension || height > kMaxDimension) {
        return 0;
    }
    const size_t w = width;
    const size_t h = height;
    switch (format) {
        case Format::p1_bitmap_plain: return kMaxHeader_bytes + h * (w + w / kMaxTextLine_chars + 1);
        // Each sample: up to 3 digits and one separator (a space, or the
        // newline that ends a text line or a row).
        case Format::p2_graymap_plain: return kMaxHeader_bytes + h * w * 4;
        case Format::p3_pixmap_plain: return kMaxHeader_bytes + h * w * 3 * 4;
        case Format::p4_bitmap_raw: return kMaxHeader_bytes + h * ((w + 7) / 8);
        case Format::p5_graymap_raw: return kMaxHeader_bytes + h * w;
        case Format::p6_pixmap_raw: return kMaxHeader_bytes + h * w * 3;
    }
    return 0;
}

Result encode(Format format, uint32_t width, uint32_t height, const uint8_t* pixels,
              size_t stride_bytes, uint8_t* out, size_t capacity_bytes, size_t* bytes_out) {
    *bytes_out = 0;
    if (width == 0 || height == 0) {
        return fail(Error::zero_size, 0, 0, "zero size: %ux%u", width, height);
    }
    if (width > kMaxDimension || height > kMaxDimension) {
        return fail(Error::number_too_large, 0, 0, "size %ux%u exceeds %ux%u", width, height,
                    kMaxDimension, kMaxDimension);
    }
    const uint32_t samples_per_pixel = channels(format);
    const size_t row_bytes = static_cast<size_t>(width) * samples_per_pixel;
    if (stride_bytes < row_bytes) {
        return fail(Error::buffer_too_small, 0, 0,
                    "stride %zu bytes is less than a row of %zu bytes", stride_bytes, row_bytes);
    }
    Writer writer(out, capacity_bytes);
    char header[kMaxHeader_bytes];
    const int digit = static_cast<int>(format);
    if (format == Format::p1_bitmap_plain || format == Format::p4_bitmap_raw) {
        (void)std::snprintf(header, sizeof header, "P%d\n%u %u\n", digit, width, height);
    } else {
        (void)std::snprintf(header, sizeof header, "P%d\n%u %u\n255\n", digit, width, height);
    }
    writer.put_text(header);

    for (uint32_t row = 0; row < height; ++row) {
        const uint8_t* src = pixels + static_cast<size_t>(row) * stride_bytes;
        switch (format) {
            case Format::p1_bitmap_plain: {
                for (uint32_t col = 0; col < width; ++col) {
                    if (col > 0 && col % kMaxTextLine_chars == 0) {
                        writer.put('\n');
                    }
                    writer.put(src[col] != 0 ? '1' : '0');
                }
                writer.put('\n');
                break;
            }
            case Format::p4_bitmap_raw: {
                uint8_t byte = 0;
                for (uint32_t col = 0; col < width; ++col) {
                    if (src[col] != 0) {
                        byte = static_cast<uint8_t>(byte | (0x80u >> (col % 8u)));
                    }
                    if (col % 8u == 7u || col + 1u == width) {
                        writer.put(byte);
                        byte = 0;
                    }
                }
                break;
            }
            case Format::p2_graymap_plain:
            case Format::p3_pixmap_plain: {
                uint32_t line_chars = 0;
                for (size_t i = 0; i < row_bytes; ++i) {
                    char digits[3];
                    const uint32_t length = decimal(src[i], digits);
                    if (line_chars > 0) {
                        if (line_chars + 1u + length > kMaxTextLine_chars) {
                            writer.put('\n');
                            line_chars = 0;
                        } else {
                            writer.put(' ');
                            ++line_chars;
                        }
                    }
                    for (uint32_t d = 0; d < length; ++d) {
                        writer.put(static_cast<uint8_t>(digits[d]));
                    }
                    line_chars += length;
                }
                writer.put('\n');
                break;
            }
            case Format::p5_graymap_raw:
            case Format::p6_pixmap_raw: {
                for (size_t i = 0; i < row_bytes; ++i) {
                    writer.put(src[i]);
                }
                break;
            }
        }
    }
    if (writer.overflow()) {
        return fail(Error::buffer_too_small, capacity_bytes, 0,
                    "encoding %ux%u P%d needs %zu bytes, the buffer holds %zu", width, height, digit,
                    writer.pos(), capacity_bytes);
    }
    *bytes_out = writer.pos();
    return success();
}

}  // namespace pnm
}  // namespace hal
