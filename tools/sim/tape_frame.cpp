// The tape frame of a world: see tape_frame.hpp.
#include "tape_frame.hpp"

#include <cmath>
#include <cstdio>

namespace sim {
namespace {

const Tape* first_tape(const World& world, TapeColour colour) {
    for (const Tape& tape : world.tapes) {
        if (tape.colour == colour) {
            return &tape;
        }
    }
    return nullptr;
}

// The unit direction along a tape pointing away from `corner`: towards the
// end farther from it.
void away_from(const Tape& tape, double corner_x, double corner_y, double* ux, double* uy) {
    const double d1 = std::hypot(tape.x1_m - corner_x, tape.y1_m - corner_y);
    const double d2 = std::hypot(tape.x2_m - corner_x, tape.y2_m - corner_y);
    double dx = tape.x2_m - tape.x1_m;
    double dy = tape.y2_m - tape.y1_m;
    if (d1 > d2) {
        dx = -dx;
        dy = -dy;
    }
    const double length = std::hypot(dx, dy);
    *ux = dx / length;
    *uy = dy / length;
}

}  // namespace

bool tape_frame_of(const World& world, TapeFrame* frame, char* error, size_t error_capacity) {
    const Tape* green = first_tape(world, TapeColour::green);
    const Tape* red = first_tape(world, TapeColour::red);
    if (green == nullptr || red == nullptr) {
        (void)std::snprintf(error, error_capacity, "the world has no %s tape", green == nullptr ? "green" : "red");
        return false;
    }
    // Intersection of the two centre lines: p = g1 + s (g2 - g1) = r1 + t (r2 - r1).
    const double gx = green->x2_m - green->x1_m;
    const double gy = green->y2_m - green->y1_m;
    const double rx = red->x2_m - red->x1_m;
    const double ry = red->y2_m - red->y1_m;
    const double cross = gx * ry - gy * rx;
    // sin of the angle between the tapes below 0.01 (0.6 deg): parallel.
    if (std::fabs(cross) < 0.01 * std::hypot(gx, gy) * std::hypot(rx, ry)) {
        (void)std::snprintf(error, error_capacity, "the red and green tapes are parallel: they make no corner");
        return false;
    }
    const double s = ((red->x1_m - green->x1_m) * ry - (red->y1_m - green->y1_m) * rx) / cross;
    const double corner_x = green->x1_m + s * gx;
    const double corner_y = green->y1_m + s * gy;
    double ux = 0.0;
    double uy = 0.0;
    double vx = 0.0;
    double vy = 0.0;
    away_from(*green, corner_x, corner_y, &ux, &uy);
    away_from(*red, corner_x, corner_y, &vx, &vy);
    if (ux * vy - uy * vx <= 0.0) {
        (void)std::snprintf(error, error_capacity,
                            "the red tape is clockwise of the green one: +x along green and +y along red "
                            "would be a left-handed frame");
        return false;
    }
    *frame = TapeFrame{corner_x, corner_y, std::atan2(uy, ux)};
    return true;
}

}  // namespace sim
