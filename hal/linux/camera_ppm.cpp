// The camera as a directory of PPM files (b21r-fw --camera ppm:DIR): the
// replay of a recording, or the live frames of b21r-robot --frames DIR.
//
// Naming contract (what a writer must do, what the reader takes):
// - A frame is a regular file in DIR whose name ends in ".ppm" and does not
//   start with '.'; anything else (".frame-000007.ppm", "frame-000007.tmp",
//   "frame-000007.ppm.tmp", subdirectories) is ignored.
// - Frames are ordered by their names, compared byte by byte (strcmp), so a
//   writer names them with a fixed-width counter: frame-%06u.ppm (lexical
//   order = numeric order up to 999999). The trailing digits before ".ppm",
//   when there are any, are the frame's sequence number (gaps are counted).
// - A live writer writes each frame under a name the reader ignores (e.g.
//   frame-000123.ppm.tmp) and then rename(2)s it to frame-000123.ppm, which
//   is atomic within a directory: the reader never sees a partial file.
// - Each file is delivered at most once. Each try_dequeue rescans DIR and
//   takes the greatest name after the last one taken (the newest: older
//   unread frames are counted as dropped, as V4L2 draining does), or with
//   CameraConfig::ppm_every_file the next name in order (replay of every
//   frame at the caller's pace).
// - Contents: P3 or P6, any maxval (scaled to 8 bits), the size camera_open
//   reported (that of the newest file present at open, else the asked one),
//   at most kFileBuffer_bytes. A file breaking any of this is skipped and
//   counted (error_flagged) with its reason in camera_error_text.
//
// Cost: one readdir pass per call over DIR (a writer that never deletes
// leaves thousands of names: 6000 entries take about a millisecond).
#include "camera_backends.hpp"

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hal/clock.hpp"
#include "hal/pnm.hpp"
#include "hal/static_memory.hpp"

