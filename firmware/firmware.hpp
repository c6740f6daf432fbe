//! \file firmware.hpp
//! The firmware itself, independent of which HAL it is linked with: the
//! rFLEX link, the console, the log and health reporting, their task table,
//! and the safety rules for motion. b21r-fw (firmware/main.cpp, Linux HAL)
//! and b21r-sim (firmware/main_sim.cpp, simulation HAL) both run it.
//!
//! One static instance; every buffer inside it or in FW_STATIC pools.
#pragma once

#include <cstddef>
#include <cstdint>

#include "camera/camera_driver.hpp"
#include "console/line_reader.hpp"
#include "localization/self_localization.hpp"
#include "localization/tape_finder.hpp"
#include "nav/methods.hpp"
#include "nav/navigator.hpp"
#include "fw_options.hpp"
#include "hal/serial.hpp"
#include "parameters.hpp"
#include "rflex/rflex_link.hpp"
#include "superloop.hpp"
#include "telemetry.hpp"

namespace fw {

struct ConsoleTarget;

//! What the firmware is doing, as `status` reports it.
enum class MissionState : unsigned char {
    idle,      //!< waiting for a command
    driving,     //!< manual drive (console `drive V OMEGA`)
    localizing,  //!< revolving to find the tapes, then fixing the pose (thesis chapter 4)
    navigating,  //!< driving to the goal with the VFH controllers (thesis chapter 5)
    arrived,     //!< at the goal (within the law's stop radius)
    stopped,   //!< stopped by a command, a bump, a stale link or a fault; `reason` says which
};

const char* mission_state_name(MissionState state);

//! The project's best measured navigation and its parts (app/nav/methods.hpp).
using app::nav::apply_best_method;
using app::nav::apply_planner;
using app::nav::apply_safety;
using app::nav::apply_sonar_model;

struct FirmwareSetup {
    const char* serial_path;  //!< the rFLEX link
    const char* console;      //!< "stdio", a tty path, or nullptr for no console
    CameraKind camera_kind;
    const char* camera_path;
    //! false: the thesis' navigation exactly as written (b21r-sim --method
    //! seed); true: the project's best measured configuration (see start()).
    bool best_method = true;
    //! Which sensors steer (b21r-sim --sensors): a sensor that does not
    //! steer feeds no VFH controller and no plan. The camera still serves
    //! localization when it does not steer.
    bool sonar_steers = true;
    bool vision_steers = true;
};

class Firmware {
public:
    Firmware();

    //! Opens the link and the console and builds the task table, with the
    //! given parameters (defaults, or a --config file applied to them). On
    //! failure prints "b21r-fw: ..." naming the device and the system's
    //! reason and returns false (exit status 1).
    bool start(const FirmwareSetup& setup, const Parameters& parameters);

    //! Runs the superloop until `quit`, a stop signal, or `extra_stop`.
    void run(bool (*extra_stop)(void* context), void* context);

    //! Stops the robot, brakes, runs the rFLEX shut-down sequence (bounded
    //! time) and closes the devices.
    void shut_down();

    const Superloop& loop() const { return m_loop; }
    //! Runs of the 10 Hz control task: the "cycles" of a simulated run.
    uint64_t control_cycles() const { return m_loop.task_stats(kControlTask).runs; }
    const drv::rflex::RflexLink& link() const { return m_link; }
    const drv::camera::CameraDriver& camera() const { return m_camera; }
    MissionState state() const { return m_state; }
    const char* stop_reason() const { return m_reason; }
    bool quit_requested() const { return m_quit_requested; }

    //! The manual-drive command (the console's `drive`): refused with a reason
    //! (written into `why`) when the link is not ok or the robot is stopped by
    //! a bump. Returns true when accepted.
    bool drive(double v_mps, double omega_radps, char* why, size_t why_capacity);
    void stop(const char* reason);
    //! Zero velocity and the brake, latched until release().
    void estop(const char* reason);
    //! Clears a latched emergency stop and releases the brake.
    void release();
    //! For the panic hook: zero velocity and the brake written to the port
    //! at once, bypassing the link's pacing. Allocates nothing.
    void panic_stop();

    //! The console's status line (key=value pairs, no newline).
    size_t format_status(char* out, size_t capacity) const;

    //! Starts self-localization (the console's `localize`): refused with the
    //! reason when the link is not ok or the camera delivers nothing.
    bool localize(char* why, size_t why_capacity);
    //! Tells the robot where it is (the console's `pose X Y THETA`, an
    //! operator's initial pose; b21r-sim --known-start).
    void set_pose(const app::localization::Pose2& world_pose);
    //! Whether the firmware knows its pose in the world, and that pose now
    //! (the fix carried by odometry, eq. 4.8).
    bool pose_known() const { return m_pose_known; }
    app::localization::Pose2 world_pose() const;
    const app::localization::SelfLocalization& localization() const { return m_localization; }
    //! The pipeline's result of the last fix attempt.
    const app::localization::TapeFinderResult& last_fix() const { return m_last_fix; }

