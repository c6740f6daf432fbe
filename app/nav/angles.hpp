//! \file angles.hpp
//! Angle arithmetic on the circle for the navigation code (thesis chapter 5).
//! Every difference of two directions goes through angle_diff_rad, so no
//! comparison or subtraction ever sees the 0/2 pi seam.
#pragma once

#include <cmath>

namespace app {
namespace nav {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDegToRad = kPi / 180.0;

//! Wraps an angle into [0, 2 pi): the range of eq. 5.4's phi and of the
//! sector angles of eq. 5.7.
inline double wrap_2pi(double angle_rad) {
    double wrapped = std::fmod(angle_rad, kTwoPi);
    if (wrapped < 0.0) {
        wrapped += kTwoPi;
    }
    // fmod of a tiny negative number plus 2 pi can round up to 2 pi itself.
    return wrapped >= kTwoPi ? 0.0 : wrapped;
}

//! Wraps an angle into (-pi, pi].
inline double wrap_pi(double angle_rad) {
    double wrapped = std::fmod(angle_rad, kTwoPi);
    if (wrapped <= -kPi) {
        wrapped += kTwoPi;
    } else if (wrapped > kPi) {
        wrapped -= kTwoPi;
    }
    return wrapped;
}

//! The signed difference a - b on the circle, in (-pi, pi].
inline double angle_diff_rad(double a_rad, double b_rad) { return wrap_pi(a_rad - b_rad); }

}  // namespace nav
}  // namespace app
