//! \file mover.hpp
//! Where an obstacle that moves (world.hpp's Mover) is: its centre after it
//! has travelled a given distance along its path.
//!
//! The motion is a pure function of the distance travelled, so the
//! simulator's state for a mover is one number, advanced by speed x step on
//! the virtual clock (deterministic, and replayed runs see the same world):
//! * bounce: the polyline from the first waypoint to the last and back the
//!   same way; one cycle is twice its length;
//! * loop: the closed polygon, the last waypoint joined to the first; one
//!   cycle is its perimeter;
//! * once: the polyline to the last waypoint, and there it stays; the
//!   "cycle" is the polyline's length.
//! A mover that has been held up (it stops rather than pass through the
//! robot: robot_sim.hpp) has travelled less than speed x time, and takes up
//! its way from where it stopped.
#pragma once

#include <vector>

#include "world.hpp"

namespace sim {

struct MoverPoint {
    double x_m;
    double y_m;
};

//! The length of one whole cycle of the mover's motion (metres, > 0 for a
//! mover the parser accepted).
double mover_cycle_m(const Mover& mover);

//! The centre after `travelled_m` metres along the path from the first
//! waypoint (negative counts as 0; any length wraps round the cycle, or
//! stays at the end for `once`).
MoverPoint mover_position(const Mover& mover, double travelled_m);

//! A mover's lengths worked out once: its cycle (mover_cycle_m()) and each
//! segment's, the closing one last for loop. mover_position() above works
//! them out at every call; the simulator asks every 1 ms step.
struct MoverLengths {
    double cycle_m = 0.0;
    std::vector<double> segment_m;
};
//! Allocates (the segments).
MoverLengths mover_lengths(const Mover& mover);
//! mover_position() with mover_lengths(mover): the same point, bit for bit
//! (the same numbers, in the same order).
MoverPoint mover_position(const Mover& mover, const MoverLengths& lengths, double travelled_m);

}  // namespace sim
