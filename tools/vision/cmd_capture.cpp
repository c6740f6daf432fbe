// b21r-vision capture DEVICE OUT.ppm [--frames N] [--input K] [--std pal|ntsc]
//
// Grabs N frames (default 10) through the firmware's own capture path (the
// camera driver over hal/linux's camera: V4L2, or ppm:DIR) and writes the
// last one as the firmware sees it (160x120 RGB, P6). Prints one JSON object
// on stdout: the negotiated format, frames received, dropped and the errors
// seen (../shared/CONTRACTS.md section 2). argv[0] is "capture".
// Exit status: 0 ok, 2 usage error, 1 device error (no frame, cannot open).
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "camera/camera_driver.hpp"
#include "hal/clock.hpp"
#include "hal/pnm.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDeviceError = 1;
constexpr int kExitUsage = 2;
constexpr uint32_t kDefaultFrames = 10;
constexpr uint32_t kMaxFrames = 100000;
// The tool polls as the firmware's camera task would, every 5 ms.
constexpr uint64_t kPollPeriod_us = 5000;
// Time allowed: 2 s to start streaming, then 1 s per frame (a PAL grabber
// gives 25 per second; this is generous for a slow USB camera).
constexpr uint64_t kStartAllowance_us = 2000000;
constexpr uint64_t kPerFrameAllowance_us = 1000000;
constexpr char kPpmPrefix[] = "ppm:";

drv::camera::CameraDriver g_driver;
app::vision::FrameImage g_frame;
uint8_t g_file[64 + app::vision::kFrameWidth * app::vision::kFrameHeight * 3];

int usage(const char* message) {
    std::fprintf(stderr,
                 "b21r-vision capture: %s\n"
                 "usage: b21r-vision capture DEVICE|ppm:DIR OUT.ppm [--frames N] [--input K] [--std pal|ntsc]\n",
                 message);
    return kExitUsage;
}

bool parse_count(const char* text, uint32_t max, uint32_t* out) {
    char* end = nullptr;
    const unsigned long value = std::strtoul(text, &end, 10);
    if (end == text || *end != '\0' || value > max) return false;
    *out = static_cast<uint32_t>(value);
    return true;
}

// A JSON string body: quotes and backslashes escaped, control bytes dropped.
void print_json_string(const char* text) {
    std::putchar('"');
    for (const char* p = text; *p != '\0'; ++p) {
        if (*p == '"' || *p == '\\') std::putchar('\\');
        if (static_cast<unsigned char>(*p) >= 0x20) std::putchar(*p);
    }
    std::putchar('"');
}

bool write_ppm(const char* path) {
    size_t bytes = 0;
    const hal::pnm::Result encoded = hal::pnm::encode(
        hal::pnm::Format::p6_pixmap_raw, static_cast<uint32_t>(g_frame.width), static_cast<uint32_t>(g_frame.height),
        reinterpret_cast<const uint8_t*>(g_frame.pixels), static_cast<size_t>(g_frame.width) * 3u, g_file,
        sizeof g_file, &bytes);
    if (!encoded.ok()) {
        std::fprintf(stderr, "b21r-vision capture: %s\n", encoded.message);
        return false;
    }
    std::FILE* file = std::fopen(path, "wb");
    if (file == nullptr) {
        std::perror(path);
        return false;
    }
    const bool written = std::fwrite(g_file, 1, bytes, file) == bytes;
    return std::fclose(file) == 0 && written;
}

}  // namespace

int vision_capture(int argc, char** argv) {
    if (argc < 3) return usage("DEVICE and OUT.ppm are required");
    drv::camera::CameraDriverConfig config;
    const char* device = argv[1];
    const char* out_path = argv[2];
    if (std::strncmp(device, kPpmPrefix, sizeof kPpmPrefix - 1) == 0) {
        config.camera.device = device + sizeof kPpmPrefix - 1;
        config.camera.ppm_directory = true;
        config.camera.ppm_every_file = true;
    } else {
        config.camera.device = device;
    }
    uint32_t frames_wanted = kDefaultFrames;
    for (int i = 3; i < argc; ++i) {
        const bool has_value = i + 1 < argc;
        if (std::strcmp(argv[i], "--frames") == 0 && has_value) {
            if (!parse_count(argv[++i], kMaxFrames, &frames_wanted) || frames_wanted == 0)
                return usage("--frames takes a count from 1 to 100000");
        } else if (std::strcmp(argv[i], "--input") == 0 && has_value) {
            uint32_t input = 0;
            if (!parse_count(argv[++i], 255, &input)) return usage("--input takes an input number 0..255");
            config.camera.input = static_cast<int>(input);
        } else if (std::strcmp(argv[i], "--std") == 0 && has_value) {
            const char* standard = argv[++i];
            if (std::strcmp(standard, "pal") == 0) {
                config.camera.standard = hal::VideoStandard::pal;
            } else if (std::strcmp(standard, "ntsc") == 0) {
                config.camera.standard = hal::VideoStandard::ntsc;
            } else {
                return usage("--std takes pal or ntsc");
            }
        } else {
            std::fprintf(stderr, "b21r-vision capture: unknown or incomplete option '%s'\n", argv[i]);
            return usage("see the usage");
        }
    }

    const uint64_t start_us = hal::clock_now_us();
    const uint64_t deadline_us = start_us + kStartAllowance_us + kPerFrameAllowance_us * frames_wanted;
    g_driver.begin(config, start_us);
    g_driver.poll(start_us);
    bool opened = g_driver.state() == drv::camera::CameraState::ok;
    uint64_t now_us = start_us;
    // Bounded by the deadline; a lost device is given the driver's own
    // retries until then.
    while (opened && g_driver.generation() < frames_wanted && now_us < deadline_us) {
        hal::clock_sleep_until_us(now_us + kPollPeriod_us);
        now_us = hal::clock_now_us();
        g_driver.poll(now_us);
    }
    const drv::camera::CameraStats stats = g_driver.stats();
    const hal::CameraFormat format = g_driver.format();
    const bool got_frame = g_driver.generation() > 0;
    bool written = false;
    if (got_frame) {
        (void)g_driver.copy(&g_frame);
        written = write_ppm(out_path);
    }
    std::printf("{\"device\": ");
    print_json_string(device);
    if (opened) {
        std::printf(", \"format\": {\"width\": %u, \"height\": %u, \"bytes_per_line\": %u, \"pixel_format\": \"%s\"}",
                    format.width, format.height, format.bytes_per_line, hal::pixel_format_name(format.format));
    } else {
        std::printf(", \"format\": null");
    }
    const uint32_t errors = stats.open_failures + stats.hang_ups + stats.io_errors + stats.restart_failures +
                            stats.other_errors + stats.bad_frames + stats.hal.error_flagged;
    std::printf(", \"frames\": %u, \"dropped\": %u, \"errors\": %u, \"error_flagged\": %u, \"sequence_gaps\": %u"
                ", \"restarts\": %u, \"hang_ups\": %u, \"written\": %s, \"reason\": ",
                stats.frames, stats.hal.dropped, errors, stats.hal.error_flagged, stats.hal.sequence_gaps,
                stats.restarts, stats.hang_ups, written ? "true" : "false");
    print_json_string(g_driver.reason());
    std::printf("}\n");
    g_driver.end();
    if (!opened || !got_frame || !written) return kExitDeviceError;
    return kExitOk;
}
