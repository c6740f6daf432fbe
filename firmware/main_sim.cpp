// b21r-sim: the firmware linked with the simulation HAL. The simulated B21r
// (tools/sim) sits behind the serial port in-process, and the clock is
// virtual: the unchanged drivers and app run as fast as the CPU allows
// (../shared/CONTRACTS.md section 2). The last line of stdout is one JSON
// object with the result.
//
// What runs today: the rFLEX link to the simulated robot, the camera, the
// console, self-localization. Without --known-start the firmware localizes
// on the tapes as soon as the link and the camera are up, and the result
// line reports its error against the truth; with it the firmware is handed
// the true start pose. Then it navigates to the world's goal with the
// thesis' VFH controllers; the run ends at the goal, at a collision, at
// --max-time (a timeout), or at once as localization_failed.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdint>
#include <ctime>

#include <sys/mman.h>

#include "config_loader.hpp"
#include "firmware.hpp"
#include "hal/clock.hpp"
#include "hal/log_sink.hpp"
#include "hal/system.hpp"
#include "heap_guard.hpp"
#include "main_sim_outputs.hpp"
#include "recording.hpp"
#include "log/log.hpp"
#include "sim/robot_sim.hpp"
#include "sim/sim_camera_source.hpp"
#include "sim/tape_frame.hpp"
#include "sim/world.hpp"
#include "sim_device.hpp"
#include "sim_options.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDeviceError = 1;
constexpr int kExitUsageError = 2;

constexpr uint64_t kMicrosPerSecond = 1000000;

// The simulated robot behind the serial port, and the truth the result
// line reports (path length, clearance).
class SimulatedB21r final : public hal::sim::SimDevice {
public:
    bool init(const sim::World& world, const sim::SimConfig& config, char* error, size_t capacity) {
        if (!m_robot.init(world, config, error, capacity)) {
            return false;
        }
        m_last = m_robot.true_pose();
        return true;
    }
    void set_origin(uint64_t origin_us) { m_origin_us = origin_us; }
    void set_realtime(bool realtime) { m_realtime = realtime; }
    //! The camera whose next frame read is begun ahead (SimCameraSource::anticipate()).
    void set_camera(sim::SimCameraSource* camera) { m_camera = camera; }

    void host_to_device(const uint8_t* bytes, size_t length) override { m_robot.host_to_robot(bytes, length); }
    size_t device_to_host(uint8_t* dst, size_t max_bytes) override { return m_robot.robot_to_host(dst, max_bytes); }
    void advance_to(uint64_t now_us) override {
        const uint64_t sim_us = now_us > m_origin_us ? now_us - m_origin_us : 0;
        m_robot.advance_to(sim_us);
        if (m_camera != nullptr) {
            m_camera->anticipate();
        }
        const sim::Pose pose = m_robot.true_pose();
        m_path_m += std::hypot(pose.x_m - m_last.x_m, pose.y_m - m_last.y_m);
        m_last = pose;
        m_sim_us = sim_us;
        if (m_realtime) {
            pace_to_wall_clock();
        }
    }

    double time_s() const { return static_cast<double>(m_sim_us) / static_cast<double>(kMicrosPerSecond); }
    double path_m() const { return m_path_m; }
    const sim::RobotSim& robot() const { return m_robot; }

private:
    // With an operator at the console, virtual time follows the wall clock.
    void pace_to_wall_clock() {
        timespec now{};
        clock_gettime(CLOCK_MONOTONIC, &now);
        const uint64_t wall_us = static_cast<uint64_t>(now.tv_sec) * kMicrosPerSecond +
                                 static_cast<uint64_t>(now.tv_nsec) / 1000u;
        if (m_wall_origin_us == 0) {
            m_wall_origin_us = wall_us - m_sim_us;
        }
        const uint64_t target_us = m_wall_origin_us + m_sim_us;
        if (target_us > wall_us) {
            const uint64_t wait_us = target_us - wall_us;
            const timespec wait{static_cast<time_t>(wait_us / kMicrosPerSecond),
                                static_cast<long>((wait_us % kMicrosPerSecond) * 1000u)};
            nanosleep(&wait, nullptr);
        }
    }

    sim::RobotSim m_robot;
    sim::SimCameraSource* m_camera = nullptr;
    sim::Pose m_last{};
    uint64_t m_origin_us = 0;
    uint64_t m_sim_us = 0;
    uint64_t m_wall_origin_us = 0;
    double m_path_m = 0.0;
    bool m_realtime = false;
};

sim::World g_world;
SimulatedB21r g_robot;
sim::SimCameraSource g_camera;
fw::Firmware g_firmware;
fw::Parameters g_parameters;  // the thesis' defaults, then the --config file

