// Grid scenes shared by the VFH and navigator tests.
#pragma once

#include <cstdint>

#include "nav/histogram_grid.hpp"

namespace scenes {

// VFH*'s textbook case, for a robot at the centre of cell (ix, iy) heading
// +x: a wall 0.8 m ahead (ix + 8) with gap A at iy + 1..9 (5-50 deg, nearer
// a target dead ahead) and gap B at iy - 14..-6 (37-60 deg to the right);
// behind A a pocket 1 m wide, closed 2.4 m ahead (ix + 24), beyond the
// robot's own window but within the look-ahead's 1.5 m plus a node's window.
// `mirrored`: the scene reflected across the robot's row (gap A to the right).
inline void two_gaps_one_a_dead_end(app::nav::HistogramGrid& grid, int ix, int iy, uint8_t certainty,
                                    bool mirrored = false) {
    const int sign = mirrored ? -1 : 1;
    for (int j = -40; j <= 40; ++j) {
        if ((j >= 1 && j <= 9) || (j >= -14 && j <= -6)) {
            continue;
        }
        grid.set(ix + 8, iy + sign * j, certainty);
    }
    for (int i = 8; i <= 24; ++i) {
        grid.set(ix + i, iy, certainty);
        grid.set(ix + i, iy + sign * 10, certainty);
    }
    for (int j = 0; j <= 10; ++j) {
        grid.set(ix + 24, iy + sign * j, certainty);
    }
}

}  // namespace scenes
