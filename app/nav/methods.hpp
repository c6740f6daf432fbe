//! \file methods.hpp
//! The project's best measured navigation (b21r-sim --method best, and
//! b21r-fw) and its parts, each on top of the thesis' defaults in a
//! NavigatorConfig (the thesis' method is the default NavigatorConfig
//! itself). README, "Navigation: the best method", says what each part is
//! and what it was measured to bring; tools/nav_bench.py measures them.
#pragma once

#include "nav/navigator.hpp"

namespace app {
namespace nav {

//! Everything below, and the goal-aware window and the camera's floor model
//! (the footprint, which depends on the camera, is the caller's to set).
void apply_best_method(NavigatorConfig* config);
//! Its parts, also options of their own (the configuration's nav.opt.*).
void apply_sonar_model(NavigatorConfig* config);
void apply_planner(NavigatorConfig* config);
void apply_safety(NavigatorConfig* config);

}  // namespace nav
}  // namespace app
