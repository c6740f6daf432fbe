// The firmware: see firmware.hpp.
#include "firmware.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "console_commands.hpp"
#include "firmware_config.hpp"
#include "hal/clock.hpp"
#include "hal/console.hpp"
#include "hal/static_memory.hpp"
#include "hal/system.hpp"
#include "log/log.hpp"
#include "vision/camera_model.hpp"

namespace fw {
namespace {

using drv::rflex::Health;

FW_STATIC char g_console_reply[kConsoleReply_bytes];
// The localization pipeline's buffers (about 0.9 MB: Xia's workspace, the
// Hough accumulator, the top-view table).
FW_STATIC app::localization::TapeFinder g_tape_finder;
// The two VFH controllers and their grids (about 64 KB), and the blue
// obstacle-base pipeline's buffers: the mask and the frame's floor points
// (capped: the vision grid needs more than 5 points in a 10 cm cell, so a few
// thousand points are plenty).
FW_STATIC app::nav::Navigator g_navigator;
FW_STATIC app::vision::FrameMask g_blue_mask;
constexpr int kMaxBluePoints = 4096;
FW_STATIC app::vision::HoughPoint g_blue_cells[kMaxBluePoints];
FW_STATIC app::nav::FloorPoint g_blue_points[kMaxBluePoints];
// The blue cells' points in the robot frame (the camera's parameters are read at start-up only).
FW_STATIC app::vision::CellFloorTable g_cell_floor;

// Shut-down: the rFLEX sequence is 8 frames at one per 10 ms tick; 1.5 s
// covers it with the link's own 1 s timeout inside.
constexpr uint32_t kShutdownTicks = 150;

// Manual drive limits (the console's `drive`): the B21r's drive tops out
// around 1 m/s; the rotation limit is the link's (a quarter turn a second).
constexpr double kMaxDriveV_mps = 1.0;
constexpr double kMaxDriveOmega_radps = 1.5707963267948966;

constexpr double kRadToDeg = 57.29577951308232;

void set_text(char* dst, size_t capacity, const char* text) { (void)std::snprintf(dst, capacity, "%s", text); }

// `link` in status is "ok" or "stale" (CONTRACTS section 5); anything not ok
// counts as stale to an operator: the robot will not move.
const char* contract_link_word(Health health) { return health == Health::ok ? "ok" : "stale"; }

}  // namespace

const char* mission_state_name(MissionState state) {
    switch (state) {
        case MissionState::idle: return "idle";
        case MissionState::driving: return "driving";
        case MissionState::localizing: return "localizing";
        case MissionState::navigating: return "navigating";
        case MissionState::arrived: return "arrived";
        case MissionState::stopped: return "stopped";
    }
    return "unknown";
}

Firmware::Firmware()
    : m_setup{},
      m_parameters{},
      m_loop(kBasePeriod_us),
      m_link(drv::rflex::LinkConfig{}),
      m_sonar_poses(),
      m_last_camera_state(drv::camera::CameraState::off),
      m_port(hal::kNoSerialPort),
      m_console_open(false),
      m_console_input_closed(false),
      m_quit_requested(false),
      m_console_lines(),
      m_state(MissionState::idle),
      m_reason{'-', '\0'},
      m_drive_v_mps(0.0),
      m_drive_omega_radps(0.0),
      m_last_health(Health::initializing),
      m_reopen_countdown_ticks(0),
      m_localization(),
      m_last_fix{},
      m_seen_frame_generation(0),
      m_pose_known(false),
      m_world_at_fix{0.0, 0.0, 0.0},
      m_odometry_at_fix{0.0, 0.0, 0.0},
      m_goal_set(false),
      m_goal{0.0, 0.0},
      m_last_nav{},
      m_last_nav_us(0),
      m_telemetry{} {}

bool Firmware::start(const FirmwareSetup& setup, const Parameters& parameters) {
    m_setup = setup;
    m_parameters = parameters;
    m_link = drv::rflex::RflexLink(parameters.rflex);
    m_sonar_poses.reset();
    const hal::OpenResult link_opened = hal::serial_open(setup.serial_path, hal::SerialConfig{}, &m_port);
    if (link_opened.status != hal::Status::ok) {
        std::fprintf(stderr, "b21r-fw: cannot open serial device %s: %s\n", setup.serial_path,
                     hal::os_error_text(link_opened.os_error));
        return false;
    }
    if (setup.console != nullptr) {
        const hal::OpenResult console_opened = hal::console_open(setup.console);
        if (console_opened.status != hal::Status::ok) {
            std::fprintf(stderr, "b21r-fw: cannot open console %s: %s\n", setup.console,
                         hal::os_error_text(console_opened.os_error));
            hal::serial_close(m_port);
            return false;
        }
        m_console_open = true;
    }
    m_link.begin(m_port, hal::clock_now_us());

    // A missing or failing camera never stops the firmware: the driver
    // retries with back-off and the firmware runs without vision meanwhile.
    drv::camera::CameraDriverConfig camera_config;
    camera_config.enabled = setup.camera_kind != CameraKind::none;
    camera_config.camera.device = setup.camera_path != nullptr ? setup.camera_path : "";
    camera_config.camera.ppm_directory = setup.camera_kind == CameraKind::ppm_dir;
    m_camera.begin(camera_config, hal::clock_now_us());
    if (!camera_config.enabled) {
        drv::log_printf(drv::LogLevel::info, "camera: none; running without vision");
    }
    app::localization::TapeFinderConfig finder_config;
    finder_config.camera = parameters.camera;
    // Without a camera no frame ever comes: the top-view table is not built.
    const auto top_view = camera_config.enabled ? app::localization::TapeFinder::TopView::build
                                                : app::localization::TapeFinder::TopView::skip;
    if (!g_tape_finder.configure(finder_config, top_view)) {
        drv::log_printf(drv::LogLevel::error, "localization: the camera geometry does not fit the pipeline");
    }
    g_cell_floor.configure(parameters.camera);
    app::nav::NavigatorConfig nav_config;
    if (setup.best_method) {
        apply_best_method(&nav_config);
    }
    {
        // The camera's view of the floor, for its floor model (best, or
        // nav.opt.camera_floor on the seed): the image's corners projected.
        const app::vision::ThesisCamera camera(parameters.camera);
        const double rows = static_cast<double>(parameters.camera.rows), cols = static_cast<double>(parameters.camera.cols);
        const app::vision::FloorPoint corners[4] = {camera.pixel_to_floor(rows, 1.0), camera.pixel_to_floor(rows, cols),
                                                    camera.pixel_to_floor(1.0, cols), camera.pixel_to_floor(1.0, 1.0)};
        for (int k = 0; k < 4; ++k) {
            nav_config.camera_footprint.corners[k] = app::nav::FloorPoint{corners[k].x_m, corners[k].y_m};
        }
    }
    // The configuration's options and tunables on top of the method's.
    const NavParameters& nav = parameters.nav;
    nav_config.ignore_beyond_goal = nav_config.ignore_beyond_goal || nav.opt_beyond_goal;
    if (nav.opt_sonar_model) {
        apply_sonar_model(&nav_config);
    }
    nav_config.camera_clears_floor = nav_config.camera_clears_floor || nav.opt_camera_floor;
    nav_config.camera_doubt_m = nav_config.camera_clears_floor ? nav.camera_doubt_m : 0.0;
    nav_config.camera_doubt_depth_m = nav_config.camera_clears_floor ? nav.camera_doubt_depth_m : 0.0;
    nav_config.camera_doubt_short_m = nav_config.camera_clears_floor ? nav.camera_doubt_short_m : 0.0;
    if (setup.best_method) {
        nav_config.vision.min_spread_m = nav.camera_min_spread_m;
        nav_config.pose_at_frame_time = nav.pose_at_frame;
        nav_config.planner.relaxed_unseen_below = static_cast<uint8_t>(nav.relaxed_unseen_below);
        nav_config.clear_under_body_m = nav.clear_under_body_m;
        nav_config.relaxed_plan_mps = nav.relaxed_plan_mps;
        nav_config.turn_only_below_mps = nav.turn_only_below_mps;
        nav_config.movers.horizon_s = nav.mover_horizon_s;
        nav_config.cycle_s = static_cast<double>(kControlPeriod_ticks * kBasePeriod_us) / 1e6;
        nav_config.planner.smear_floor_frames = static_cast<uint8_t>(nav.smear_floor_frames);
        nav_config.planner.smear_reach_cells = static_cast<int>(std::lround(nav.smear_reach_m / app::nav::kCellSize_m));
    }
    if (nav.opt_planner) {
        apply_planner(&nav_config);
    }
    if (nav.plan_period_cycles > 0) {
        nav_config.plan_period_cycles = nav.plan_period_cycles;
    }
    if (nav.opt_safety) {
        apply_safety(&nav_config);
    }
    nav_config.sonar_vfh.enlarge = nav_config.sonar_vfh.enlarge || nav.opt_enlarge;
    nav_config.vision_vfh.enlarge = nav_config.vision_vfh.enlarge || nav.opt_enlarge;
    nav_config.sonar_vfh.hysteresis = nav_config.sonar_vfh.hysteresis || nav.opt_hysteresis;
    nav_config.vision_vfh.hysteresis = nav_config.vision_vfh.hysteresis || nav.opt_hysteresis;
    nav_config.slow_near_obstacles = nav_config.slow_near_obstacles || nav.opt_slow_near;
    nav_config.slow_when_turning = nav_config.slow_when_turning || nav.opt_slow_turning;
    nav_config.sonar_vfh.mask = nav_config.sonar_vfh.mask || nav.opt_mask;
    nav_config.vision_vfh.mask = nav_config.vision_vfh.mask || nav.opt_mask;
    nav_config.sonar_vfh.cost_selection = nav_config.sonar_vfh.cost_selection || nav.opt_cost;
    nav_config.vision_vfh.cost_selection = nav_config.vision_vfh.cost_selection || nav.opt_cost;
    nav_config.fuse_densities = nav_config.fuse_densities || nav.opt_fuse;
    app::nav::VfhConfig* const controllers[] = {&nav_config.sonar_vfh, &nav_config.vision_vfh};
    for (app::nav::VfhConfig* vfh : controllers) {
        vfh->lookahead = vfh->lookahead || nav.opt_lookahead;
        vfh->lookahead_depth = nav.lookahead_depth;
        vfh->lookahead_step_m = nav.lookahead_step_m;
    }
    if (nav.cruise_mps > 0.0) {
        nav_config.law.cruise_speed_mps = nav.cruise_mps;
    }
    nav_config.law.k_w_per_s = nav.k_w_per_s;
    nav_config.sonar_vfh.threshold = nav.sonar_threshold;
    nav_config.vision_vfh.threshold = nav.vision_threshold;
    nav_config.vision_enabled = camera_config.enabled && setup.vision_steers;
    nav_config.sonar_enabled = setup.sonar_steers;
    g_navigator.configure(nav_config);

    // Budgets: what each task may take on the robot's PC before it is worth
    // an operator's attention; the 10 ms tick leaves room for all of them.
    m_loop.add_task({"link", 1, 0, 500, task_link, this});
    m_loop.add_task({"control", kControlPeriod_ticks, 0, 2000, task_control, this});
    // The camera task takes the newest frame; the control task reads (and
    // so converts) it (drivers/camera/camera_driver.hpp).
    m_loop.add_task({"camera", 1, 0, 1000, task_camera, this});
    m_loop.add_task({"console", 1, 0, 500, task_console, this});
    m_loop.add_task({"log", 1, 0, 200, task_log, this});
    // Phase 5: the 1 Hz report falls between control cycles.
    m_loop.add_task({"health", kTicksPerSecond, 5, 200, task_health, this});
    // Telemetry: the event watch and the drain of the ring (firmware_telemetry.cpp).
    m_telemetry.origin_us = hal::clock_now_us();
    set_text(m_telemetry.seen_reason, sizeof m_telemetry.seen_reason, m_reason);
    m_loop.add_task({"telemetry", 1, 0, 300, task_telemetry, this});
    return true;
}

void Firmware::run(bool (*extra_stop)(void* context), void* context) {
    struct StopCheck {
        Firmware* firmware;
        bool (*extra_stop)(void*);
        void* context;
        static bool should_stop(void* self) {
            const auto& check = *static_cast<StopCheck*>(self);
            return check.firmware->m_quit_requested || hal::stop_requested() ||
                   (check.extra_stop != nullptr && check.extra_stop(check.context));
        }
    } check{this, extra_stop, context};
    m_loop.run(StopCheck::should_stop, &check);
}

void Firmware::shut_down() {
    stop(m_quit_requested ? "quit" : "shutdown");
    m_link.estop();
    uint64_t deadline_us = hal::clock_now_us();
    m_link.begin_shutdown(deadline_us);
    for (uint32_t tick = 0; tick < kShutdownTicks && !m_link.shutdown_done(); ++tick) {
        deadline_us += kBasePeriod_us;
        hal::clock_sleep_until_us(deadline_us);
        m_link.poll(hal::clock_now_us());
    }
    if (!m_link.shutdown_done()) {
        drv::log_printf(drv::LogLevel::warning, "link: shut-down sequence not confirmed on the wire");
    }
    hal::serial_close(m_port);
    m_port = hal::kNoSerialPort;
    m_camera.end();
    if (m_console_open) {
        hal::console_flush();
        hal::console_close();
        m_console_open = false;
    }
    finish_telemetry();
}

app::nav::Navigator& Firmware::navigator() { return g_navigator; }

// What every command that moves the robot (drive, localize, go) asks of the
// link first: healthy, and no emergency stop latched; else why not.
bool Firmware::link_allows_motion(char* why, size_t why_capacity) const {
    if (m_link.health() != Health::ok) {
        (void)std::snprintf(why, why_capacity, "link is %s", drv::rflex::health_name(m_link.health()));
        return false;
    }
    if (m_link.estopped()) {
        set_text(why, why_capacity, "emergency stop is latched (clear it with 'release')");
        return false;
    }
    return true;
}

bool Firmware::drive(double v_mps, double omega_radps, char* why, size_t why_capacity) {
    if (!std::isfinite(v_mps) || std::fabs(v_mps) > kMaxDriveV_mps) {
        (void)std::snprintf(why, why_capacity, "v %g m/s is outside -%g..%g", v_mps, kMaxDriveV_mps, kMaxDriveV_mps);
        return false;
    }
    if (!std::isfinite(omega_radps) || std::fabs(omega_radps) > kMaxDriveOmega_radps) {
        (void)std::snprintf(why, why_capacity, "omega %g rad/s is outside -%.2f..%.2f", omega_radps,
                            kMaxDriveOmega_radps, kMaxDriveOmega_radps);
        return false;
    }
    if (!link_allows_motion(why, why_capacity)) {
        return false;
    }
    if (m_link.bumped() && v_mps > 0.0) {
        (void)std::snprintf(why, why_capacity, "bumper pressed (%s): only backing away is allowed",
                            m_link.stop_reason());
        return false;
    }
    m_drive_v_mps = v_mps;
    m_drive_omega_radps = omega_radps;
    m_state = MissionState::driving;
    set_text(m_reason, sizeof m_reason, "-");
    m_link.command_velocity(v_mps, omega_radps);
    return true;
}

void Firmware::stop(const char* reason) {
    if (m_state == MissionState::localizing) {
        m_localization.abort(reason);
    }
    m_drive_v_mps = 0.0;
    m_drive_omega_radps = 0.0;
    m_link.stop();
    m_state = MissionState::stopped;
    set_text(m_reason, sizeof m_reason, reason);
}

bool Firmware::localize(char* why, size_t why_capacity) {
    if (!link_allows_motion(why, why_capacity)) {
        return false;
    }
    if (m_camera.state() != drv::camera::CameraState::ok) {
        (void)std::snprintf(why, why_capacity, "camera is %s: localization needs frames",
                            drv::camera::camera_state_name(m_camera.state()));
        return false;
    }
    m_localization = app::localization::SelfLocalization(m_parameters.localization);
    m_localization.start(hal::clock_now_us(), m_link.odometry().theta_rad);
    m_seen_frame_generation = m_camera.generation();
    m_state = MissionState::localizing;
    set_text(m_reason, sizeof m_reason, "-");
    drv::log_printf(drv::LogLevel::info, "localization: revolving to find the tapes");
    return true;
}

void Firmware::set_pose(const app::localization::Pose2& world_pose) {
    const drv::rflex::Odometry& odometry = m_link.odometry();
    m_world_at_fix = world_pose;
    m_odometry_at_fix = app::localization::Pose2{odometry.x_m, odometry.y_m, odometry.theta_rad};
    m_pose_known = true;
}

app::localization::Pose2 Firmware::world_pose() const {
    const drv::rflex::Odometry& odometry = m_link.odometry();
    if (!m_pose_known) {
        return app::localization::Pose2{odometry.x_m, odometry.y_m, odometry.theta_rad};
    }
    // Eq. 4.8: the odometry since the fix, turned into the world.
    return app::localization::carry_odometry(
        m_world_at_fix, m_odometry_at_fix, app::localization::Pose2{odometry.x_m, odometry.y_m, odometry.theta_rad});
}

// The camera's frame since the last control cycle's, if there is one: read
// (and so converted) only here, once a cycle. A frame that could not be read
// counts as none.
const app::vision::FrameImage* Firmware::fresh_frame() {
    if (!m_camera.updated(m_seen_frame_generation)) {
        return nullptr;
    }
    m_seen_frame_generation = m_camera.generation();
    return m_camera.latest();
}

void Firmware::step_localization(uint64_t now_us) {
    using app::localization::LocalizationState;
    const drv::rflex::Odometry& odometry = m_link.odometry();
    const app::vision::FrameImage* frame = fresh_frame();
    const bool new_frame = frame != nullptr;
    app::localization::ColorCounts counts{0, 0};
    uint64_t frame_us = 0;
    if (new_frame) {
        frame_us = m_camera.frame_timestamp_us();
        if (m_localization.wants_fix_from(frame_us)) {
            // Section 4.2 on: the whole pipeline on the fresh frame.
            m_last_fix = g_tape_finder.find(frame->view());
            m_localization.fix(m_last_fix.found, m_last_fix.pose, m_last_fix.reason, odometry.theta_rad);
        } else {
            // Eqs. 4.1-4.2: the colours only, while revolving.
            const app::vision::ClassCounts classes = g_tape_finder.stage_classify(frame->view());
            counts = app::localization::ColorCounts{static_cast<uint32_t>(classes.red),
                                                    static_cast<uint32_t>(classes.green)};
        }
    }
    m_localization.step(now_us, odometry.theta_rad, odometry.omega_radps, new_frame ? &counts : nullptr, frame_us);
    if (m_localization.state() == LocalizationState::done) {
        const TapeFramePose& tape = m_parameters.tape_frame;
        const app::localization::Pose2 world = app::localization::tape_to_world(
            m_localization.tape_pose(), app::localization::Pose2{tape.x_m, tape.y_m, tape.theta_rad});
        m_world_at_fix = world;
        m_odometry_at_fix = app::localization::Pose2{odometry.x_m, odometry.y_m, m_localization.theta_offset_rad()};
        m_pose_known = true;
        m_link.stop();
        m_state = MissionState::idle;
        drv::log_printf(drv::LogLevel::info, "localization: at x=%.3f y=%.3f theta=%.2f deg (world)", world.x_m,
                        world.y_m, world.theta_rad * kRadToDeg);
        return;
    }
    if (m_localization.state() == LocalizationState::failed) {
        m_link.stop();
        char reason[sizeof m_reason];
        (void)std::snprintf(reason, sizeof reason, "localization: %s", m_localization.reason());
        m_state = MissionState::stopped;
        set_text(m_reason, sizeof m_reason, reason);
        drv::log_printf(drv::LogLevel::warning, "%s", reason);
        return;
    }
    m_link.command_velocity(0.0, m_localization.commanded_omega_radps());
}

void Firmware::set_goal(double x_m, double y_m) {
    m_goal = app::nav::Point2{x_m, y_m};
    m_goal_set = true;
}

bool Firmware::go(char* why, size_t why_capacity) {
    if (!m_goal_set) {
        set_text(why, why_capacity, "no goal: set one with 'goal X Y'");
        return false;
    }
    if (!m_pose_known) {
        set_text(why, why_capacity, "the pose is not known: 'localize' or 'pose X Y THETA' first");
        return false;
    }
    if (!link_allows_motion(why, why_capacity)) {
        return false;
    }
    m_state = MissionState::navigating;
    m_last_nav_us = hal::clock_now_us();
    set_text(m_reason, sizeof m_reason, "-");
    drv::log_printf(drv::LogLevel::info, "navigation: to x=%.2f y=%.2f", m_goal.x_m, m_goal.y_m);
    return true;
}

void Firmware::step_navigation(uint64_t now_us) {
    const app::localization::Pose2 pose = world_pose();
    const drv::rflex::Odometry& odometry = m_link.odometry();
    // This cycle's new sonar readings, in the world frame: the body ring turns
    // with the heading, the base ring does not (b21r_model.hpp).
    app::nav::SonarSample samples[app::nav::kMaxSonarSamples];
    int sample_count = 0;
    const double c = std::cos(pose.theta_rad);
    const double s = std::sin(pose.theta_rad);
    for (size_t i = 0; i < drv::rflex::kMaxSonars && sample_count < app::nav::kMaxSonarSamples; ++i) {
        const drv::rflex::SonarReading& reading = m_link.sonar(i);
        if (reading.stamp_us <= m_last_nav_us) {
            continue;  // seen last cycle already: each reading counts once (VFH)
        }
        const drv::rflex::SensorPose sensor =
            m_sonar_poses.pose(m_link.config().model, i, odometry.bearing_counts);
        samples[sample_count++] = app::nav::SonarSample{reading.range_m, pose.x_m + c * sensor.x_m - s * sensor.y_m,
                                                        pose.y_m + s * sensor.x_m + c * sensor.y_m,
                                                        pose.theta_rad + sensor.yaw_rad, reading.valid,
                                                        reading.raw >= m_link.config().model.sonar_no_echo_raw};
    }
    // The sonar first, the frame after: in the simulator the camera's band
    // helper draws the frame meanwhile (Navigator::take_sonar()).
    g_navigator.take_sonar(app::nav::Pose2{pose.x_m, pose.y_m, pose.theta_rad}, samples, sample_count);
    // The camera's blue obstacle bases (eq. 5.12) on the floor (eqs. 3.18-3.20).
    int blue_count = 0;
    bool has_frame_pose = false;
    app::nav::Pose2 frame_pose{pose.x_m, pose.y_m, pose.theta_rad};
    const app::vision::FrameImage* frame = fresh_frame();
    const bool new_frame = frame != nullptr;
    if (new_frame) {
        (void)app::vision::classify_blue(frame->view(), g_blue_mask.view());
        const int cells = app::vision::project_to_points(
            g_blue_mask.view(), app::vision::view_of(g_tape_finder.topview_table()), g_blue_cells, kMaxBluePoints);
        // The pose the frame was taken at (best): the odometry's is older or
        // newer by up to a frame period and a report period.
        if (g_navigator.config().pose_at_frame_time) {
            const double shift_s =
                (static_cast<double>(m_camera.frame_timestamp_us()) - static_cast<double>(odometry.stamp_us)) * 1e-6;
            frame_pose = app::nav::frame_pose(frame_pose, odometry.v_mps, odometry.omega_radps, shift_s);
            has_frame_pose = true;
        }
        const double fc = std::cos(frame_pose.theta_rad), fs = std::sin(frame_pose.theta_rad);
        for (int k = 0; k < cells; ++k) {
            const app::vision::FloorPoint p = g_cell_floor.floor(g_blue_cells[k]);
            g_blue_points[blue_count++] = app::nav::FloorPoint{frame_pose.x_m + fc * p.x_m - fs * p.y_m,
                                                               frame_pose.y_m + fs * p.x_m + fc * p.y_m};
        }
    }
    m_last_nav_us = now_us;
    const app::nav::NavInput input{app::nav::Pose2{pose.x_m, pose.y_m, pose.theta_rad},
                                   m_goal,
                                   samples,
                                   sample_count,
                                   g_blue_points,
                                   blue_count,
                                   new_frame,
                                   has_frame_pose,
                                   frame_pose};
    m_last_nav = g_navigator.step(input);
    if (m_last_nav.stuck) {
        m_link.stop();
        m_state = MissionState::stopped;
        // Which rule fired, in the operator's terms (the cycles are 10 Hz ones).
        const app::nav::NavigatorConfig& nav = g_navigator.config();
        if (m_last_nav.stuck_rule == app::nav::StuckRule::no_path) {
            (void)std::snprintf(m_reason, sizeof m_reason, "stuck: no way to the goal on the grids for %d cycles",
                                nav.stuck_after_cycles);
        } else {
            (void)std::snprintf(m_reason, sizeof m_reason, "stuck: no %.2f m nearer the goal in %d cycles",
                                nav.progress_m, nav.no_progress_cycles);
        }
        drv::log_printf(drv::LogLevel::warning, "navigation: %s", m_reason);
        return;
    }
    if (m_last_nav.arrived) {
        m_link.stop();
        m_state = MissionState::arrived;
        drv::log_printf(drv::LogLevel::info, "navigation: arrived, %.3f m from the goal", m_last_nav.distance_to_goal_m);
        return;
    }
    m_link.command_velocity(m_last_nav.v_mps, m_last_nav.omega_radps);
}

void Firmware::release() {
    m_link.clear_estop();
    m_state = MissionState::idle;
    set_text(m_reason, sizeof m_reason, "-");
}

void Firmware::estop(const char* reason) {
    stop(reason);
    m_link.estop();
}

void Firmware::panic_stop() {
    // After a panic there is no next poll: write the zero pair and the brake
    // straight to the port, best effort (a full line drops them; the rFLEX's
    // own watchdog is the last line of defence).
    const drv::rflex::B21rModel& model = m_link.config().model;
    const drv::rflex::CommandFrame frames[] = {
        drv::rflex::encode_translation_velocity(model, 0.0, m_link.config().trans_accel_mps2),
        drv::rflex::encode_rotation_velocity(model, 0.0),
        drv::rflex::encode_brake_set(),
    };
    for (const drv::rflex::CommandFrame& frame : frames) {
        (void)hal::serial_write(m_port, frame.bytes, frame.length);
    }
}

// A manual drive ends for good on a stale link or a bump: when the link
// recovers or the bumper is released, the robot stays still until told again.
void Firmware::enforce_safety() {
    const Health health = m_link.health();
    if (health != m_last_health) {
        drv::log_printf(health == Health::ok ? drv::LogLevel::info : drv::LogLevel::warning, "link: %s -> %s",
                        drv::rflex::health_name(m_last_health), drv::rflex::health_name(health));
        m_last_health = health;
    }
    if (m_state == MissionState::navigating && (health != Health::ok || m_link.bumped())) {
        char reason[sizeof m_reason];
        (void)std::snprintf(reason, sizeof reason, "%s", health != Health::ok ? "link not ok while navigating" : "bumped while navigating");
        stop(reason);
        drv::log_printf(drv::LogLevel::warning, "navigation ended: %s", reason);
        return;
    }
    if (m_state == MissionState::localizing && (health != Health::ok || m_link.bumped())) {
        m_localization.abort(health != Health::ok ? "link not ok while revolving" : "bumped while revolving");
        return;  // the control task turns the failure into a stop with its reason
    }
    if (m_state != MissionState::driving) {
        return;
    }
    if (health != Health::ok) {
        char reason[sizeof m_reason];
        (void)std::snprintf(reason, sizeof reason, "link %s", drv::rflex::health_name(health));
        stop(reason);
        drv::log_printf(drv::LogLevel::warning, "drive ended: %s", reason);
    } else if (m_link.bumped() && m_drive_v_mps > 0.0) {
        char reason[sizeof m_reason];
        (void)std::snprintf(reason, sizeof reason, "bump: %s", m_link.stop_reason());
        stop(reason);
        drv::log_printf(drv::LogLevel::warning, "drive ended: %s", reason);
    }
}

void Firmware::task_link(void* self) {
    auto& firmware = *static_cast<Firmware*>(self);
    if (firmware.m_link.health() == Health::down) {
        // The device vanished (an unplugged adapter, a closed pty): reopen
        // once a second, then run the start-up sequence again.
        if (firmware.m_reopen_countdown_ticks > 0) {
            --firmware.m_reopen_countdown_ticks;
            return;
        }
        firmware.m_reopen_countdown_ticks = kReopenInterval_ticks;
        hal::serial_close(firmware.m_port);
        const hal::OpenResult reopened =
            hal::serial_open(firmware.m_setup.serial_path, hal::SerialConfig{}, &firmware.m_port);
        if (reopened.status != hal::Status::ok) {
            return;
        }
        drv::log_printf(drv::LogLevel::info, "link: %s reopened", firmware.m_setup.serial_path);
        firmware.m_link.begin(firmware.m_port, hal::clock_now_us());
    }
    firmware.m_link.poll(hal::clock_now_us());
    firmware.enforce_safety();
}

void Firmware::task_camera(void* self) {
    auto& firmware = *static_cast<Firmware*>(self);
    firmware.m_camera.poll(hal::clock_now_us());
    const drv::camera::CameraState state = firmware.m_camera.state();
    if (state != firmware.m_last_camera_state) {
        drv::log_printf(state == drv::camera::CameraState::ok ? drv::LogLevel::info : drv::LogLevel::warning,
                        "camera: %s (%s)%s", drv::camera::camera_state_name(state), firmware.m_camera.reason(),
                        state == drv::camera::CameraState::ok ? "" : "; running without vision");
        firmware.m_last_camera_state = state;
    }
}

void Firmware::task_control(void* self) {
    auto& firmware = *static_cast<Firmware*>(self);
    const bool navigating = firmware.m_state == MissionState::navigating;
    if (firmware.m_state == MissionState::localizing) {
        firmware.step_localization(hal::clock_now_us());
    } else if (firmware.m_state == MissionState::navigating) {
        firmware.step_navigation(hal::clock_now_us());
    } else if (firmware.m_state == MissionState::driving) {
        // Re-asserted every control cycle: the link streams the latest wish.
        firmware.m_link.command_velocity(firmware.m_drive_v_mps, firmware.m_drive_omega_radps);
    }
    firmware.record_cycle(navigating);  // one telemetry row per control cycle
}

size_t Firmware::format_status(char* out, size_t capacity) const {
    const app::localization::Pose2 pose = world_pose();
    const Health health = m_link.health();
    char goal_x[16] = "-";
    char goal_y[16] = "-";
    if (m_goal_set) {
        (void)std::snprintf(goal_x, sizeof goal_x, "%.3f", m_goal.x_m);
        (void)std::snprintf(goal_y, sizeof goal_y, "%.3f", m_goal.y_m);
    }
    const int n = std::snprintf(
        out, capacity,
        "state=%s x=%.3f y=%.3f theta=%.2f pose=%s goal_x=%s goal_y=%s v=%.3f omega=%.3f controller=%s "
        "battery_v=%.2f link=%s link_state=%s brake=%s camera=%s telemetry=%s telemetry_dropped=%lu reason=%s",
        mission_state_name(m_state), pose.x_m, pose.y_m, pose.theta_rad * kRadToDeg,
        m_pose_known ? "known" : "odometry", goal_x, goal_y,
        m_link.commanded_v_mps(), m_link.commanded_omega_radps(),
        m_state == MissionState::navigating ? app::nav::controller_text(m_last_nav.controller) : "none",
        m_link.battery_v(), contract_link_word(health),
        drv::rflex::health_name(health), m_link.brake_engaged() ? "on" : "off",
        drv::camera::camera_state_name(m_camera.state()),
        m_telemetry.recording ? "on" : m_telemetry.file_open ? "off" : "none",
        static_cast<unsigned long>(telemetry_counters().lines_dropped), m_reason);
    if (n < 0) {
        out[0] = '\0';
        return 0;
    }
    return static_cast<size_t>(n) < capacity ? static_cast<size_t>(n) : capacity - 1;
}

bool Firmware::set_parameter(const char* key, const char* value, char* why, size_t why_capacity) {
    const ParamSpec* spec = find_parameter(key);
    if (spec == nullptr) {
        (void)std::snprintf(why, why_capacity, "unknown parameter '%s' (try 'params')", key);
        return false;
    }
    if (!spec->live) {
        (void)std::snprintf(why, why_capacity, "%s is read at start-up only: put it in the --config file", key);
        return false;
    }
    return fw::set_parameter(&m_parameters, *spec, value, why, why_capacity);
}

void Firmware::handle_console_line(const char* line) {
    struct Target {
        static size_t status(void* self, char* out, size_t capacity) {
            return static_cast<const Firmware*>(self)->format_status(out, capacity);
        }
        static size_t stats(void* self, char* out, size_t capacity) {
            return static_cast<const Firmware*>(self)->m_loop.format_stats(out, capacity);
        }
        static void quit(void* self) { static_cast<Firmware*>(self)->m_quit_requested = true; }
        static bool drive(void* self, double v, double omega, char* why, size_t capacity) {
            return static_cast<Firmware*>(self)->drive(v, omega, why, capacity);
        }
        static void stop(void* self) { static_cast<Firmware*>(self)->stop("stop command"); }
        static void estop(void* self) { static_cast<Firmware*>(self)->estop("estop command"); }
        static void release(void* self) { static_cast<Firmware*>(self)->release(); }
        static bool set(void* self, const char* key, const char* value, char* why, size_t capacity) {
            return static_cast<Firmware*>(self)->set_parameter(key, value, why, capacity);
        }
        static const Parameters& parameters(void* self) { return static_cast<const Firmware*>(self)->m_parameters; }
        static bool localize(void* self, char* why, size_t capacity) {
            return static_cast<Firmware*>(self)->localize(why, capacity);
        }
        static void pose(void* self, double x_m, double y_m, double theta_rad) {
            static_cast<Firmware*>(self)->set_pose(app::localization::Pose2{x_m, y_m, theta_rad});
        }
        static void goal(void* self, double x_m, double y_m) { static_cast<Firmware*>(self)->set_goal(x_m, y_m); }
        static bool go(void* self, char* why, size_t capacity) { return static_cast<Firmware*>(self)->go(why, capacity); }
    };
    ConsoleTarget target{Target::status,     Target::stats,    Target::quit,    Target::drive,
                         Target::stop,       Target::estop,    Target::release, Target::set,
                         Target::parameters, Target::localize, Target::pose,    Target::goal,
                         Target::go,         this};
    attach_telemetry_commands(&target);  // grid save, log on|off
    const size_t length = console_execute(target, line, g_console_reply, sizeof g_console_reply);
    (void)hal::console_write(g_console_reply, length);
}

void Firmware::task_console(void* self) {
    auto& firmware = *static_cast<Firmware*>(self);
    if (!firmware.m_console_open) {
        return;
    }
    hal::console_flush();
    if (firmware.m_console_input_closed) {
        return;
    }
    char input[kConsoleReadChunk_bytes];
    const hal::IoResult r = hal::console_read(input, sizeof input);
    if (r.status == hal::Status::hang_up) {
        firmware.m_console_input_closed = true;  // stdin ended: the robot carries on without a console
        drv::log_printf(drv::LogLevel::info, "console: input closed");
        return;
    }
    if (r.status != hal::Status::ok) {
        return;
    }
    for (size_t i = 0; i < r.bytes; ++i) {
        const drv::LineReader::Event event = firmware.m_console_lines.feed(input[i]);
        if (event == drv::LineReader::Event::line) {
            firmware.handle_console_line(firmware.m_console_lines.line());
        } else if (event == drv::LineReader::Event::overflow) {
            static const char kTooLong[] = "error: line too long (over 160 characters), ignored\n";
            (void)hal::console_write(kTooLong, sizeof kTooLong - 1);
        }
    }
}

void Firmware::task_log(void*) { (void)drv::log_flush(kLogFlushPerTick_bytes); }

void Firmware::task_health(void* self) {
    auto& firmware = *static_cast<Firmware*>(self);
    const LoopStats& stats = firmware.m_loop.loop_stats();
    const drv::rflex::LinkCounters counters = firmware.m_link.counters();
    drv::log_printf(drv::LogLevel::debug,
                    "health: link=%s rx=%lu tx=%lu crc=%lu garbage=%llu battery=%.2fV load=%lu permille "
                    "max_cycle_us=%lu overruns=%lu missed=%llu telemetry_dropped=%lu",
                    drv::rflex::health_name(firmware.m_link.health()), static_cast<unsigned long>(counters.frames_rx),
                    static_cast<unsigned long>(counters.frames_tx), static_cast<unsigned long>(counters.checksum_errors),
                    static_cast<unsigned long long>(counters.garbage_bytes), firmware.m_link.battery_v(),
                    static_cast<unsigned long>(stats.mean_load_permille(firmware.m_loop.period_us())),
                    static_cast<unsigned long>(stats.max_cycle_us), static_cast<unsigned long>(stats.overruns),
                    static_cast<unsigned long long>(stats.missed_ticks),
                    static_cast<unsigned long>(firmware.telemetry_counters().lines_dropped));
    firmware.m_loop.reset_maxima();
}

}  // namespace fw
