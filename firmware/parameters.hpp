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

struct Parameters {
    app::vision::ThesisCameraParams camera;
    app::localization::SelfLocalizationConfig localization;
    drv::rflex::LinkConfig rflex;
    TapeFramePose tape_frame;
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