// Checked before every cycle: starts the localization when the robot is
// ready, records its outcome against the truth, ends the run.
struct Mission {
    uint64_t end_us;
    bool wants_localization;
    bool navigation_started = false;
    bool arrived = false;
    bool collided = false;
    bool stuck = false;
    bool localization_started = false;
    bool localization_done = false;
    bool localization_failed = false;
    double x_err_cm = 0.0;
    double y_err_cm = 0.0;
    double theta_err_deg = 0.0;
    //! The firmware's stop reason when the run ended (the shut-down after
    //! the loop replaces it with its own).
    char end_reason[96] = "";

    //! Ends the run: keeps the firmware's reason of this moment.
    bool end() {
        (void)std::snprintf(end_reason, sizeof end_reason, "%s", g_firmware.stop_reason());
        return true;
    }

    static bool step(void* self) {
        auto& m = *static_cast<Mission*>(self);
        if (m.wants_localization && !m.localization_started && g_firmware.link().health() == drv::rflex::Health::ok &&
            g_firmware.camera().state() == drv::camera::CameraState::ok) {
            char why[128];
            m.localization_started = fw::recorded::localize(g_firmware, why, sizeof why);
        }
        if (m.localization_started && !m.localization_done && !m.localization_failed) {
            const auto state = g_firmware.localization().state();
            if (state == app::localization::LocalizationState::done) {
                m.localization_done = true;
                const sim::Pose truth = g_robot.robot().true_pose();
                const app::localization::Pose2 estimate = g_firmware.world_pose();
                m.x_err_cm = (estimate.x_m - truth.x_m) * 100.0;
                m.y_err_cm = (estimate.y_m - truth.y_m) * 100.0;
                m.theta_err_deg = app::localization::wrap_pi(estimate.theta_rad - truth.theta_rad) * 180.0 /
                                  3.14159265358979323846;
            } else if (state == app::localization::LocalizationState::failed) {
                m.localization_failed = true;
                return m.end();  // the robot stays stopped: nothing more to simulate
            }
        }
        // With a pose and the world's goal: navigate (thesis chapter 5).
        if (!m.navigation_started && g_world.has_goal && g_firmware.pose_known() &&
            g_firmware.state() != fw::MissionState::localizing &&
            g_firmware.link().health() == drv::rflex::Health::ok) {
            char why[128];
            fw::recorded::set_goal(g_firmware, g_world.goal_x_m, g_world.goal_y_m);
            m.navigation_started = fw::recorded::go(g_firmware, why, sizeof why);
        }
        if (g_robot.robot().collisions() > 0) {
            m.collided = true;
            return m.end();
        }
        if (m.navigation_started && g_firmware.state() == fw::MissionState::stopped && g_firmware.last_nav().stuck) {
            m.stuck = true;
            return m.end();
        }
        if (m.navigation_started && g_firmware.state() == fw::MissionState::arrived) {
            m.arrived = true;
            return m.end();
        }
        return hal::clock_now_us() >= m.end_us ? m.end() : false;
    }
};

const char* base_name(const char* path) {
    const char* slash = std::strrchr(path, '/');
    return slash != nullptr ? slash + 1 : path;
}

// JSON strings here are file names and fixed words; escape the two
// characters that could break the line.
void print_json_string(const char* text) {
    std::putchar('"');
    for (const char* c = text; *c != '\0'; ++c) {
        if (*c == '"' || *c == '\\') {
            std::putchar('\\');
        }
        std::putchar(*c);
    }
    std::putchar('"');
}

}  // namespace

// The static pools (.fw_static, linker/budget.ld.in) on a transparent huge
// page where the kernel offers them: b21r-sim runs are tens of
// milliseconds, and each 4 KB page of the pools a run first touches was a
// page fault of some 15 us on this machine (a virtual machine): the lab
// mission's faults fall from 173 to 53. The pools start on a 2 MB boundary
// (the Makefile's budget-sim.ld); the address space from their end to the
// next boundary is mapped too (zero pages, which the kernel joins to the
// pools' mapping), and the whole is marked for huge pages. This runs before
// the static constructors, the first to touch the pools. When the address
// space past the pools is taken, or a call fails, the pools keep their 4 KB
// pages. Nothing the firmware computes changes.
extern "C" char __fw_static_start[];  // linker/budget.ld.in
extern "C" char __fw_static_end[];

