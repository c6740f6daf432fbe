// b21r-fw: the robot's firmware on the Linux HAL. Parses the command line,
// checks the configuration, opens the log, then hands over to fw::Firmware
// (the link, the console and the superloop), locks the heap and runs.
//
// Exit status (../shared/CONTRACTS.md section 2): 0 on success, 2 for a usage
// or configuration error, 1 for a device or system error.
#include <cstdio>

#include "config_loader.hpp"
#include "firmware.hpp"
#include "fw_options.hpp"
#include "hal/log_sink.hpp"
#include "hal/panic.hpp"
#include "hal/system.hpp"
#include "heap_guard.hpp"
#include "log/log.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDeviceError = 1;
constexpr int kExitUsageError = 2;

fw::Firmware g_firmware;
fw::Parameters g_parameters;  // the thesis' defaults, then the --config file

// On a panic the robot is told to stop and brake, straight on the wire.
void emergency_stop() { g_firmware.panic_stop(); }

}  // namespace

int main(int argc, char** argv) {
    fw::FwOptions options;
    const fw::ParseResult parsed = fw::parse_fw_options(argc, argv, &options);
    if (parsed.outcome == fw::ParseOutcome::help) {
        std::fputs(fw::fw_usage(), stdout);
        return kExitOk;
    }
    if (parsed.outcome == fw::ParseOutcome::usage_error) {
        std::fprintf(stderr, "b21r-fw: %s\n", parsed.message);
        return kExitUsageError;
    }
    if (options.config_path != nullptr && !fw::load_config_file("b21r-fw", options.config_path, &g_parameters)) {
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

    const fw::FirmwareSetup setup{options.serial_path, options.console, options.camera_kind, options.camera_path};
    if (!g_firmware.start(setup, g_parameters)) {
        return kExitDeviceError;
    }
    drv::log_printf(drv::LogLevel::info, "b21r-fw: link %s, console %s", options.serial_path, options.console);

    fw::heap_lock(fw::HeapLockMode::abort_on_allocation);
    g_firmware.run(nullptr, nullptr);
    fw::heap_unlock();  // exit handlers of the C library may allocate

    g_firmware.shut_down();
    const fw::LoopStats& stats = g_firmware.loop().loop_stats();
    drv::log_printf(drv::LogLevel::info, "stopped (%s): %llu cycles, %lu overruns, %llu missed ticks",
                    g_firmware.quit_requested() ? "quit" : "signal", static_cast<unsigned long long>(stats.cycles),
                    static_cast<unsigned long>(stats.overruns), static_cast<unsigned long long>(stats.missed_ticks));
    // At exit a short blocking drain of the log is acceptable.
    for (int attempt = 0; attempt < 100 && drv::log_pending_bytes() > 0; ++attempt) {
        (void)drv::log_flush(drv::kLogRing_bytes);
    }
    hal::log_sink_close();
    return kExitOk;
}