    //! The console's `goal X Y` (world metres) and `go` (needs a pose and a
    //! goal, an ok link; refused with the reason otherwise).
    void set_goal(double x_m, double y_m);
    bool go(char* why, size_t why_capacity);
    bool goal_set() const { return m_goal_set; }
    //! The navigator's output of the last control cycle.
    const app::nav::NavOutput& last_nav() const { return m_last_nav; }

    const Parameters& parameters() const { return m_parameters; }
    //! The console's `set`: live parameters only, range-checked.
    bool set_parameter(const char* key, const char* value, char* why, size_t why_capacity);

    // ---- Telemetry and the grids (firmware_telemetry.cpp, README "Telemetry") ----
    //! Opens the telemetry file and starts recording (b21r-fw --telemetry,
    //! b21r-sim --out): appended to, or emptied first when `truncate`. False
    //! with the system's reason in `why`.
    bool start_telemetry(const char* path, bool truncate, char* why, size_t why_capacity);
    //! The console's `log on [FILE]` and `log off`. `text` gets the reply's
    //! detail, or the reason when refused (false).
    bool telemetry_command(bool on, const char* path, char* text, size_t capacity);
    //! The console's `grid save FILE` (grid_export.hpp). `text` gets the
    //! files written, or the reason when it failed (false).
    bool save_grids(const char* file, char* text, size_t capacity);
    struct TelemetryCounters {
        bool file_open;
        bool recording;
        uint32_t rows;           //!< rows queued since start
        uint32_t lines_dropped;  //!< rows and events lost to a full ring
        uint64_t bytes_written;
        size_t pending_bytes;
    };
    TelemetryCounters telemetry_counters() const;
    //! Called after every control cycle with its record (b21r-sim --trace).
    void set_cycle_observer(TelemetryObserver observer, void* context);
    const TelemetryRecord& last_record() const { return m_telemetry.last; }
    //! At shut-down: notes the end, drains what is queued (bounded) and
    //! closes the file. Called by shut_down().
    void finish_telemetry();
    //! The navigator (its grids, for `grid save` and b21r-sim --out).
    app::nav::Navigator& navigator();

private:
    //! Whether the link lets a command move the robot (healthy, no emergency
    //! stop latched); when not, why not into `why`.
    bool link_allows_motion(char* why, size_t why_capacity) const;
    static constexpr size_t kControlTask = 1;  //!< its row in the task table (start())
    static void task_link(void* self);
    static void task_camera(void* self);
    static void task_control(void* self);
    static void task_console(void* self);
    static void task_log(void* self);
    static void task_health(void* self);
    static void task_telemetry(void* self);
    void record_cycle(bool navigated);
    void watch_telemetry_events();
    void telemetry_event(const char* kind, const char* text);
    void drain_telemetry(size_t max_bytes);
    void attach_telemetry_commands(ConsoleTarget* target);

    void handle_console_line(const char* line);
    void enforce_safety();
    void step_localization(uint64_t now_us);
    const app::vision::FrameImage* fresh_frame();
    void step_navigation(uint64_t now_us);

    FirmwareSetup m_setup;
    Parameters m_parameters;
    Superloop m_loop;
    drv::rflex::RflexLink m_link;
    drv::rflex::SonarPoseCache m_sonar_poses;  // of m_link's model: reset with it
    //! Default-initialized (not in the constructor's list): its members
    //! carry their own initializers, and its 57.6 KB frame is written before
    //! it is read; value-initialization zeroed it at every start, faulting 14
    //! pages that a run without the camera never touches.
    drv::camera::CameraDriver m_camera;
    drv::camera::CameraState m_last_camera_state;
    hal::SerialPort m_port;
    bool m_console_open;
    bool m_console_input_closed;
    bool m_quit_requested;
    drv::LineReader m_console_lines;
    MissionState m_state;
    char m_reason[96];  // room for "bump: " and the link's 64-character stop reason
    double m_drive_v_mps;
    double m_drive_omega_radps;
    drv::rflex::Health m_last_health;
    uint32_t m_reopen_countdown_ticks;
    app::localization::SelfLocalization m_localization;
    app::localization::TapeFinderResult m_last_fix;
    uint32_t m_seen_frame_generation;
    bool m_pose_known;
    app::localization::Pose2 m_world_at_fix;
    app::localization::Pose2 m_odometry_at_fix;
    bool m_goal_set;
    app::nav::Point2 m_goal;
    app::nav::NavOutput m_last_nav;
    uint64_t m_last_nav_us;
    TelemetryControl m_telemetry;
};

}  // namespace fw
