// The parameter table: see parameters.hpp.
#include "parameters.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "nav/vfh.hpp"


namespace fw {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;  // degrees written, radians stored
constexpr double kMs = 1000.0;                            // milliseconds written, microseconds stored

using Storage = ParamSpec::Storage;

#define FW_PARAM_FIELD(path) [](Parameters& p) -> void* { return &p.path; }

// The table. Ranges are what the hardware or the method can make sense of;
// defaults live in the structs (the thesis' values), not here.
const ParamSpec kTable[] = {
    // Camera geometry (thesis section 3.3): behind the lookup tables, start-up only.
    {"camera.oc_cm", ParamKind::real, 10, 1000, 1, false, "cm", "focal point to the image centre O (|OC|)",
     FW_PARAM_FIELD(camera.oc_cm), Storage::f64},
    {"camera.okv_cm", ParamKind::real, 1, 500, 1, false, "cm", "half the virtual image plane's height (|OK_v|)",
     FW_PARAM_FIELD(camera.okv_cm), Storage::f64},
    {"camera.g1g2_cm", ParamKind::real, 1, 1000, 1, false, "cm", "width seen by the bottom row (|G1G2|)",
     FW_PARAM_FIELD(camera.g1g2_cm), Storage::f64},
    {"camera.ocp_cm", ParamKind::real, 1, 1000, 1, false, "cm", "C_P to O along the floor (|OC_P|)",
     FW_PARAM_FIELD(camera.ocp_cm), Storage::f64},
    {"camera.theta_deg", ParamKind::real, 1, 89, 1, false, "deg", "tilt of the optical axis from vertical",
     FW_PARAM_FIELD(camera.theta_deg), Storage::f64},
    {"camera.phi_deg", ParamKind::real, 0, 60, 1, false, "deg", "the floor trapezoid's side angle",
     FW_PARAM_FIELD(camera.phi_deg), Storage::f64},
    {"camera.mcp_cm", ParamKind::real, 0, 200, 1, false, "cm", "robot centre to C_P along the heading (|MC_P|)",
     FW_PARAM_FIELD(camera.mcp_cm), Storage::f64},
    // Self-localization (sections 4.1-4.2).
    {"localize.omega_deg_s", ParamKind::real, 1, 90, kDeg, true, "deg/s", "turn rate while searching for the tapes",
     FW_PARAM_FIELD(localization.revolve_omega_radps), Storage::f64},
    {"localize.max_turns", ParamKind::real, 0.25, 10, 2.0 * 3.14159265358979323846, true, "turns",
     "give up after this much turning (thesis: 2)", FW_PARAM_FIELD(localization.max_rotation_rad), Storage::f64},
    {"localize.settle_ms", ParamKind::real, 0, 10000, kMs, true, "ms", "rest before the fix image",
     FW_PARAM_FIELD(localization.settle_us), Storage::u32},
    {"localize.red_threshold", ParamKind::whole, 1, 19200, 1, true, "pixels", "R_th of condition 4.3",
     FW_PARAM_FIELD(localization.red_threshold_pixels), Storage::u32},
    {"localize.green_threshold", ParamKind::whole, 1, 19200, 1, true, "pixels", "G_th of condition 4.3",
     FW_PARAM_FIELD(localization.green_threshold_pixels), Storage::u32},
    {"localize.red_green_ratio", ParamKind::real, 1, 10, 1, true, "", "RG_th of condition 4.4",
     FW_PARAM_FIELD(localization.red_green_ratio), Storage::f64},
    // The tape frame in the world (CONTRACTS section 3).
    {"tape_frame.x_m", ParamKind::real, -1000, 1000, 1, false, "m", "world x of the tapes' corner",
     FW_PARAM_FIELD(tape_frame.x_m), Storage::f64},
    {"tape_frame.y_m", ParamKind::real, -1000, 1000, 1, false, "m", "world y of the tapes' corner",
     FW_PARAM_FIELD(tape_frame.y_m), Storage::f64},
    {"tape_frame.theta_deg", ParamKind::real, -360, 360, kDeg, false, "deg", "world direction of the green tape",
     FW_PARAM_FIELD(tape_frame.theta_rad), Storage::f64},
    {"tape_frame.set", ParamKind::flag, 0, 1, 1, false, "", "use tape_frame.* (b21r-sim: else from the world)",
     FW_PARAM_FIELD(tape_frame.set), Storage::boolean},
    // The rFLEX (fact sheet sections 4-5): conversion factors, start-up only.
    {"rflex.counts_per_m", ParamKind::real, 1000, 1e7, 1, false, "counts/m", "odometry distance factor",
     FW_PARAM_FIELD(rflex.model.distance_counts_per_m), Storage::f64},
    {"rflex.counts_per_rad", ParamKind::real, 1000, 1e7, 1, false, "counts/rad", "odometry bearing factor",
     FW_PARAM_FIELD(rflex.model.bearing_counts_per_rad), Storage::f64},
    {"rflex.sonar_counts_per_m", ParamKind::real, 100, 1e5, 1, false, "counts/m", "sonar range factor",
     FW_PARAM_FIELD(rflex.model.sonar_counts_per_m), Storage::f64},
    {"rflex.battery_offset_v", ParamKind::real, -5, 5, 1, false, "V", "added to the raw battery volts",
     FW_PARAM_FIELD(rflex.model.battery_offset_v), Storage::f64},
    {"rflex.body_ring_start_deg", ParamKind::real, -360, 360, kDeg, false, "deg", "angle of body sonar 0",
     FW_PARAM_FIELD(rflex.model.body_ring_start_rad), Storage::f64},
    {"rflex.base_ring_start_deg", ParamKind::real, -360, 360, kDeg, false, "deg", "angle of base sonar 0",
     FW_PARAM_FIELD(rflex.model.base_ring_start_rad), Storage::f64},
    {"rflex.trans_accel_mps2", ParamKind::real, 0.05, 2, 1, false, "m/s^2", "acceleration of velocity commands",
     FW_PARAM_FIELD(rflex.trans_accel_mps2), Storage::f64},
    {"rflex.max_v_mps", ParamKind::real, 0.05, 1.5, 1, false, "m/s", "commands are clamped to this",
     FW_PARAM_FIELD(rflex.max_v_mps), Storage::f64},
    {"rflex.max_omega_deg_s", ParamKind::real, 5, 180, kDeg, false, "deg/s", "turn commands are clamped to this",
     FW_PARAM_FIELD(rflex.max_omega_radps), Storage::f64},
    {"rflex.stale_after_ms", ParamKind::real, 50, 5000, kMs, false, "ms", "odometry older than this: link stale",
     FW_PARAM_FIELD(rflex.stale_after_us), Storage::u32},
    {"rflex.release_brake", ParamKind::flag, 0, 1, 1, false, "", "release the brake at start-up",
     FW_PARAM_FIELD(rflex.release_brake_at_start), Storage::boolean},
    // Navigation (thesis chapter 5): read when the firmware starts.
    {"nav.cruise_mps", ParamKind::real, 0, 1.5, 1, false, "m/s", "cruise speed (0: the method's, 0.10 seed, 1.0 best)",
     FW_PARAM_FIELD(nav.cruise_mps), Storage::f64},
    {"nav.k_w", ParamKind::real, 0.1, 10, 1, false, "1/s", "k_w of the navigation law, eq. 5.2",
     FW_PARAM_FIELD(nav.k_w_per_s), Storage::f64},
    {"nav.sonar_threshold", ParamKind::real, 1, 1e7, 1, false, "", "the sonar VFH's valley threshold (section 5.5)",
     FW_PARAM_FIELD(nav.sonar_threshold), Storage::f64},
    {"nav.vision_threshold", ParamKind::real, 1, 1e7, 1, false, "", "the vision VFH's valley threshold (section 5.5)",
     FW_PARAM_FIELD(nav.vision_threshold), Storage::f64},
    {"nav.camera_doubt_m", ParamKind::real, 0, 0.5, 1, false, "m",
     "unseen cells this near a partly seen blue base are obstacles (camera floor model; 0 off)",
     FW_PARAM_FIELD(nav.camera_doubt_m), Storage::f64},
    {"nav.camera_doubt_depth_m", ParamKind::real, 0, 1.0, 1, false, "m",
     "unseen cells this far behind a short blue base (beams pass over it), on the camera's ray, are obstacles (camera floor model; 0 off)",
     FW_PARAM_FIELD(nav.camera_doubt_depth_m), Storage::f64},
    {"nav.camera_doubt_short_m", ParamKind::real, 0, 0.5, 1, false, "m",
     "unseen cells this near a short blue base, wherever they lie, are obstacles (camera floor model; 0 off)",
     FW_PARAM_FIELD(nav.camera_doubt_short_m), Storage::f64},
    // The best method's own (issue 8's fields), read only with --method best.
    {"nav.camera_min_spread_m", ParamKind::real, 0, 0.05, 1, false, "m",
     "best: a cell is blue only when its blue points spread this far in x and y (0 off)",
     FW_PARAM_FIELD(nav.camera_min_spread_m), Storage::f64},
    {"nav.relaxed_unseen_below", ParamKind::whole, 0, 15, 1, false, "",
     "best: a relaxed plan may cross a sonar cell the camera never looked at held below this (0 off)",
     FW_PARAM_FIELD(nav.relaxed_unseen_below), Storage::i32},
    {"nav.clear_under_body_m", ParamKind::real, 0, 0.19, 1, false, "m",
     "best: sonar and camera cells nearer the robot's centre than this are emptied (0 off)",
     FW_PARAM_FIELD(nav.clear_under_body_m), Storage::f64},
    {"nav.relaxed_plan_mps", ParamKind::real, 0, 1.0, 1, false, "m/s",
     "best: the speed cap on a relaxed plan, across sonar cells to look again (0 no cap)",
     FW_PARAM_FIELD(nav.relaxed_plan_mps), Storage::f64},
    {"nav.turn_only_below_mps", ParamKind::real, 0, 1.0, 1, false, "m/s",
     "best: a turn on the spot waits, braking straight, while the base may coast faster than this (0 off)",
     FW_PARAM_FIELD(nav.turn_only_below_mps), Storage::f64},
    {"nav.mover_horizon_s", ParamKind::real, 0, 10.0, 1, false, "s",
     "best: a blue base seen moving has its way over this long marked as an obstacle (0 off)",
     FW_PARAM_FIELD(nav.mover_horizon_s), Storage::f64},
    {"nav.smear_floor_frames", ParamKind::whole, 0, 50, 1, false, "frames",
     "best: a sonar cell seen bare this often beside a blue base is its smear (0 off)",
     FW_PARAM_FIELD(nav.smear_floor_frames), Storage::i32},
    {"nav.smear_reach_m", ParamKind::real, 0, 0.5, 1, false, "m", "best: how near the blue base, for the smear rule",
     FW_PARAM_FIELD(nav.smear_reach_m), Storage::f64},
    {"nav.pose_at_frame", ParamKind::flag, 0, 1, 1, false, "",
     "best: blue points projected from the pose at the frame's time, not the odometry's",
     FW_PARAM_FIELD(nav.pose_at_frame), Storage::boolean},
    // The options beyond the thesis, each on top of the method (README, "Navigation").
    {"nav.opt.beyond_goal", ParamKind::flag, 0, 1, 1, false, "", "option: cells beyond the goal do not block it",
     FW_PARAM_FIELD(nav.opt_beyond_goal), Storage::boolean},
    {"nav.opt.sonar_model", ParamKind::flag, 0, 1, 1, false, "", "option: HIMM sonar model with cone clearing",
     FW_PARAM_FIELD(nav.opt_sonar_model), Storage::boolean},
    {"nav.opt.camera_floor", ParamKind::flag, 0, 1, 1, false, "", "option: the camera's bare floor clears its grid",
     FW_PARAM_FIELD(nav.opt_camera_floor), Storage::boolean},
    {"nav.opt.planner", ParamKind::flag, 0, 1, 1, false, "", "option: a plan on the grids steers",
     FW_PARAM_FIELD(nav.opt_planner), Storage::boolean},
    {"nav.opt.safety", ParamKind::flag, 0, 1, 1, false, "", "option: the safety layer and speed by clearance",
     FW_PARAM_FIELD(nav.opt_safety), Storage::boolean},
    {"nav.opt.enlarge", ParamKind::flag, 0, 1, 1, false, "", "option: VFH+ enlargement by the robot's radius",
     FW_PARAM_FIELD(nav.opt_enlarge), Storage::boolean},
    {"nav.opt.hysteresis", ParamKind::flag, 0, 1, 1, false, "", "option: VFH+ two-threshold hysteresis",
     FW_PARAM_FIELD(nav.opt_hysteresis), Storage::boolean},
    {"nav.opt.slow_near", ParamKind::flag, 0, 1, 1, false, "", "option: VFH's speed law near obstacles",
     FW_PARAM_FIELD(nav.opt_slow_near), Storage::boolean},
    {"nav.opt.slow_turning", ParamKind::flag, 0, 1, 1, false, "", "option: slower when turning",
     FW_PARAM_FIELD(nav.opt_slow_turning), Storage::boolean},
    {"nav.opt.mask", ParamKind::flag, 0, 1, 1, false, "", "option: VFH+ masked histogram (turning circles at speed)",
     FW_PARAM_FIELD(nav.opt_mask), Storage::boolean},
    {"nav.opt.cost", ParamKind::flag, 0, 1, 1, false, "", "option: VFH+ direction cost instead of the nearest valley",
     FW_PARAM_FIELD(nav.opt_cost), Storage::boolean},
    {"nav.opt.fuse", ParamKind::flag, 0, 1, 1, false, "", "option: both controllers' densities in one mask",
     FW_PARAM_FIELD(nav.opt_fuse), Storage::boolean},
    {"nav.plan_period", ParamKind::whole, 0, 10, 1, false, "cycles",
     "re-plan every this many 10 Hz cycles with the planner (0: the method's, 2 best)",
     FW_PARAM_FIELD(nav.plan_period_cycles), Storage::i32},
    {"nav.opt.lookahead", ParamKind::flag, 0, 1, 1, false, "", "option: VFH* look-ahead (with the VFH+ direction cost)",
     FW_PARAM_FIELD(nav.opt_lookahead), Storage::boolean},
    {"nav.lookahead_depth", ParamKind::whole, 1, app::nav::kMaxLookaheadDepth, 1, false, "",
     "VFH*'s steps ahead n_g (1: the direction cost alone)", FW_PARAM_FIELD(nav.lookahead_depth), Storage::i32},
    {"nav.lookahead_step_m", ParamKind::real, 0.1, 1.0, 1, false, "m", "VFH*'s projected step d_s",
     FW_PARAM_FIELD(nav.lookahead_step_m), Storage::f64},
};

#undef FW_PARAM_FIELD

static_assert(sizeof kTable / sizeof kTable[0] < 256, "the table is meant to stay listable in one console screen or two");

double stored_value(Parameters& parameters, const ParamSpec& spec) {
    void* field = spec.field(parameters);
    switch (spec.storage) {
        case Storage::f64: return *static_cast<double*>(field);
        case Storage::u32: return static_cast<double>(*static_cast<uint32_t*>(field));
        case Storage::i32: return static_cast<double>(*static_cast<int32_t*>(field));
        case Storage::boolean: return *static_cast<bool*>(field) ? 1.0 : 0.0;
    }
    return 0.0;
}

void store_value(Parameters& parameters, const ParamSpec& spec, double stored) {
    void* field = spec.field(parameters);
    switch (spec.storage) {
        case Storage::f64: *static_cast<double*>(field) = stored; break;
        case Storage::u32: *static_cast<uint32_t*>(field) = static_cast<uint32_t>(std::llround(stored)); break;
        case Storage::i32: *static_cast<int32_t*>(field) = static_cast<int32_t>(std::llround(stored)); break;
        case Storage::boolean: *static_cast<bool*>(field) = stored != 0.0; break;
    }
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// A scratch copy for all-or-nothing loading: static, as Parameters is big
// enough (the rFLEX config) not to belong on a small stack.
Parameters g_scratch;

}  // namespace

const ParamSpec* parameter_table(size_t* count) {
    *count = sizeof kTable / sizeof kTable[0];
    return kTable;
}

const ParamSpec* find_parameter(const char* key) {
    for (const ParamSpec& spec : kTable) {
        if (std::strcmp(spec.key, key) == 0) {
            return &spec;
        }
    }
    return nullptr;
}

double parameter_value(const Parameters& parameters, const ParamSpec& spec) {
    // The field accessors take a mutable struct; reading does not modify it.
    return stored_value(const_cast<Parameters&>(parameters), spec) / spec.scale;
}

bool set_parameter(Parameters* parameters, const ParamSpec& spec, const char* text, char* why, size_t why_capacity) {
    double written = 0.0;
    if (spec.kind == ParamKind::flag) {
        if (std::strcmp(text, "true") == 0 || std::strcmp(text, "1") == 0) {
            written = 1.0;
        } else if (std::strcmp(text, "false") == 0 || std::strcmp(text, "0") == 0) {
            written = 0.0;
        } else {
            (void)std::snprintf(why, why_capacity, "%s takes true or false, not '%s'", spec.key, text);
            return false;
        }
    } else {
        char* end = nullptr;
        errno = 0;
        written = std::strtod(text, &end);
        if (errno != 0 || end == text || *end != '\0' || !std::isfinite(written)) {
            (void)std::snprintf(why, why_capacity, "%s takes a number, not '%s'", spec.key, text);
            return false;
        }
        if (spec.kind == ParamKind::whole && written != std::floor(written)) {
            (void)std::snprintf(why, why_capacity, "%s takes a whole number, not '%s'", spec.key, text);
            return false;
        }
        if (written < spec.min || written > spec.max) {
            (void)std::snprintf(why, why_capacity, "%s = %s is outside %g..%g %s", spec.key, text, spec.min, spec.max,
                                spec.unit);
            return false;
        }
    }
    store_value(*parameters, spec, written * spec.scale);
    return true;
}

size_t format_parameter(const Parameters& parameters, const ParamSpec& spec, char* out, size_t capacity) {
    const double value = parameter_value(parameters, spec);
    int n = 0;
    if (spec.kind == ParamKind::flag) {
        n = std::snprintf(out, capacity, "%s = %s", spec.key, value != 0.0 ? "true" : "false");
    } else {
        n = std::snprintf(out, capacity, "%s = %.10g%s%s", spec.key, value, spec.unit[0] != '\0' ? " " : "", spec.unit);
    }
    if (n < 0) {
        out[0] = '\0';
        return 0;
    }
    return static_cast<size_t>(n) < capacity ? static_cast<size_t>(n) : capacity - 1;
}

ConfigLoadError apply_config_text(Parameters* parameters, const char* file_name, const char* text, size_t length) {
    constexpr size_t kMaxLine_chars = 256;
    constexpr size_t kMaxWord_chars = 96;
    ConfigLoadError error{false, 0, {}};
    g_scratch = *parameters;
    unsigned line = 0;
    size_t position = 0;
    while (position < length) {
        ++line;
        size_t end = position;
        while (end < length && text[end] != '\n') {
            ++end;
        }
        const size_t line_start = position;
        position = end + 1;
        if (end - line_start > kMaxLine_chars) {
            error = ConfigLoadError{true, line, {}};
            (void)std::snprintf(error.message, sizeof error.message, "%s:%u: line too long (over 256 characters)",
                                file_name, line);
            return error;
        }
        // The line without its comment and blanks.
        char buffer[kMaxLine_chars + 1];
        size_t n = 0;
        for (size_t i = line_start; i < end && text[i] != '#'; ++i) {
            buffer[n++] = text[i];
        }
        buffer[n] = '\0';
        size_t first = 0;
        while (first < n && is_blank(buffer[first])) {
            ++first;
        }
        while (n > first && is_blank(buffer[n - 1])) {
            buffer[--n] = '\0';
        }
        if (first == n) {
            continue;
        }
        char* key = buffer + first;
        char* equals = std::strchr(key, '=');
        if (equals == nullptr) {
            error = ConfigLoadError{true, line, {}};
            (void)std::snprintf(error.message, sizeof error.message, "%s:%u: expected 'key = value', got '%.*s'",
                                file_name, line, static_cast<int>(kMaxWord_chars), key);
            return error;
        }
        char* key_end = equals;
        while (key_end > key && is_blank(key_end[-1])) {
            --key_end;
        }
        *key_end = '\0';
        char* value = equals + 1;
        while (is_blank(*value)) {
            ++value;
        }
        const ParamSpec* spec = find_parameter(key);
        if (spec == nullptr) {
            error = ConfigLoadError{true, line, {}};
            (void)std::snprintf(error.message, sizeof error.message, "%s:%u: unknown key '%.*s'", file_name, line,
                                static_cast<int>(kMaxWord_chars), key);
            return error;
        }
        char why[128];
        if (!set_parameter(&g_scratch, *spec, value, why, sizeof why)) {
            error = ConfigLoadError{true, line, {}};
            (void)std::snprintf(error.message, sizeof error.message, "%s:%u: %s", file_name, line, why);
            return error;
        }
    }
    *parameters = g_scratch;
    return error;
}

}  // namespace fw