namespace hal {
namespace linux_camera {
namespace {

// One file name (NAME_MAX is 255) and its terminator.
constexpr size_t kName_bytes = 256;
// The directory path; a longer one is refused at open.
constexpr size_t kDirectory_bytes = 512;
// One file: a 320x240 P6 (230,415 bytes) or a 160x120 P3 written with
// 70-character lines (at most about 234,000 bytes) fits.
constexpr size_t kFileBuffer_bytes = 256 * 1024;
// readdir entries looked at per call: bounds the scan of a huge directory.
constexpr uint32_t kMaxEntriesPerScan = 100000;
// Digits of a sequence number that fit 32 bits for sure.
constexpr size_t kMaxSequenceDigits = 9;
constexpr size_t kErrorText_bytes = 384;
constexpr char kSuffix[] = ".ppm";
constexpr size_t kSuffix_chars = sizeof kSuffix - 1;

static_assert(kFileBuffer_bytes <= kPoolBudget_bytes, "the ppm file buffer must fit the pool budget");

// The file is read here and decoded in place (pnm::decode_rgb allows it for
// P3 and P6), so the frame needs no second buffer.
FW_STATIC uint8_t g_file[kFileBuffer_bytes];

struct PpmCamera {
    bool open;
    bool every_file;
    bool lent;
    bool have_last;
    bool have_number;
    uint32_t last_number;
    uint32_t ordinal;  // sequence of frames whose names carry no number
    CameraFormat format;
    CameraCounters counters;
    char directory[kDirectory_bytes];
    char last_name[kName_bytes];
    char error_text[kErrorText_bytes];
};

PpmCamera g_ppm = {};

__attribute__((format(printf, 1, 2))) void set_text(const char* format, ...);
void set_text(const char* format, ...) {
    va_list args;
    va_start(args, format);
    (void)std::vsnprintf(g_ppm.error_text, sizeof g_ppm.error_text, format, args);
    va_end(args);
}

bool is_frame_name(const char* name) {
    const size_t length = std::strlen(name);
    return name[0] != '.' && length > kSuffix_chars && length < kName_bytes &&
           std::strcmp(name + length - kSuffix_chars, kSuffix) == 0;
}

// The digits just before ".ppm", if any.
bool sequence_of(const char* name, uint32_t* number_out) {
    const size_t end = std::strlen(name) - kSuffix_chars;
    size_t start = end;
    while (start > 0 && end - start < kMaxSequenceDigits && name[start - 1] >= '0' && name[start - 1] <= '9') {
        --start;
    }
    if (start == end) {
        return false;
    }
    uint32_t number = 0;
    for (size_t i = start; i < end; ++i) {
        number = number * 10u + static_cast<uint32_t>(name[i] - '0');
    }
    *number_out = number;
    return true;
}

struct Scan {
    int error_number;     // 0, or why the directory could not be read
    bool found;
    char name[kName_bytes];
    uint32_t newer_count;  // frame names after the last one taken
};

// One pass over the directory: the frame to take next (see the contract).
Scan scan_directory(bool newest) {
    Scan scan{};
    DIR* directory = ::opendir(g_ppm.directory);
    if (directory == nullptr) {
        scan.error_number = errno;
        return scan;
    }
    for (uint32_t i = 0; i < kMaxEntriesPerScan; ++i) {
        errno = 0;
        const dirent* entry = ::readdir(directory);
        if (entry == nullptr) {
            scan.error_number = errno;  // 0 at the end of the directory
            break;
        }
        if (entry->d_type == DT_DIR || !is_frame_name(entry->d_name)) {
            continue;
        }
        if (g_ppm.have_last && std::strcmp(entry->d_name, g_ppm.last_name) <= 0) {
            continue;
        }
        ++scan.newer_count;
        const int order = scan.found ? std::strcmp(entry->d_name, scan.name) : (newest ? 1 : -1);
        if ((newest && order > 0) || (!newest && order < 0)) {
            (void)std::snprintf(scan.name, sizeof scan.name, "%s", entry->d_name);
            scan.found = true;
        }
    }
    (void)::closedir(directory);
    return scan;
}

// Reads DIR/name into g_file; the byte count, or 0 with the reason set.
size_t read_file(const char* name) {
    char path[kDirectory_bytes + kName_bytes];
    (void)std::snprintf(path, sizeof path, "%s/%s", g_ppm.directory, name);
    const int fd = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        set_text("%s: cannot open: %s", name, os_error_text(errno));
        return 0;
    }
    struct stat info {};
    if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
        set_text("%s: not a regular file", name);
        (void)::close(fd);
        return 0;
    }
    if (static_cast<uint64_t>(info.st_size) > kFileBuffer_bytes) {
        set_text("%s: file too large: %lld bytes, the limit is %zu", name, static_cast<long long>(info.st_size),
                 kFileBuffer_bytes);
        (void)::close(fd);
        return 0;
    }
    size_t total = 0;
    // Bounded: every pass reads at least one byte or ends the loop.
    while (total < kFileBuffer_bytes) {
        const ssize_t n = ::read(fd, g_file + total, kFileBuffer_bytes - total);
        if (n > 0) {
            total += static_cast<size_t>(n);
        } else if (n == 0) {
            break;
        } else if (errno != EINTR) {
            set_text("%s: read: %s", name, os_error_text(errno));
            (void)::close(fd);
            return 0;
        }
    }
    (void)::close(fd);
    if (total == 0) {
        set_text("%s: empty file", name);
    }
    return total;
}

// Checks and decodes g_file (in place); false with the reason set.
bool decode_frame(const char* name, size_t bytes) {
    pnm::Header header{};
    const pnm::Result parsed = pnm::parse_header(g_file, bytes, &header);
    if (!parsed.ok()) {
        set_text("%s: %s", name, parsed.message);
        return false;
    }
    if (header.format != pnm::Format::p3_pixmap_plain && header.format != pnm::Format::p6_pixmap_raw) {
        set_text("%s: not a PPM (P3 or P6) but P%d", name, static_cast<int>(header.format));
        return false;
    }
    if (header.width != g_ppm.format.width || header.height != g_ppm.format.height) {
        set_text("%s: wrong size %ux%u, the camera delivers %ux%u", name, header.width, header.height,
                 g_ppm.format.width, g_ppm.format.height);
        return false;
    }
    const pnm::Result decoded = pnm::decode_rgb(g_file, bytes, &header, g_file, kFileBuffer_bytes);
    if (!decoded.ok()) {
        set_text("%s: %s", name, decoded.message);
        return false;
    }
    return true;
}

// The size of the frame to expect: the newest readable file at open, else
// the asked size.
void choose_format(const CameraConfig& config) {
    g_ppm.format = CameraFormat{config.width, config.height, config.width * 3u, PixelFormat::rgb24};
    const Scan scan = scan_directory(true);
    if (!scan.found) {
        return;
    }
    const size_t bytes = read_file(scan.name);
    pnm::Header header{};
    if (bytes > 0 && pnm::parse_header(g_file, bytes, &header).ok() &&
        (header.format == pnm::Format::p3_pixmap_plain || header.format == pnm::Format::p6_pixmap_raw) &&
        static_cast<size_t>(header.width) * header.height * 3u <= kFileBuffer_bytes) {
        g_ppm.format = CameraFormat{header.width, header.height, header.width * 3u, PixelFormat::rgb24};
    }
    g_ppm.error_text[0] = '\0';
}

}  // namespace

