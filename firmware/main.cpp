// b21r-fw: the composition root. The one file that knows every layer: it
// parses the command line, opens the devices through the HAL, builds the task
// table, locks the heap and runs the superloop until told to stop.
//
// Exit status (../shared/CONTRACTS.md section 2): 0 on success, 2 for a usage
// or configuration error, 1 for a device or system error.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "config_file.hpp"
#include "console/line_reader.hpp"
#include "console_commands.hpp"
#include "firmware_config.hpp"
#include "fw_options.hpp"
#include "hal/clock.hpp"
#include "hal/console.hpp"
#include "hal/log_sink.hpp"
#include "hal/panic.hpp"
#include "hal/serial.hpp"
#include "hal/static_memory.hpp"
#include "hal/system.hpp"
#include "heap_guard.hpp"
#include "log/log.hpp"
#include "superloop.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDeviceError = 1;
constexpr int kExitUsageError = 2;

// The largest config file read whole (the parameter table is a few hundred
// lines at most).
constexpr size_t kConfigFileMax_bytes = 64 * 1024;

enum class LinkState : unsigned char { up, down, };

struct Firmware {
    fw::FwOptions options;
    hal::SerialPort link;
    LinkState link_state;
    uint64_t link_rx_bytes;
    uint32_t link_hang_ups;
    uint32_t link_errors;
    uint32_t reopen_countdown_ticks;
    bool console_open;
    bool console_input_closed;
    bool quit_requested;
    drv::LineReader console_lines;
    fw::Superloop loop{fw::kBasePeriod_us};
};

// Static: the firmware object owns the buffers of every task.
Firmware g_firmware;
FW_STATIC uint8_t g_link_rx[fw::kLinkReadChunk_bytes];
FW_STATIC char g_console_reply[fw::kConsoleReply_bytes];
FW_STATIC char g_config_text[kConfigFileMax_bytes + 1];

const char* link_state_name(LinkState state) { return state == LinkState::up ? "ok" : "down"; }

// ---- tasks ----------------------------------------------------------------

void task_link(void* context) {
    auto& firmware = *static_cast<Firmware*>(context);
    if (firmware.link_state == LinkState::down) {
        if (firmware.reopen_countdown_ticks > 0) {
            --firmware.reopen_countdown_ticks;
            return;
        }
        const hal::OpenResult reopened =
            hal::serial_open(firmware.options.serial_path, hal::SerialConfig{}, &firmware.link);
        if (reopened.status != hal::Status::ok) {
            firmware.reopen_countdown_ticks = fw::kReopenInterval_ticks;
            return;
        }
        firmware.link_state = LinkState::up;
        drv::log_printf(drv::LogLevel::info, "link: %s reopened", firmware.options.serial_path);
    }
    const hal::IoResult r = hal::serial_read(firmware.link, g_link_rx, sizeof g_link_rx);
    switch (r.status) {
        case hal::Status::ok:
            // The rFLEX decoder (drivers/rflex) consumes these bytes.
            firmware.link_rx_bytes += r.bytes;
            break;
        case hal::Status::would_block: break;
        case hal::Status::hang_up:
        case hal::Status::error:
            if (r.status == hal::Status::hang_up) {
                ++firmware.link_hang_ups;
            } else {
                ++firmware.link_errors;
            }
            drv::log_printf(drv::LogLevel::warning, "link: %s %s (%s); reopening every second",
                            firmware.options.serial_path, r.status == hal::Status::hang_up ? "hung up" : "failed",
                            r.os_error != 0 ? hal::os_error_text(r.os_error) : "end of file");
            hal::serial_close(firmware.link);
            firmware.link = hal::kNoSerialPort;
            firmware.link_state = LinkState::down;
            firmware.reopen_countdown_ticks = fw::kReopenInterval_ticks;
            break;
    }
}

size_t format_status(void* context, char* out, size_t capacity) {
    const auto& firmware = *static_cast<const Firmware*>(context);
    const int n = std::snprintf(out, capacity, "state=idle link=%s link_rx_bytes=%llu reason=-",
                                link_state_name(firmware.link_state),
                                static_cast<unsigned long long>(firmware.link_rx_bytes));
    if (n < 0) {
        out[0] = '\0';
        return 0;
    }
    return static_cast<size_t>(n) < capacity ? static_cast<size_t>(n) : capacity - 1;
}

