//! \file vision_io.hpp
//! Image files for b21r-vision: PNM in and out through hal::pnm, into static
//! buffers up to 640x480, with errors that name the file.
#pragma once

#include <cstddef>
#include <cstdint>

#include "vision/image.hpp"

namespace vision_tool {

constexpr int kExitOk = 0;
constexpr int kExitDeviceError = 1;
constexpr int kExitUsageError = 2;

using RgbBuffer = app::vision::StaticImage<app::vision::Rgb, app::vision::kMaxWidth, app::vision::kMaxHeight>;
using MaskBuffer = app::vision::StaticImage<uint8_t, app::vision::kMaxWidth, app::vision::kMaxHeight>;

//! Reads a colour image (P3/P6; P1-P2/P4-P5 are taken as grey). Prints
//! "b21r-vision: FILE: reason" and returns false on any error.
bool load_rgb(const char* path, RgbBuffer* image);

//! Reads a mask: PBM (black = 1), or PGM/PPM where dark (< 128) = 1, as the
//! world files' grid images.
bool load_mask(const char* path, MaskBuffer* mask);

//! Writes a mask as PBM (P4; 1 = black), a grey image as PGM (P5), a colour
//! image as PPM (P6). Prints the reason and returns false on failure.
bool save_mask(const char* path, app::vision::ConstGrayView mask);
bool save_gray(const char* path, app::vision::ConstGrayView gray);
bool save_rgb(const char* path, app::vision::ConstRgbView image);

//! Parses a whole number flag value in [min, max]; prints the error naming
//! the flag otherwise.
bool parse_count(const char* flag, const char* text, long min, long max, long* out);

//! True (after printing `usage` to stdout) when -h or --help is among argv.
bool wants_help(int argc, char** argv, const char* usage);

//! A command's flag: with `value`, it takes the next argument; with
//! `present`, it is a switch.
struct Flag {
    const char* name;
    const char** value;
    bool* present;
};

//! Splits argv (argv[0] is the command) into exactly `wanted` positional
//! arguments and the given flags. False after printing the error (naming
//! the flag or argument) and the usage.
bool parse_args(int argc, char** argv, const char* usage, int wanted, const char** positional, const Flag* flags,
                int flag_count);

}  // namespace vision_tool