OpenResult ppm_open(const CameraConfig& config, CameraFormat* format_out) {
    g_ppm = PpmCamera{};
    const char* directory = config.device != nullptr ? config.device : "";
    if (std::strlen(directory) >= kDirectory_bytes) {
        set_text("ppm:%s: the directory path is longer than %zu bytes", directory, kDirectory_bytes - 1);
        return {Status::error, ENAMETOOLONG};
    }
    (void)std::snprintf(g_ppm.directory, sizeof g_ppm.directory, "%s", directory);
    DIR* probe = ::opendir(g_ppm.directory);
    if (probe == nullptr) {
        const int error_number = errno;
        set_text("ppm:%s: cannot open the directory: %s", g_ppm.directory, os_error_text(error_number));
        return {Status::error, error_number};
    }
    (void)::closedir(probe);
    if (static_cast<size_t>(config.width) * config.height * 3u > kFileBuffer_bytes || config.width == 0 ||
        config.height == 0) {
        set_text("ppm:%s: %ux%u frames do not fit the %zu-byte file buffer", g_ppm.directory, config.width,
                 config.height, kFileBuffer_bytes);
        return {Status::error, EINVAL};
    }
    g_ppm.every_file = config.ppm_every_file;
    choose_format(config);
    g_ppm.open = true;
    *format_out = g_ppm.format;
    return {Status::ok, 0};
}

Status ppm_try_dequeue(FrameRef* frame_out, int32_t* os_error_out) {
    *frame_out = FrameRef{nullptr, 0, 0, 0, -1};
    *os_error_out = 0;
    if (!g_ppm.open) {
        *os_error_out = EBADF;
        set_text("the camera is not open");
        return Status::error;
    }
    if (g_ppm.lent) {
        *os_error_out = EBUSY;
        set_text("ppm:%s: a frame is still lent (camera_release it first)", g_ppm.directory);
        return Status::error;
    }
    const Scan scan = scan_directory(!g_ppm.every_file);
    if (scan.error_number != 0) {
        *os_error_out = scan.error_number;
        set_text("ppm:%s: %s", g_ppm.directory, os_error_text(scan.error_number));
        // The directory itself went away: as a device that was unplugged.
        return scan.error_number == ENOENT || scan.error_number == ENOTDIR ? Status::hang_up : Status::error;
    }
    if (!scan.found) {
        return Status::would_block;
    }
    // Taken once, whatever its contents turn out to be.
    (void)std::snprintf(g_ppm.last_name, sizeof g_ppm.last_name, "%s", scan.name);
    g_ppm.have_last = true;
    const uint32_t skipped = g_ppm.every_file ? 0u : scan.newer_count - 1u;
    g_ppm.counters.dropped += skipped;

    uint32_t sequence = 0;
    if (sequence_of(scan.name, &sequence)) {
        if (g_ppm.have_number && sequence > g_ppm.last_number + 1u + skipped) {
            g_ppm.counters.sequence_gaps += sequence - g_ppm.last_number - 1u - skipped;
        }
        g_ppm.last_number = sequence;
        g_ppm.have_number = true;
    } else {
        sequence = g_ppm.ordinal;
    }
    ++g_ppm.ordinal;

    const size_t bytes = read_file(scan.name);
    if (bytes == 0 || !decode_frame(scan.name, bytes)) {
        ++g_ppm.counters.error_flagged;
        return Status::would_block;
    }
    const size_t frame_bytes = static_cast<size_t>(g_ppm.format.width) * g_ppm.format.height * 3u;
    *frame_out = FrameRef{g_file, frame_bytes, sequence, clock_now_us(), 0};
    g_ppm.lent = true;
    ++g_ppm.counters.frames;
    return Status::ok;
}

void ppm_release(const FrameRef& frame) {
    if (frame.buffer_index == 0) {
        g_ppm.lent = false;
    }
}

CameraWaiting ppm_frame_waiting() {
    if (!g_ppm.open) {
        return CameraWaiting::trouble;  // try_dequeue says so (EBADF)
    }
    // The scan try_dequeue makes, without taking the file: a name after the
    // last one taken, or a directory that cannot be read.
    const Scan scan = scan_directory(!g_ppm.every_file);
    if (scan.error_number != 0) {
        return CameraWaiting::trouble;
    }
    return scan.found ? CameraWaiting::frame : CameraWaiting::nothing;
}

const uint8_t* ppm_frame_pixels(const FrameRef& frame) {
    // Decoded in g_file at dequeue, where it stays while lent.
    return g_ppm.open && g_ppm.lent && frame.buffer_index == 0 ? g_file : nullptr;
}

OpenResult ppm_restart() {
    if (!g_ppm.open) {
        return {Status::error, EBADF};
    }
    g_ppm.lent = false;  // nothing streams: a restart only takes back the lent frame
    ++g_ppm.counters.restarts;
    return {Status::ok, 0};
}

void ppm_close() {
    g_ppm.open = false;
    g_ppm.lent = false;
}

CameraCounters ppm_counters() { return g_ppm.counters; }

const char* ppm_error_text() { return g_ppm.error_text; }

}  // namespace linux_camera
}  // namespace hal
