//! \file parameters.hpp
//! Every tunable of the firmware in one table, shared by the --config file
//! and the console's `get`/`set` (../shared/CONTRACTS.md section 5).
//!
//! Defaults are the thesis' values (and the fact sheet's for the rFLEX);
//! each entry has a range, a unit and a line of help. Files and the console
//! use degrees for angles; the code uses radians (CONTRACTS section 3), so an
//! entry carries the scale from what is written to what is stored.
//! Parameters read at start-up only (the camera geometry behind lookup
//! tables, everything the rFLEX link copies when it starts) refuse a console
//! `set` and say so; the live ones take effect at once (the localization's at
//! the next `localize`).
#pragma once

#include <cstddef>
#include <cstdint>

#include "localization/self_localization.hpp"
#include "rflex/rflex_link.hpp"
#include "vision/camera_model.hpp"

namespace fw {

//! The tape frame's pose in the world (CONTRACTS section 3): where the
//! centre lines of the tapes meet, and the direction of the green tape.
struct TapeFramePose {
    double x_m = 0.0;
    double y_m = 0.0;
    double theta_rad = 0.0;
    bool set = false;  //!< false: b21r-sim takes it from the world's tapes
};

//! The navigation's tunables (thesis chapter 5). The method (seed: the
//! thesis; best: app/nav/methods.cpp's apply_best_method) sets everything else; a
//! value here left at 0 keeps the method's own.
struct NavParameters {
    double cruise_mps = 0.0;         //!< 0: the method's (0.10 m/s seed, section 5.5; 1.0 best)
    double k_w_per_s = 1.6;          //!< k_w of eq. 5.2 (section 5.5)
    double sonar_threshold = 70000;  //!< the sonar VFH's valley threshold (section 5.5)
    double vision_threshold = 40000; //!< the vision VFH's (section 5.5)
    //! With the camera's floor model (best, or opt_camera_floor): cells this
    //! near a blue base the camera saw cut by its view's edge are obstacles
    //! until it has seen them bare (NavigatorConfig::camera_doubt_m); 0 off.
    double camera_doubt_m = 0.3;
    //! ... and cells this far behind a short blue base (one the sonar's
    //! beams pass over), on the camera's ray, likewise
    //! (NavigatorConfig::camera_doubt_depth_m); 0 off. Measured (best, five
    //! simulation seeds): rooms 1000 of 1000 against 997 (room 18's
    //! collisions), the fields and the suite unchanged; at 0.5 m the doubt
    //! reached past a thin box onto room 127's goal, where the camera
    //! cannot look (its near row is 0.77 m out) and the robot was held short.
    double camera_doubt_depth_m = 0.25;
    //! ... and cells this near a short blue base, wherever they lie (beyond
    //! the view's far edge too: a robot going round a short base never has
    //! its far side in view) (NavigatorConfig::camera_doubt_short_m); 0 off.
    //! Measured (best, five simulation seeds): room 18 at simulation seed 2
    //! 0.041 m from its box instead of 1 mm, the rooms 1000 of 1000 and
    //! rooms 201-800 2,993 of 3,000 with no collision, the suite, the mover
    //! sweep and the lab's mission as before, the fields 453 of 500 against
    //! 455; at 0.5 m the rooms 999 of 1000 and the fields 447.
    double camera_doubt_short_m = 0.3;
    //! The best method's camera model (app/nav/methods.cpp, where the
    //! defaults are explained; the seed method reads neither): the least
    //! spread of a blue cell's points (VisionGridConfig::min_spread_m) and
    //! the frame's own pose (NavigatorConfig::pose_at_frame_time).
    double camera_min_spread_m = 0.02;
    bool pose_at_frame = true;
    //! The best method's look rule (PlannerConfig::relaxed_unseen_below): a
    //! relaxed plan may cross a sonar cell the camera has not looked at yet
    //! held below this certainty; 0 is off.
    int32_t relaxed_unseen_below = 8;
    //! The best method's body rule (NavigatorConfig::clear_under_body_m):
    //! cells nearer the robot's centre than this are emptied; 0 is off.
    double clear_under_body_m = 0.18;
    //! The best method's speed on a relaxed plan
    //! (NavigatorConfig::relaxed_plan_mps); 0 is no cap.
    double relaxed_plan_mps = 0.6;
    //! A turn on the spot waits while the base may still coast faster than
    //! this, the robot braking straight (NavigatorConfig::
    //! turn_only_below_mps; app/nav/methods.cpp has the measurement); 0 off.
    double turn_only_below_mps = 0.6;
    //! The best method's movers (NavigatorConfig::movers.horizon_s): how far
    //! ahead in time a blue base seen moving has its way marked; 0 is off.
    double mover_horizon_s = 5.0;
    //! The best method's smear rule (PlannerConfig::smear_floor_frames,
    //! smear_reach_cells): a sonar cell seen bare this many frames within
    //! smear_reach_m of a blue cell is not an obstacle; 0 frames is off (the
    //! default: app/nav/methods.cpp says why; 3 and 0.3 m measured).
    int32_t smear_floor_frames = 0;
    double smear_reach_m = 0.3;
    //! The options beyond the thesis, one by one, on top of the method (so
    //! each can be measured against the seed method alone; best has them all
    //! but enlarge, hysteresis, slow_near and slow_turning, which it does
    //! not need with the planner steering).
    bool opt_beyond_goal = false;  //!< cells beyond the goal do not block it
    bool opt_sonar_model = false;  //!< HIMM increments, cone clearing, far echoes weighed
    bool opt_camera_floor = false; //!< the camera's bare floor clears its grid
    bool opt_planner = false;      //!< the plan steers (planner.hpp)
    bool opt_safety = false;       //!< the safety layer and speed by clearance
    bool opt_enlarge = false;      //!< VFH+ enlargement by the robot's radius
    bool opt_hysteresis = false;   //!< VFH+ two-threshold hysteresis
    bool opt_slow_near = false;    //!< VFH's speed law near obstacles
    bool opt_slow_turning = false; //!< slower when turning
    bool opt_mask = false;         //!< VFH+ masked histogram: headings out of reach at speed are blocked
    bool opt_cost = false;         //!< VFH+ direction cost (target, heading, previous choice)
    bool opt_fuse = false;         //!< one blocked mask from both controllers' normalised densities
    bool opt_lookahead = false;    //!< VFH* look-ahead over the VFH+ candidates
    //! Re-plan every this many control cycles (NavigatorConfig::
    //! plan_period_cycles); 0: the method's (2, i.e. 5 Hz, with best).
    int32_t plan_period_cycles = 0;
    //! VFH*'s n_g and d_s (VfhConfig::lookahead_depth, lookahead_step_m).
    int32_t lookahead_depth = 3;
    double lookahead_step_m = 0.5;
};

struct Parameters {
    app::vision::ThesisCameraParams camera;
    app::localization::SelfLocalizationConfig localization;
    drv::rflex::LinkConfig rflex;
    TapeFramePose tape_frame;
    NavParameters nav;
};

enum class ParamKind : uint8_t { real, whole, flag, };

struct ParamSpec {
    const char* key;
    ParamKind kind;
    double min;    //!< in the written unit
    double max;
    double scale;  //!< stored = written x scale (degrees to radians: pi / 180)
    bool live;     //!< a console `set` takes effect at once
    const char* unit;
    const char* help;
    void* (*field)(Parameters& parameters);
    //! The stored field's C++ type, for the conversion.
    enum class Storage : uint8_t { f64, u32, i32, boolean, } storage;
};

//! The table, in the order `params` lists it.
const ParamSpec* parameter_table(size_t* count);
const ParamSpec* find_parameter(const char* key);

//! The value as written (unit-scaled back), for `get` and for listing.
double parameter_value(const Parameters& parameters, const ParamSpec& spec);

//! Parses `text` for `spec` (a number in range, or true/false for flags) and
//! stores it. False with the reason in `why` (nothing stored).
bool set_parameter(Parameters* parameters, const ParamSpec& spec, const char* text, char* why, size_t why_capacity);

//! "key = value unit" into out.
size_t format_parameter(const Parameters& parameters, const ParamSpec& spec, char* out, size_t capacity);

struct ConfigLoadError {
    bool failed;
    unsigned line;
    char message[192];  //!< "FILE:LINE: ..." ready to print
};

//! Applies a config file's text (key = value lines, '#' comments) to
//! `parameters` all or nothing: on any error nothing changes and the error
//! names FILE:LINE.
ConfigLoadError apply_config_text(Parameters* parameters, const char* file_name, const char* text, size_t length);

}  // namespace fw
