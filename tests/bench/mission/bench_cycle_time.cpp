// The superloop's worst-case cycle time with vision at 30 frames a second
// (issue 7's target: under 1 % of the 100 ms control period over 10,000
// control cycles).
//
// The real firmware (fw::Firmware: every task of the table, the rFLEX driver,
// the camera driver, localization, both VFH controllers) runs on the
// simulation HAL as in b21r-sim: the lab world, the camera taking 30 frames a
// second of virtual time (the firmware reads the newest at each control
// cycle; only those are rendered), the mission localizing on the tapes and
// then driving between the world's goal and its start for as long as the
// benchmark lasts.
// Busy time is the host's time from one cycle's start to the next minus what
// the simulation itself costs (the robot's physics and the camera's
// rendering, which on the robot are the world and the framegrabber): the
// firmware's work per cycle, as it would be on the robot's PC.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sys/resource.h>
#include <time.h>
#include <vector>

#include "bench/bench.hpp"
#include "firmware.hpp"
#include "heap_guard.hpp"
#include "hal/clock.hpp"
#include "hal/log_sink.hpp"
#include "hal/system.hpp"
#include "log/log.hpp"
#include "sim/robot_sim.hpp"
#include "sim/sim_camera_source.hpp"
#include "sim/tape_frame.hpp"
#include "sim/world.hpp"
#include "sim_device.hpp"