size_t format_stats(void* context, char* out, size_t capacity) {
    return static_cast<const Firmware*>(context)->loop.format_stats(out, capacity);
}

void request_quit(void* context) { static_cast<Firmware*>(context)->quit_requested = true; }

void console_reply(const char* text, size_t length) { (void)hal::console_write(text, length); }

void task_console(void* context) {
    auto& firmware = *static_cast<Firmware*>(context);
    hal::console_flush();
    if (!firmware.console_open || firmware.console_input_closed) {
        return;
    }
    char input[fw::kConsoleReadChunk_bytes];
    const hal::IoResult r = hal::console_read(input, sizeof input);
    if (r.status == hal::Status::hang_up) {
        firmware.console_input_closed = true;  // stdin ended: the robot carries on without a console
        drv::log_printf(drv::LogLevel::info, "console: input closed");
        return;
    }
    if (r.status != hal::Status::ok) {
        return;
    }
    const fw::ConsoleTarget target{format_status, format_stats, request_quit, &firmware};
    for (size_t i = 0; i < r.bytes; ++i) {
        const drv::LineReader::Event event = firmware.console_lines.feed(input[i]);
        if (event == drv::LineReader::Event::line) {
            const size_t length =
                fw::console_execute(target, firmware.console_lines.line(), g_console_reply, sizeof g_console_reply);
            console_reply(g_console_reply, length);
        } else if (event == drv::LineReader::Event::overflow) {
            static const char kTooLong[] = "error: line too long (over 160 characters), ignored\n";
            console_reply(kTooLong, sizeof kTooLong - 1);
        }
    }
}

void task_log(void*) { (void)drv::log_flush(fw::kLogFlushPerTick_bytes); }

void task_health(void* context) {
    auto& firmware = *static_cast<Firmware*>(context);
    const fw::LoopStats& stats = firmware.loop.loop_stats();
    drv::log_printf(drv::LogLevel::debug, "health: link=%s rx_bytes=%llu load=%lu permille max_cycle_us=%lu overruns=%lu missed=%llu",
                    link_state_name(firmware.link_state), static_cast<unsigned long long>(firmware.link_rx_bytes),
                    static_cast<unsigned long>(stats.mean_load_permille(firmware.loop.period_us())),
                    static_cast<unsigned long>(stats.max_cycle_us), static_cast<unsigned long>(stats.overruns),
                    static_cast<unsigned long long>(stats.missed_ticks));
    firmware.loop.reset_maxima();
}

bool should_stop(void* context) {
    const auto& firmware = *static_cast<const Firmware*>(context);
    return firmware.quit_requested || hal::stop_requested();
}

// ---- start-up -------------------------------------------------------------

// Reads and checks the config file; returns false after printing FILE:LINE.
bool load_config(const char* path) {
    std::FILE* file = std::fopen(path, "rb");
    if (file == nullptr) {
        std::fprintf(stderr, "b21r-fw: --config %s: cannot open: %s\n", path, std::strerror(errno));
        return false;
    }
    const size_t length = std::fread(g_config_text, 1, kConfigFileMax_bytes + 1, file);
    const bool read_failed = std::ferror(file) != 0;
    std::fclose(file);
    if (read_failed) {
        std::fprintf(stderr, "b21r-fw: --config %s: read error\n", path);
        return false;
    }
    if (length > kConfigFileMax_bytes) {
        std::fprintf(stderr, "b21r-fw: --config %s: larger than %lu bytes\n", path,
                     static_cast<unsigned long>(kConfigFileMax_bytes));
        return false;
    }
    const fw::ConfigError error = fw::parse_config_text(path, g_config_text, length);
    if (error.failed) {
        std::fprintf(stderr, "b21r-fw: %s\n", error.message);
        return false;
    }
    return true;
}

void build_task_table(Firmware& firmware) {
    // Budgets are what each task may take on the robot's PC before it is
    // worth an operator's attention; the 10 ms tick leaves room for all.
    firmware.loop.add_task({"link", 1, 0, 500, task_link, &firmware});
    firmware.loop.add_task({"console", 1, 0, 500, task_console, &firmware});
    firmware.loop.add_task({"log", 1, 0, 200, task_log, &firmware});
    firmware.loop.add_task({"health", fw::kTicksPerSecond, 0, 200, task_health, &firmware});
}

