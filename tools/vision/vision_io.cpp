// Image files for b21r-vision: see vision_io.hpp.
#include "vision_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/pnm.hpp"

namespace vision_tool {
namespace {

using app::vision::kMaxHeight;
using app::vision::kMaxWidth;

// The largest file accepted: a 640x480 P3 with 4 characters a sample, and room.
constexpr size_t kMaxFile_bytes = 8u * 1024u * 1024u;
uint8_t g_file[kMaxFile_bytes];
// The largest encoded output: a 640x480 P6 plus its header.
constexpr size_t kMaxOutput_bytes = static_cast<size_t>(kMaxWidth) * kMaxHeight * 3 + 64;
uint8_t g_output[kMaxOutput_bytes];
uint8_t g_rgb_bytes[static_cast<size_t>(kMaxWidth) * kMaxHeight * 3];

bool read_file(const char* path, size_t* length) {
    std::FILE* file = std::fopen(path, "rb");
    if (file == nullptr) {
        std::fprintf(stderr, "b21r-vision: %s: %s\n", path, std::strerror(errno));
        return false;
    }
    *length = std::fread(g_file, 1, kMaxFile_bytes, file);
    const bool failed = std::ferror(file) != 0;
    const bool too_big = *length == kMaxFile_bytes && std::fgetc(file) != EOF;
    std::fclose(file);
    if (failed || too_big) {
        std::fprintf(stderr, "b21r-vision: %s: %s\n", path, failed ? "read error" : "file too large");
        return false;
    }
    return true;
}

bool check_size(const char* path, const hal::pnm::Header& header) {
    if (header.width > static_cast<uint32_t>(kMaxWidth) || header.height > static_cast<uint32_t>(kMaxHeight)) {
        std::fprintf(stderr, "b21r-vision: %s: %ux%u is larger than %dx%d\n", path, header.width, header.height,
                     kMaxWidth, kMaxHeight);
        return false;
    }
    return true;
}

bool write_file(const char* path, const uint8_t* bytes, size_t length) {
    std::FILE* file = std::fopen(path, "wb");
    if (file == nullptr) {
        std::fprintf(stderr, "b21r-vision: %s: %s\n", path, std::strerror(errno));
        return false;
    }
    const bool ok = std::fwrite(bytes, 1, length, file) == length;
    if (std::fclose(file) != 0 || !ok) {
        std::fprintf(stderr, "b21r-vision: %s: write error\n", path);
        return false;
    }
    return true;
}

bool encode_and_write(const char* path, hal::pnm::Format format, int width, int height, const uint8_t* pixels,
                      size_t stride_bytes) {
    size_t length = 0;
    const hal::pnm::Result r = hal::pnm::encode(format, static_cast<uint32_t>(width), static_cast<uint32_t>(height),
                                                pixels, stride_bytes, g_output, sizeof g_output, &length);
    if (!r.ok()) {
        std::fprintf(stderr, "b21r-vision: %s: %s\n", path, r.message);
        return false;
    }
    return write_file(path, g_output, length);
}

}  // namespace

bool load_rgb(const char* path, RgbBuffer* image) {
    size_t length = 0;
    if (!read_file(path, &length)) {
        return false;
    }
    hal::pnm::Header header{};
    hal::pnm::Result r = hal::pnm::parse_header(g_file, length, &header);
    if (r.ok() && !check_size(path, header)) {
        return false;
    }
    if (r.ok()) {
        r = hal::pnm::decode_rgb(g_file, length, &header, g_rgb_bytes, sizeof g_rgb_bytes);
    }
    if (!r.ok()) {
        std::fprintf(stderr, "b21r-vision: %s: %s\n", path, r.message);
        return false;
    }
    image->set_size(static_cast<int>(header.width), static_cast<int>(header.height));
    std::memcpy(image->pixels, g_rgb_bytes, static_cast<size_t>(header.width) * header.height * 3);
    return true;
}

bool load_mask(const char* path, MaskBuffer* mask) {
    size_t length = 0;
    if (!read_file(path, &length)) {
        return false;
    }
    hal::pnm::Header header{};
    hal::pnm::Result r = hal::pnm::parse_header(g_file, length, &header);
    if (r.ok() && !check_size(path, header)) {
        return false;
    }
    if (r.ok()) {
        r = hal::pnm::decode_gray(g_file, length, &header, mask->pixels, sizeof mask->pixels);
    }
    if (!r.ok()) {
        std::fprintf(stderr, "b21r-vision: %s: %s\n", path, r.message);
        return false;
    }
    mask->set_size(static_cast<int>(header.width), static_cast<int>(header.height));
    const bool is_bitmap =
        header.format == hal::pnm::Format::p1_bitmap_plain || header.format == hal::pnm::Format::p4_bitmap_raw;
    if (!is_bitmap) {
        // Grey levels: dark (below half the range) is the object.
        const size_t count = static_cast<size_t>(header.width) * header.height;
        for (size_t k = 0; k < count; ++k) {
            mask->pixels[k] = mask->pixels[k] < 128 ? 1 : 0;
        }
    }
    return true;
}

bool save_mask(const char* path, app::vision::ConstGrayView mask) {
    return encode_and_write(path, hal::pnm::Format::p4_bitmap_raw, mask.width, mask.height, mask.pixels,
                            static_cast<size_t>(mask.stride));
}

bool save_gray(const char* path, app::vision::ConstGrayView gray) {
    return encode_and_write(path, hal::pnm::Format::p5_graymap_raw, gray.width, gray.height, gray.pixels,
                            static_cast<size_t>(gray.stride));
}

bool save_rgb(const char* path, app::vision::ConstRgbView image) {
    return encode_and_write(path, hal::pnm::Format::p6_pixmap_raw, image.width, image.height,
                            reinterpret_cast<const uint8_t*>(image.pixels), static_cast<size_t>(image.stride) * 3);
}

bool parse_count(const char* flag, const char* text, long min, long max, long* out) {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || value < min || value > max) {
        std::fprintf(stderr, "b21r-vision: %s '%s': expected a whole number from %ld to %ld\n", flag, text, min, max);
        return false;
    }
    *out = value;
    return true;
}

bool wants_help(int argc, char** argv, const char* usage) {
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
            std::fputs(usage, stdout);
            return true;
        }
    }
    return false;
}

bool parse_args(int argc, char** argv, const char* usage, int wanted, const char** positional, const Flag* flags,
                int flag_count) {
    int got = 0;
    for (int i = 1; i < argc; ++i) {
        const Flag* flag = nullptr;
        for (int f = 0; f < flag_count; ++f) {
            if (std::strcmp(argv[i], flags[f].name) == 0) {
                flag = &flags[f];
            }
        }
        if (flag != nullptr && flag->present != nullptr) {
            *flag->present = true;
        } else if (flag != nullptr) {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "b21r-vision: %s: %s needs a value\n", argv[0], flag->name);
                return false;
            }
            *flag->value = argv[++i];
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            std::fprintf(stderr, "b21r-vision: %s: unknown flag '%s'\n%s", argv[0], argv[i], usage);
            return false;
        } else if (got < wanted) {
            positional[got++] = argv[i];
        } else {
            std::fprintf(stderr, "b21r-vision: %s: unexpected argument '%s'\n", argv[0], argv[i]);
            return false;
        }
    }
    if (got < wanted) {
        std::fprintf(stderr, "%s", usage);
        return false;
    }
    return true;
}

}  // namespace vision_tool