__attribute__((constructor(101))) void back_pools_with_huge_pages() {
    constexpr uintptr_t kHuge_bytes = uintptr_t{2} * 1024 * 1024;
    constexpr uintptr_t kPage_bytes = 4096;
    const uintptr_t start = reinterpret_cast<uintptr_t>(__fw_static_start);
    const uintptr_t end = reinterpret_cast<uintptr_t>(__fw_static_end);
    const uintptr_t first = (start + kHuge_bytes - 1) & ~(kHuge_bytes - 1);
    const uintptr_t last = (end + kHuge_bytes - 1) & ~(kHuge_bytes - 1);
    const uintptr_t mapped_end = (end + kPage_bytes - 1) & ~(kPage_bytes - 1);  // the pools' mapping ends here
    if (first >= end) {
        return;
    }
    if (mapped_end < last) {
        // Past the pools: free address space, or nothing is done.
        void* tail = mmap(reinterpret_cast<void*>(mapped_end), last - mapped_end, PROT_READ | PROT_WRITE,
                          MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED_NOREPLACE, -1, 0);
        if (tail == MAP_FAILED) {
            return;
        }
        if (tail != reinterpret_cast<void*>(mapped_end)) {  // a kernel without MAP_FIXED_NOREPLACE
            (void)munmap(tail, last - mapped_end);
            return;
        }
    }
    (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

int main(int argc, char** argv) {
    fw::SimOptions options;
    const fw::ParseResult parsed = fw::parse_sim_options(argc, argv, &options);
    if (parsed.outcome == fw::ParseOutcome::help) {
        std::fputs(fw::sim_usage(), stdout);
        return kExitOk;
    }
    if (parsed.outcome == fw::ParseOutcome::usage_error) {
        std::fprintf(stderr, "b21r-sim: %s\n", parsed.message);
        return kExitUsageError;
    }
    if (options.config_path != nullptr && !fw::load_config_file("b21r-sim", options.config_path, &g_parameters)) {
        return kExitUsageError;
    }
    sim::WorldError world_error{};
    if (!sim::load_world_file(options.world_path, &g_world, &world_error)) {
        std::fprintf(stderr, "b21r-sim: %s\n", world_error.message);
        return kExitUsageError;
    }
    // The tape frame's pose in the world: the configuration's, or the corner
    // where the world's red and green tapes meet (CONTRACTS section 2).
    if (!g_parameters.tape_frame.set) {
        sim::TapeFrame tape{};
        char why[160];
        if (sim::tape_frame_of(g_world, &tape, why, sizeof why)) {
            g_parameters.tape_frame = fw::TapeFramePose{tape.x_m, tape.y_m, tape.theta_rad, true};
        } else if (!options.known_start) {
            std::fprintf(stderr, "b21r-sim: %s: cannot localize: %s (set tape_frame.* in --config, or use --known-start)\n",
                         options.world_path, why);
            return kExitUsageError;
        }
    }
    sim::SimConfig config;
    config.seed = options.seed;
    char error[256] = {};
    if (!g_robot.init(g_world, config, error, sizeof error)) {
        std::fprintf(stderr, "b21r-sim: %s: %s\n", options.world_path, error);
        return kExitUsageError;
    }
    // --trace and --out: opened before anything runs, so a bad path costs nothing.
    if (!simout::open_outputs(simout::OutputOptions{options.world_path, options.trace_path, options.out_dir, options.seed,
                                                    options.method == fw::NavMethod::best ? "best" : "seed",
                                                    config.robot_radius_m},
                              &g_robot.robot())) {
        return kExitDeviceError;
    }

    hal::system_init();
    drv::log_reset();
    // The simulator's stderr carries warnings and errors; its stdout the result.
    drv::log_set_level(drv::LogLevel::warning);
    (void)hal::log_sink_open(nullptr, true);

    g_robot.set_origin(hal::clock_now_us());
    g_robot.set_realtime(options.console_stdio);
    hal::sim::attach_device(&g_robot);
    hal::sim::attach_clock_device(&g_robot);
    // The camera renders the world when the firmware needs vision: to
    // localize, or to steer by the blue obstacle bases.
    const bool camera_on = !options.known_start || options.sensors != fw::SimSensors::sonar;
    if (camera_on) {
        if (!g_camera.init(g_world, &g_robot.robot(), sim::SimCameraSourceConfig{}, error, sizeof error)) {
            std::fprintf(stderr, "b21r-sim: %s: camera: %s\n", options.world_path, error);
            return kExitUsageError;
        }
        hal::sim::attach_camera(&g_camera);
        if (options.render_threads > 1) {
            (void)g_camera.renderer().start_band_helper();  // false on a single CPU: one thread draws
        }
        g_robot.set_camera(&g_camera);
    }

    const fw::FirmwareSetup setup{"sim:rflex", options.console_stdio ? "stdio" : nullptr,
                                  camera_on ? fw::CameraKind::v4l2 : fw::CameraKind::none, "sim:camera",
                                  options.method == fw::NavMethod::best, options.sensors != fw::SimSensors::vision,
                                  options.sensors != fw::SimSensors::sonar};
    // --record: the firmware's side of the run, for b21r-replay (the truth
    // checks above and below are the simulator's and are not recorded).
    if (options.record_path != nullptr &&
        !fw::recorded::open_recording("b21r-sim", options.record_path, argc, argv, setup, g_parameters,
                                      drv::LogLevel::warning)) {
        return kExitDeviceError;
    }
    if (!fw::recorded::start(g_firmware, setup, g_parameters)) {
        (void)fw::recorded::close_recording("b21r-sim", options.record_path);
        return kExitDeviceError;
    }
    if (!simout::attach_outputs(&g_firmware)) {
        fw::recorded::shut_down(g_firmware);
        (void)fw::recorded::close_recording("b21r-sim", options.record_path);
        return kExitDeviceError;
    }
    Mission mission{hal::clock_now_us() + static_cast<uint64_t>(options.max_time_s * 1e6), !options.known_start};
    if (options.known_start) {
        fw::recorded::set_pose(g_firmware,
                               app::localization::Pose2{g_world.start.x_m, g_world.start.y_m, g_world.start.theta_rad});
    }

    // Count, do not abort: the zero-allocation claim is measured, not assumed.
    fw::heap_lock(fw::HeapLockMode::count_allocations);
    fw::recorded::run(g_firmware, Mission::step, &mission);
    const uint64_t allocations_after_init = fw::heap_stats().allocations_after_lock;
    fw::heap_unlock();
    const bool stopped_by_operator = g_firmware.quit_requested() || hal::stop_requested();
    const double time_s = g_robot.time_s();
    fw::recorded::shut_down(g_firmware);
    const bool recorded = fw::recorded::close_recording("b21r-sim", options.record_path);
    for (int attempt = 0; attempt < 100 && drv::log_pending_bytes() > 0; ++attempt) {
        (void)drv::log_flush(drv::kLogRing_bytes);
    }
    // The trace closed, the grids and the plots written (before the result
    // line, which stays the last line of stdout).
    const bool outputs_written = simout::finish_outputs(&g_firmware);

    const sim::RobotSim& robot = g_robot.robot();
    const bool localization_failed = !options.known_start && !mission.localization_done;
    const char* result = localization_failed ? "localization_failed"
                         : mission.collided  ? "collision"
                         : mission.arrived   ? "goal"
                         : mission.stuck     ? "stuck"
                                             : "timeout";
    // A timeout says what the firmware was stopped for, if it was.
    char timeout_note[128] = "--max-time reached";
    if (std::strcmp(mission.end_reason, "-") != 0) {
        (void)std::snprintf(timeout_note, sizeof timeout_note, "--max-time reached (stopped: %s)", mission.end_reason);
    }
    const char* note = localization_failed ? (mission.localization_started ? g_firmware.localization().reason()
                                                                           : "the link or the camera never came up")
                       : !g_world.has_goal ? "the world has no goal"
                       : mission.arrived   ? "arrived"
                       : mission.collided  ? "the body touched an obstacle"
                       : mission.stuck     ? mission.end_reason
                                           : timeout_note;
    if (stopped_by_operator) {
        note = "stopped by the operator";
    }
    // The true distance left to the goal when the run ended.
    char goal_distance[32] = "null";
    if (g_world.has_goal) {
        const sim::Pose end = robot.true_pose();
        (void)std::snprintf(goal_distance, sizeof goal_distance, "%.3f",
                            std::hypot(g_world.goal_x_m - end.x_m, g_world.goal_y_m - end.y_m));
    }
    char localization[160] = "null";
    if (mission.localization_done) {
        (void)std::snprintf(localization, sizeof localization,
                            "{\"x_err_cm\": %.2f, \"y_err_cm\": %.2f, \"theta_err_deg\": %.2f}", mission.x_err_cm,
                            mission.y_err_cm, mission.theta_err_deg);
    }
    const fw::LoopStats& stats = g_firmware.loop().loop_stats();
    std::printf("{\"world\": ");
    print_json_string(base_name(options.world_path));
    std::printf(", \"result\": \"%s\", \"time_s\": %.2f, \"path_m\": %.3f, \"min_clearance_m\": %.3f, "
                "\"collisions\": %lu, \"struck\": %lu, \"cycles\": %llu, \"overruns\": %lu, \"localization\": %s, "
                "\"heap_allocations_after_init\": %llu, \"goal_distance_m\": %s, \"note\": ",
                result, time_s, g_robot.path_m(), robot.min_clearance_m(),
                static_cast<unsigned long>(robot.collisions()), static_cast<unsigned long>(robot.struck()),
                static_cast<unsigned long long>(g_firmware.control_cycles()),
                static_cast<unsigned long>(stats.overruns), localization,
                static_cast<unsigned long long>(allocations_after_init), goal_distance);
    print_json_string(note);
    std::printf("}\n");
    hal::log_sink_close();
    return outputs_written && recorded ? kExitOk : kExitDeviceError;
}
