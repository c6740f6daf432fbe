//! \file tape_frame.hpp
//! Where a world's tape frame is (../shared/CONTRACTS.md sections 2-3): the
//! origin where the centre lines of the red and green tapes meet, +x along
//! the green tape, +y along the red tape. b21r-sim hands this pose to the
//! firmware unless its configuration sets one, and the localization tests
//! compare the firmware's answer with the truth in this frame.
#pragma once

#include <cstddef>

#include "world.hpp"

namespace sim {

struct TapeFrame {
    double x_m;        //!< the corner, in the world
    double y_m;
    double theta_rad;  //!< direction of the frame's +x axis (along the green tape)
};

//! Finds the frame from the world's first red and first green tape. False,
//! with the reason in `error`, when a colour is missing, the tapes are
//! parallel, or they make a left-handed corner (red clockwise of green: no
//! square with the robot at x > 0, y > 0 in a right-handed frame).
bool tape_frame_of(const World& world, TapeFrame* frame, char* error, size_t error_capacity);

}  // namespace sim