void emergency_stop() {
    // The rFLEX driver's zero-velocity-and-brake frame goes here with the
    // link (drivers/rflex); until then there is nothing to command.
}

void shut_down(Firmware& firmware) {
    fw::heap_unlock();  // exit handlers of the C library may allocate
    const fw::LoopStats& stats = firmware.loop.loop_stats();
    drv::log_printf(drv::LogLevel::info, "stopping (%s): %llu cycles, %lu overruns, %llu missed ticks",
                    firmware.quit_requested ? "quit" : "signal", static_cast<unsigned long long>(stats.cycles),
                    static_cast<unsigned long>(stats.overruns), static_cast<unsigned long long>(stats.missed_ticks));
    hal::console_flush();
    // Drain the log whole: at shutdown a short blocking flush is acceptable.
    for (int attempt = 0; attempt < 100 && drv::log_pending_bytes() > 0; ++attempt) {
        (void)drv::log_flush(drv::kLogRing_bytes);
    }
    hal::console_close();
    hal::serial_close(firmware.link);
    hal::log_sink_close();
}

}  // namespace

int main(int argc, char** argv) {
    Firmware& firmware = g_firmware;
    const fw::ParseResult parsed = fw::parse_fw_options(argc, argv, &firmware.options);
    if (parsed.outcome == fw::ParseOutcome::help) {
        std::fputs(fw::fw_usage(), stdout);
        return kExitOk;
    }
    if (parsed.outcome == fw::ParseOutcome::usage_error) {
        std::fprintf(stderr, "b21r-fw: %s\n", parsed.message);
        return kExitUsageError;
    }
    const fw::FwOptions& options = firmware.options;
    if (options.config_path != nullptr && !load_config(options.config_path)) {
        return kExitUsageError;
    }

    hal::system_init();
    hal::panic_set_emergency_hook(emergency_stop);
    drv::log_reset();
    drv::log_set_level(drv::LogLevel::info);
    const hal::OpenResult log_opened = hal::log_sink_open(options.log_path, true);
    if (log_opened.status != hal::Status::ok) {
        std::fprintf(stderr, "b21r-fw: cannot open log file %s: %s\n", options.log_path,
                     hal::os_error_text(log_opened.os_error));
        return kExitDeviceError;
    }

    firmware.link = hal::kNoSerialPort;
    const hal::OpenResult link_opened = hal::serial_open(options.serial_path, hal::SerialConfig{}, &firmware.link);
    if (link_opened.status != hal::Status::ok) {
        std::fprintf(stderr, "b21r-fw: cannot open serial device %s: %s\n", options.serial_path,
                     hal::os_error_text(link_opened.os_error));
        return kExitDeviceError;
    }
    firmware.link_state = LinkState::up;

    const hal::OpenResult console_opened = hal::console_open(options.console);
    if (console_opened.status != hal::Status::ok) {
        std::fprintf(stderr, "b21r-fw: cannot open console %s: %s\n", options.console,
                     hal::os_error_text(console_opened.os_error));
        hal::serial_close(firmware.link);
        return kExitDeviceError;
    }
    firmware.console_open = true;

    switch (options.camera_kind) {
        case fw::CameraKind::none: drv::log_printf(drv::LogLevel::info, "camera: none; running without vision"); break;
        case fw::CameraKind::v4l2:
        case fw::CameraKind::ppm_dir:
            // Capture arrives with the vision issue; a missing camera never
            // stops the firmware, so it carries on without vision.
            drv::log_printf(drv::LogLevel::warning, "camera: %s%s: capture not in this build; running without vision",
                            options.camera_kind == fw::CameraKind::ppm_dir ? "ppm:" : "", options.camera_path);
            break;
    }
    drv::log_printf(drv::LogLevel::info, "b21r-fw: link %s, console %s, period %lu us", options.serial_path,
                    options.console, static_cast<unsigned long>(fw::kBasePeriod_us));

    build_task_table(firmware);
    fw::heap_lock(fw::HeapLockMode::abort_on_allocation);
    firmware.loop.run(should_stop, &firmware);
    shut_down(firmware);
    return kExitOk;
}