namespace {

using Clock = std::chrono::steady_clock;

constexpr uint64_t kControlCycles = 10000;  // 1000 s of virtual time
constexpr double kControlPeriod_us = 100000.0;
constexpr double kTickPeriod_us = 10000.0;

// A cycle during which this thread lost the CPU (another process ran, or
// the hypervisor took the virtual CPU) was measured with someone else's time
// in it: the machine is shared. Such a cycle is "disturbed" when the thread
// was switched out involuntarily, or its CPU time fell short of the wall time
// by more than kDisturbed_ns; the worst cycle is reported with and without them.
constexpr int64_t kDisturbed_ns = 50000;

long preemptions() {
    rusage usage{};
    (void)getrusage(RUSAGE_THREAD, &usage);
    return usage.ru_nivcsw;
}

int64_t thread_cpu_ns() {
    timespec ts{};
    (void)clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

int64_t host_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// Host time spent inside the simulation since the last look.
int64_t g_simulation_ns = 0;

// The simulated robot behind the serial port, its cost kept apart.
class TimedRobot final : public hal::sim::SimDevice {
public:
    sim::RobotSim robot;
    uint64_t origin_us = 0;

    void host_to_device(const uint8_t* bytes, size_t length) override {
        const int64_t t0 = host_ns();
        robot.host_to_robot(bytes, length);
        g_simulation_ns += host_ns() - t0;
    }
    size_t device_to_host(uint8_t* dst, size_t max_bytes) override {
        const int64_t t0 = host_ns();
        const size_t n = robot.robot_to_host(dst, max_bytes);
        g_simulation_ns += host_ns() - t0;
        return n;
    }
    void advance_to(uint64_t now_us) override {
        const int64_t t0 = host_ns();
        robot.advance_to(now_us > origin_us ? now_us - origin_us : 0);
        g_simulation_ns += host_ns() - t0;
    }
};

// The simulated camera, its rendering kept apart likewise.
class TimedCamera final : public hal::sim::SimCamera {
public:
    sim::SimCameraSource source;
    bool capture(uint64_t now_us, int slot, uint8_t* rgb, size_t bytes) override {
        const int64_t t0 = host_ns();
        const bool ok = source.capture(now_us, slot, rgb, bytes);
        g_simulation_ns += host_ns() - t0;
        return ok;
    }
    bool develop(int slot, uint8_t* rgb, size_t bytes) override {
        const int64_t t0 = host_ns();
        const bool ok = source.develop(slot, rgb, bytes);
        g_simulation_ns += host_ns() - t0;
        return ok;
    }
};

sim::World g_world;
TimedRobot g_robot;
TimedCamera g_camera;
fw::Firmware g_firmware;

// The operator's part, checked before every cycle: localize once the link
// and the camera are up, then shuttle between the goal and the start. Each
// call also closes the previous cycle's measurement.
struct Driver {
    std::vector<uint32_t> busy_ns;          // every undisturbed cycle
    std::vector<uint32_t> control_busy_ns;  // those that ran the control task
    uint32_t raw_worst_ns = 0;              // of every cycle, disturbed or not
    uint32_t cycles = 0;
    uint32_t disturbed_cycles = 0;
    long last_preemptions = 0;
    int64_t last_cpu_ns = 0;
    int64_t last_ns = 0;
    uint64_t last_control_runs = 0;
    bool localizing = false;
    bool localization_failed = false;
    bool at_start_next = false;  // the next goal is the start (else the world's goal)
    uint32_t trips = 0;
    uint32_t refused = 0;
    // The worst undisturbed cycle, and where it fell: the mission's state
    // then, and its virtual time.
    uint32_t worst_ns = 0;
    uint32_t worst_control_ns = 0;
    fw::MissionState worst_state = fw::MissionState::idle;
    double worst_at_s = 0.0;
    fw::MissionState state_before = fw::MissionState::idle;

    static bool step(void* self) {
        auto& d = *static_cast<Driver*>(self);
        const int64_t now_ns = host_ns();
        const int64_t cpu_ns = thread_cpu_ns();
        if (d.last_ns != 0) {
            const int64_t busy = now_ns - d.last_ns - g_simulation_ns;
            const auto sample = static_cast<uint32_t>(std::max<int64_t>(busy, 0));
            const bool control = g_firmware.control_cycles() != d.last_control_runs;
            const bool disturbed = preemptions() != d.last_preemptions ||
                                   (now_ns - d.last_ns) - (cpu_ns - d.last_cpu_ns) > kDisturbed_ns;
            ++d.cycles;
            d.raw_worst_ns = std::max(d.raw_worst_ns, sample);
            if (disturbed) {
                ++d.disturbed_cycles;
            } else {
                d.busy_ns.push_back(sample);
                if (control) {
                    d.control_busy_ns.push_back(sample);
                }
                if (sample > d.worst_ns) {
                    d.worst_ns = sample;
                    d.worst_state = d.state_before;
                    d.worst_at_s = static_cast<double>(hal::clock_now_us() - g_robot.origin_us) / 1e6;
                }
                if (control && sample > d.worst_control_ns) {
                    d.worst_control_ns = sample;
                }
            }
        }
        d.last_control_runs = g_firmware.control_cycles();
        if (g_firmware.control_cycles() >= kControlCycles) {
            return true;
        }
        d.operate();
        d.state_before = g_firmware.state();
        g_simulation_ns = 0;
        d.last_preemptions = preemptions();
        d.last_cpu_ns = thread_cpu_ns();
        d.last_ns = host_ns();  // the operator's own work is not the firmware's
        return false;
    }

    void operate() {
        char why[128];
        const bool link_ok = g_firmware.link().health() == drv::rflex::Health::ok;
        if (!g_firmware.pose_known() && !localizing && !localization_failed && link_ok &&
            g_firmware.camera().state() == drv::camera::CameraState::ok) {
            localizing = g_firmware.localize(why, sizeof why);
            return;
        }
        if (localizing && g_firmware.state() != fw::MissionState::localizing) {
            localizing = false;
            if (!g_firmware.pose_known()) {
                // Keep measuring the navigation regardless, from the true pose.
                localization_failed = true;
                g_firmware.set_pose(app::localization::Pose2{g_world.start.x_m, g_world.start.y_m,
                                                             g_world.start.theta_rad});
            }
        }
        const fw::MissionState state = g_firmware.state();
        if (g_firmware.pose_known() && link_ok && state != fw::MissionState::localizing &&
            state != fw::MissionState::navigating) {
            if (state == fw::MissionState::arrived) {
                ++trips;
                at_start_next = !at_start_next;
            }
            if (g_firmware.state() == fw::MissionState::stopped) {
                at_start_next = !at_start_next;  // stuck or bumped: try the other way
            }
            if (at_start_next) {
                g_firmware.set_goal(g_world.start.x_m, g_world.start.y_m);
            } else {
                g_firmware.set_goal(g_world.goal_x_m, g_world.goal_y_m);
            }
            if (!g_firmware.go(why, sizeof why)) {
                ++refused;
            }
        }
    }
};

double percentile_us(std::vector<uint32_t> samples, double fraction) {
    if (samples.empty()) return 0.0;
    const size_t k = std::min(samples.size() - 1, static_cast<size_t>(fraction * static_cast<double>(samples.size())));
    std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(k), samples.end());
    return samples[k] / 1000.0;
}

void bench_cycle_time() {
    sim::WorldError world_error{};
    if (!sim::load_world_file("tools/worlds/lab.world", &g_world, &world_error)) {
        std::fprintf(stderr, "bench mission: %s\n", world_error.message);
        return;
    }
    fw::Parameters parameters;
    sim::TapeFrame tape{};
    char error[256] = {};
    if (!sim::tape_frame_of(g_world, &tape, error, sizeof error)) {
        std::fprintf(stderr, "bench mission: lab.world: %s\n", error);
        return;
    }
    parameters.tape_frame = fw::TapeFramePose{tape.x_m, tape.y_m, tape.theta_rad, true};
    if (!g_robot.robot.init(g_world, sim::SimConfig{}, error, sizeof error) ||
        !g_camera.source.init(g_world, &g_robot.robot, sim::SimCameraSourceConfig{}, error, sizeof error)) {
        std::fprintf(stderr, "bench mission: %s\n", error);
        return;
    }
    hal::system_init();  // Ctrl-C ends the run as it ends b21r-sim's
    drv::log_reset();
    drv::log_set_level(drv::LogLevel::error);  // the log task still runs; stderr stays quiet
    (void)hal::log_sink_open(nullptr, true);
    g_robot.origin_us = hal::clock_now_us();
    hal::sim::attach_device(&g_robot);
    hal::sim::attach_clock_device(&g_robot);
    hal::sim::attach_camera(&g_camera);
    hal::sim::set_camera_fps(30);

    fw::FirmwareSetup setup{};
    setup.serial_path = "sim:rflex";
    setup.console = nullptr;
    setup.camera_kind = fw::CameraKind::v4l2;
    setup.camera_path = "sim:camera";
    if (!g_firmware.start(setup, parameters)) {
        return;
    }
    static Driver driver;
    driver.busy_ns.reserve(kControlCycles * 10 + 16);
    driver.control_busy_ns.reserve(kControlCycles + 16);
    const auto wall_start = Clock::now();
    // Counted, as b21r-sim counts them: the firmware and this driver (its
    // sample buffers reserved above) allocate nothing while the loop runs.
    fw::heap_lock(fw::HeapLockMode::count_allocations);
    g_firmware.run(Driver::step, &driver);
    const uint64_t allocations = fw::heap_stats().allocations_after_lock;
    fw::heap_unlock();
    const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    g_firmware.shut_down();

    const double raw_max_us = driver.raw_worst_ns / 1000.0;
    const double max_us = driver.worst_ns / 1000.0;
    char note[192];
    std::snprintf(note, sizeof note, "(%s at %.1f s; %u cycles of 10 ms, %u disturbed left out; %zu control cycles)",
                  fw::mission_state_name(driver.worst_state), driver.worst_at_s, driver.cycles,
                  driver.disturbed_cycles, driver.control_busy_ns.size());
    bench::report("cycle busy time, worst (us)", max_us, "us", -1.0, note);
    bench::report("worst cycle / 100 ms control period (%)", 100.0 * max_us / kControlPeriod_us, "%", 1.0);
    bench::report("worst cycle / 10 ms base tick (%)", 100.0 * max_us / kTickPeriod_us, "%");
    bench::report("cycle busy time, median (us)", percentile_us(driver.busy_ns, 0.5), "us");
    bench::report("cycle busy time, 99.9th percentile (us)", percentile_us(driver.busy_ns, 0.999), "us");
    bench::report("control cycle busy time, worst (us)", driver.worst_control_ns / 1000.0, "us");
    bench::report("control cycle busy time, median (us)", percentile_us(driver.control_busy_ns, 0.5), "us");
    std::snprintf(note, sizeof note, "(%u trips between goal and start, %u frames taken, %u rendered%s)", driver.trips,
                  g_camera.source.frames_captured(), g_camera.source.frames_rendered(),
                  driver.localization_failed ? "; localization failed" : "");
    bench::report("cycle busy time, worst with disturbed cycles (us)", raw_max_us, "us", -1.0, note);
    bench::report("heap allocations in the 10,000 control cycles", static_cast<double>(allocations), "allocs", 0.0);
    const double virtual_s = static_cast<double>(kControlCycles) * kControlPeriod_us / 1e6;
    std::snprintf(note, sizeof note, "(this run: %.0f s virtual in %.1f s, simulation and camera included)", virtual_s,
                  wall_s);
    bench::report("this run's speed, x real time", virtual_s / wall_s, "x", -1.0, note);
}

}  // namespace

B21R_BENCHMARK("mission/cycle_time", bench_cycle_time);
