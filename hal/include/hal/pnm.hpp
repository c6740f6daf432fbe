//! \file pnm.hpp
//! The Netpbm image formats: PBM (P1 plain, P4 raw), PGM (P2, P5), PPM (P3,
//! P6), as the grabber saved its frames (thesis section 4.1.1: "P3" plain
//! text or "P6" binary, width, height, maxval 255, then the pixels row by
//! row from the top-left).
//!
//! Pure code: no OS headers, no heap. Every call works on caller buffers.
//! Decoding is strict (netpbm.sourceforge.net/doc/{pbm,pgm,ppm}.html): the
//! magic, then width, height and (not for PBM) maxval as decimal numbers
//! separated by whitespace or '#' comments, then exactly one whitespace byte
//! before the raster. A failure names what went wrong and where (byte offset,
//! and the line for text), e.g. "truncated pixel data: expected 57600 bytes,
//! got 57599". Trailing bytes after the raster are ignored (the formats allow
//! several images in one file; we read the first).
//!
//! Samples: maxval 1..65535 are read (two bytes per sample, big-endian, in
//! P5/P6 when maxval > 255) and scaled to 0..255 with rounding. Writing always
//! uses maxval 255 (PBM: bits).
//!
//! Outputs: RGB (3 bytes per pixel, R G B; grey is replicated; PBM black is
//! 0,0,0 and white 255,255,255), or one byte per pixel: for PBM the mask
//! (1 = black = object, 0 = white: Xia's convention, app/vision/image.hpp),
//! for PGM the grey level, for PPM the BT.601 luma.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hal {
namespace pnm {

//! The magic number's digit: P1..P6.
enum class Format : uint8_t {
    p1_bitmap_plain = 1,
    p2_graymap_plain = 2,
    p3_pixmap_plain = 3,
    p4_bitmap_raw = 4,
    p5_graymap_raw = 5,
    p6_pixmap_raw = 6,
};

enum class Error : uint8_t {
    none,
    bad_magic,          //!< not "P1".."P6"
    width_missing,      //!< no decimal number where the width belongs
    height_missing,
    maxval_missing,
    number_too_large,   //!< a header number does not fit (see kMaxDimension, kMaxMaxval)
    zero_size,          //!< width or height is 0
    bad_maxval,         //!< maxval 0 or above 65535
    no_separator,       //!< the header's last number is not followed by one whitespace byte
    truncated,          //!< the pixel data ends early
    bad_sample,         //!< a text sample is not a decimal number (P1: not 0 or 1)
    sample_above_maxval,
    buffer_too_small,   //!< the caller's buffer cannot hold the image
};

//! Width or height beyond this is refused: it keeps width x height x 3 x 2
//! bytes inside 32 bits, and no camera of ours comes near it.
constexpr uint32_t kMaxDimension = 16384;
//! The formats' limit for maxval.
constexpr uint32_t kMaxMaxval = 65535;
//! Room for one message ("truncated pixel data: expected 4294967295 bytes,
//! got 4294967295 (byte 4294967295)" and the longest other one).
constexpr size_t kMessageBytes = 120;

struct Header {
    Format format;
    uint32_t width;
    uint32_t height;
    uint32_t maxval;        //!< 1 for PBM
    size_t raster_offset;   //!< first byte of the pixel data
};

//! Outcome of a call: Error::none, or what failed, where, and in words.
struct Result {
    Error error;
    size_t offset;  //!< byte offset in the input (or output, for buffer_too_small) where it was found
    uint32_t line;  //!< 1-based line of text formats and of the header; 0 in binary pixel data
    char message[kMessageBytes];

    bool ok() const { return error == Error::none; }
};

//! A short name for an Error value ("truncated", ...).
const char* error_name(Error error);

//! True for P4, P5, P6.
bool is_raw(Format format);
//! Samples per pixel: 3 for PPM, 1 otherwise.
uint32_t channels(Format format);

//! Reads the header only.
Result parse_header(const uint8_t* data, size_t size, Header* header_out);

//! Decodes any PNM to RGB, width x height x 3 bytes into rgb_out.
//! For P3 and P6 rgb_out may be `data` itself (decoding in place: each output
//! byte is written only after the input bytes it came from were read).
Result decode_rgb(const uint8_t* data, size_t size, Header* header_out, uint8_t* rgb_out,
                  size_t capacity_bytes);

//! Decodes any PNM to one byte per pixel (see the file comment: mask for PBM,
//! grey for PGM, luma for PPM). Except for P4 (8 pixels per byte), out may
//! be `data` itself (in place, as for decode_rgb).
Result decode_gray(const uint8_t* data, size_t size, Header* header_out, uint8_t* out,
                   size_t capacity_bytes);

//! The largest encoding of a width x height image in `format` (the exact
//! size for the raw formats). 0 when the size is out of range.
size_t encoded_size_max(Format format, uint32_t width, uint32_t height);

//! Writes a PNM file. Input rows start `stride_bytes` apart: RGB (3 bytes per
//! pixel) for P3/P6, grey for P2/P5, a mask (non-zero = black) for P1/P4.
//! Text formats keep lines at most 70 characters, as the formats ask.
Result encode(Format format, uint32_t width, uint32_t height, const uint8_t* pixels,
              size_t stride_bytes, uint8_t* out, size_t capacity_bytes, size_t* bytes_out);

}  // namespace pnm
}  // namespace hal
