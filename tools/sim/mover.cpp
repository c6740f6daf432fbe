// Where a moving obstacle is: see mover.hpp.
#include "mover.hpp"

#include <cmath>

namespace sim {
namespace {

double segment_length(const Waypoint& a, const Waypoint& b) { return std::hypot(b.x_m - a.x_m, b.y_m - a.y_m); }

// The polyline's length: open (first to last) or closed (back to the first).
double path_length(const Mover& mover, bool closed) {
    const size_t n = mover.path.size();
    double length = 0.0;
    for (size_t k = 0; k + 1 < n; ++k) {
        length += segment_length(mover.path[k], mover.path[k + 1]);
    }
    if (closed && n > 1) {
        length += segment_length(mover.path[n - 1], mover.path[0]);
    }
    return length;
}

}  // namespace

double mover_cycle_m(const Mover& mover) {
    switch (mover.mode) {
        case MoverMode::loop: return path_length(mover, true);
        case MoverMode::once: return path_length(mover, false);
        case MoverMode::bounce: break;
    }
    return 2.0 * path_length(mover, false);
}

namespace {

// mover_position()'s walk along the path, given the cycle and a segment's
// length (k-th of the path's segments).
template <typename SegmentLength>
MoverPoint position_along(const Mover& mover, double cycle, SegmentLength length_of, double travelled_m) {
    const size_t n = mover.path.size();
    if (n == 1 || !(cycle > 0.0) || !(travelled_m > 0.0)) {
        return MoverPoint{mover.path[0].x_m, mover.path[0].y_m};
    }
    if (mover.mode == MoverMode::once && travelled_m >= cycle) {
        return MoverPoint{mover.path[n - 1].x_m, mover.path[n - 1].y_m};
    }
    double s = std::fmod(travelled_m, cycle);
    const bool closed = mover.mode == MoverMode::loop;
    if (mover.mode == MoverMode::bounce && s > 0.5 * cycle) {
        s = cycle - s;  // on the way back: the same point as that far out
    }
    const size_t segments = closed ? n : n - 1;
    for (size_t k = 0; k < segments; ++k) {
        const Waypoint& a = mover.path[k];
        const Waypoint& b = mover.path[(k + 1) % n];
        const double length = length_of(k);
        if (s <= length || k + 1 == segments) {
            const double t = length > 0.0 ? std::fmin(1.0, s / length) : 0.0;
            return MoverPoint{a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)};
        }
        s -= length;
    }
    return MoverPoint{mover.path[0].x_m, mover.path[0].y_m};  // not reached: the last segment returns
}

}  // namespace

MoverPoint mover_position(const Mover& mover, double travelled_m) {
    const size_t n = mover.path.size();
    if (n == 0) {
        return MoverPoint{0.0, 0.0};
    }
    return position_along(
        mover, mover_cycle_m(mover),
        [&](size_t k) { return segment_length(mover.path[k], mover.path[(k + 1) % n]); }, travelled_m);
}

MoverLengths mover_lengths(const Mover& mover) {
    MoverLengths lengths;
    const size_t n = mover.path.size();
    if (n == 0) {
        return lengths;
    }
    lengths.cycle_m = mover_cycle_m(mover);
    const size_t segments = mover.mode == MoverMode::loop ? n : n - 1;
    for (size_t k = 0; k < segments; ++k) {
        lengths.segment_m.push_back(segment_length(mover.path[k], mover.path[(k + 1) % n]));
    }
    return lengths;
}

MoverPoint mover_position(const Mover& mover, const MoverLengths& lengths, double travelled_m) {
    if (mover.path.empty()) {
        return MoverPoint{0.0, 0.0};
    }
    return position_along(
        mover, lengths.cycle_m, [&](size_t k) { return lengths.segment_m[k]; }, travelled_m);
}

}  // namespace sim
