// The Vector Field Histogram: see vfh.hpp.
#include "nav/vfh.hpp"

#include <cmath>

#include "hal/assert.hpp"
#include "nav/angles.hpp"

namespace app {
namespace nav {
namespace {

int wrap_sector(int k) {
    const int wrapped = k % kSectors;
    return wrapped < 0 ? wrapped + kSectors : wrapped;
}

// Sectors from a to b counterclockwise (0..71).
int ccw_steps(int from, int to) { return wrap_sector(to - from); }

// The circular distance between two sectors (0..36).
int sector_distance(int a, int b) {
    const int forward = ccw_steps(a, b);
    return forward <= kSectors / 2 ? forward : kSectors - forward;
}

double sector_edge_rad(double k) { return wrap_2pi(k * kSectorWidth_rad); }

// 1 when `a` is to be preferred over `b` (nearer the heading), -1 for b, 0 tie.
int nearer_heading(double a_rad, double b_rad, double heading_rad) {
    const double da = std::fabs(angle_diff_rad(a_rad, heading_rad));
    const double db = std::fabs(angle_diff_rad(b_rad, heading_rad));
    if (da + 1e-12 < db) {
        return 1;
    }
    if (db + 1e-12 < da) {
        return -1;
    }
    return 0;
}

// The steering angle in a valley whose near border is its start (the valley
// extends counterclockwise from k_n) or its end.
double valley_steering_rad(const Valley& valley, bool near_is_start, int s_max) {
    const double start = static_cast<double>(valley.start);
    const double end_edge = start + static_cast<double>(valley.width);  // edge after the last sector
    if (valley.width >= s_max) {
        // Eqs. 5.10-5.11: k_f = k_n + S_max into the valley, theta* midway.
        const double half = 0.5 * static_cast<double>(s_max);
        return sector_edge_rad(near_is_start ? start + half : end_edge - half);
    }
    // Narrow: eq. 5.11 with k_f the far border, the valley's middle.
    return sector_edge_rad(start + 0.5 * static_cast<double>(valley.width));
}

}  // namespace

const char* steer_kind_text(SteerKind kind) {
    switch (kind) {
        case SteerKind::target_free: return "target_free";
        case SteerKind::wide_valley: return "wide_valley";
        case SteerKind::narrow_valley: return "narrow_valley";
        case SteerKind::blocked: return "blocked";
    }
    return "unknown";
}

int sector_of(double angle_rad) {
    // Eq. 5.7. The 1e-9 keeps exact multiples of alpha (90 deg is 18.0 x 5 deg,
    // but pi/2 / alpha rounds either way) in the sector they begin.
    const int k = static_cast<int>(std::floor(wrap_2pi(angle_rad) / kSectorWidth_rad + 1e-9));
    return k >= kSectors ? kSectors - 1 : k;
}

void smooth_polar_histogram(const double* h, double* smoothed, int smoothing_l) {
    FW_ASSERT(smoothing_l >= 0 && smoothing_l <= kMaxSmoothingL);
    const double divisor = static_cast<double>(2 * smoothing_l + 1);
    for (int k = 0; k < kSectors; ++k) {
        // Eq. 5.9: weights 1, 2, ..., l + 1, ..., 2, 1 over k - l .. k + l.
        double sum = static_cast<double>(smoothing_l + 1) * h[k];
        for (int j = 1; j <= smoothing_l; ++j) {
            const double weight = static_cast<double>(smoothing_l + 1 - j);
            sum += weight * (h[wrap_sector(k - j)] + h[wrap_sector(k + j)]);
        }
        smoothed[k] = sum / divisor;
    }
}

int find_valleys(const bool* blocked, Valley* valleys, int max_valleys) {
    FW_ASSERT(max_valleys >= kMaxValleys);
    int first_blocked = -1;
    for (int k = 0; k < kSectors; ++k) {
        if (blocked[k]) {
            first_blocked = k;
            break;
        }
    }
    if (first_blocked < 0) {
        valleys[0] = Valley{0, kSectors};
        return 1;
    }
    // Walk once around from the sector after a blocked one, so no run is cut
    // by the 71/0 seam.
    int count = 0;
    int run_start = -1;
    for (int step = 1; step <= kSectors; ++step) {
        const int k = wrap_sector(first_blocked + step);
        if (!blocked[k]) {
            if (run_start < 0) {
                run_start = k;
            }
        } else if (run_start >= 0) {
            valleys[count++] = Valley{run_start, ccw_steps(run_start, k)};
            run_start = -1;
        }
    }
    // The walk ends on first_blocked, so every run has been closed.
    return count;
}

Steering select_steering(const bool* blocked, double target_rad, double heading_rad, int s_max) {
    FW_ASSERT(s_max >= 1 && s_max <= kSectors);
    Steering steering{wrap_2pi(target_rad), SteerKind::target_free, sector_of(target_rad), Valley{0, 0}, -1};
    const int k_targ = steering.target_sector;
    Valley valleys[kMaxValleys];
    const int count = find_valleys(blocked, valleys, kMaxValleys);
    if (count == 0) {
        steering.kind = SteerKind::blocked;
        return steering;
    }
    if (!blocked[k_targ]) {
        // The thesis' behaviour: no obstacle on the target direction.
        for (int v = 0; v < count; ++v) {
            if (ccw_steps(valleys[v].start, k_targ) < valleys[v].width) {
                steering.valley = valleys[v];
            }
        }
        return steering;
    }
    int best = -1;
    bool best_near_is_start = true;
    int best_distance = kSectors;
    double best_angle = 0.0;
    for (int v = 0; v < count; ++v) {
        const Valley& valley = valleys[v];
        const int end = wrap_sector(valley.start + valley.width - 1);
        const int to_start = sector_distance(k_targ, valley.start);
        const int to_end = sector_distance(k_targ, end);
        bool near_is_start = to_start < to_end;
        if (to_start == to_end) {
            // Both borders equally near: the one nearer the heading, then
            // the start (the valley then opens counterclockwise).
            const double start_rad = valley_steering_rad(valley, true, s_max);
            const double end_rad = valley_steering_rad(valley, false, s_max);
            near_is_start = nearer_heading(start_rad, end_rad, heading_rad) >= 0;
        }
        const int distance = near_is_start ? to_start : to_end;
        const double angle = valley_steering_rad(valley, near_is_start, s_max);
        bool take = best < 0 || distance < best_distance;
        if (!take && distance == best_distance) {
            const int preference = nearer_heading(angle, best_angle, heading_rad);
            // Tie on the heading too: the counterclockwise one, i.e. the
            // valley whose near border lies counterclockwise of k_targ.
            const int near_sector = near_is_start ? valley.start : end;
            take = preference > 0 || (preference == 0 && ccw_steps(k_targ, near_sector) <= kSectors / 2);
        }
        if (take) {
            best = v;
            best_near_is_start = near_is_start;
            best_distance = distance;
            best_angle = angle;
        }
    }
    const Valley& chosen = valleys[best];
    steering.valley = chosen;
    steering.near_sector = best_near_is_start ? chosen.start : wrap_sector(chosen.start + chosen.width - 1);
    steering.kind = chosen.width >= s_max ? SteerKind::wide_valley : SteerKind::narrow_valley;
    steering.theta_star_rad = best_angle;
    return steering;
}

int steering_candidates(const bool* blocked, double target_rad, int s_max, Candidate* out) {
    FW_ASSERT(s_max >= 1 && s_max <= kSectors);
    Valley valleys[kMaxValleys];
    const int count = find_valleys(blocked, valleys, kMaxValleys);
    const int k_targ = sector_of(target_rad);
    int n = 0;
    for (int v = 0; v < count; ++v) {
        const Valley& valley = valleys[v];
        const int end = wrap_sector(valley.start + valley.width - 1);
        if (ccw_steps(valley.start, k_targ) < valley.width) {
            out[n++] = Candidate{target_rad, SteerKind::target_free, valley, -1};
        }
        if (valley.width >= kSectors) {
            continue;  // the whole circle is free: the target is the only candidate
        }
        if (valley.width >= s_max) {
            out[n++] = Candidate{valley_steering_rad(valley, true, s_max), SteerKind::wide_valley, valley, valley.start};
            out[n++] = Candidate{valley_steering_rad(valley, false, s_max), SteerKind::wide_valley, valley, end};
        } else {
            out[n++] = Candidate{valley_steering_rad(valley, true, s_max), SteerKind::narrow_valley, valley, valley.start};
        }
    }
    FW_ASSERT(n <= kMaxCandidates);
    return n;
}

double direction_cost(double c_rad, double target_rad, double heading_rad, double previous_rad,
                      const DirectionCost& cost) {
    double g = cost.target * std::fabs(angle_diff_rad(c_rad, target_rad)) +
               cost.heading * std::fabs(angle_diff_rad(c_rad, heading_rad));
    if (previous_rad >= 0.0) {
        g += cost.previous * std::fabs(angle_diff_rad(c_rad, previous_rad));
    }
    return g;
}

Steering select_steering_by_cost(const bool* blocked, double target_rad, double heading_rad, double previous_rad,
                                 int s_max, const DirectionCost& cost) {
    Steering steering{wrap_2pi(target_rad), SteerKind::blocked, sector_of(target_rad), Valley{0, 0}, -1};
    Candidate candidates[kMaxCandidates];
    const int count = steering_candidates(blocked, target_rad, s_max, candidates);
    double best_cost = 0.0;
    for (int k = 0; k < count; ++k) {
        const double g = direction_cost(candidates[k].direction_rad, target_rad, heading_rad, previous_rad, cost);
        if (k == 0 || g < best_cost - 1e-12) {
            best_cost = g;
            steering.theta_star_rad = wrap_2pi(candidates[k].direction_rad);
            steering.kind = candidates[k].kind;
            steering.valley = candidates[k].valley;
            steering.near_sector = candidates[k].near_sector;
        }
    }
    return steering;
}

namespace {

// The window's geometry, the same for every controller and configuration:
// each cell's distance and direction from the centre (eq. 5.6) and its
// sector (eq. 5.7), worked out once. configure() ran the hypot and atan2 of all 1,089 cells each time,
// six times at the firmware's start (two controllers, each built and
// configured twice): a tenth of b21r-sim's start-up instructions.
// A trivial type, so the static is zeroed before any constructor runs (a
// controller built during another file's static initialisation finds
// `built` false, not yet to be reset by a constructor of its own).
struct WindowGeometry {
    double distance_m[kWindowCellCount];
    double direction_rad[kWindowCellCount];
    uint8_t sector[kWindowCellCount];  // eq. 5.7 (0 for the centre)
    bool built;
};
WindowGeometry g_window_geometry;

const WindowGeometry& window_geometry() {
    if (!g_window_geometry.built) {
        for (int j = -kHalfWindow; j <= kHalfWindow; ++j) {
            for (int i = -kHalfWindow; i <= kHalfWindow; ++i) {
                const int t = (j + kHalfWindow) * kWindowCells + (i + kHalfWindow);
                g_window_geometry.distance_m[t] = kCellSize_m * std::hypot(static_cast<double>(i), static_cast<double>(j));
                g_window_geometry.direction_rad[t] = std::atan2(static_cast<double>(j), static_cast<double>(i));
                g_window_geometry.sector[t] =
                    static_cast<uint8_t>(i == 0 && j == 0 ? 0 : sector_of(g_window_geometry.direction_rad[t]));
            }
        }
        g_window_geometry.built = true;
    }
    return g_window_geometry;
}

}  // namespace

Vfh::Vfh() { configure(VfhConfig{}); }

void Vfh::configure(const VfhConfig& config) {
    FW_ASSERT(config.smoothing_l >= 0 && config.smoothing_l <= kMaxSmoothingL);
    FW_ASSERT(config.s_max >= 1 && config.s_max <= kSectors);
    FW_ASSERT(config.b_per_m > 0.0 && config.threshold > 0.0);
    config_ = config;
    have_lookahead_goal_ = false;  // set again before each update (set_lookahead_goal)
    const double a = config.b_per_m * kWindowMaxDistance_m;  // a - b d_max = 0
    const double enlarge_m = config.robot_radius_m + config.safety_margin_m;
    // The tables depend on these alone (and the fixed window): the static
    // navigator's constructor builds them with the defaults, the firmware's
    // configure() with its own, most often the same (the two VFH tables'
    // 1,089 asin were 0.25 M of b21r-sim's 1.54 M instructions of start-up).
    if (tables_built_ && tables_b_per_m_ == config.b_per_m && tables_enlarge_m_ == enlarge_m &&
        tables_enlarge_ == config.enlarge) {
        reset();
        return;
    }
    tables_built_ = true;
    tables_b_per_m_ = config.b_per_m;
    tables_enlarge_m_ = enlarge_m;
    tables_enlarge_ = config.enlarge;
    const WindowGeometry& geometry = window_geometry();
    for (int j = -kHalfWindow; j <= kHalfWindow; ++j) {
        for (int i = -kHalfWindow; i <= kHalfWindow; ++i) {
            const int t = table_index(i, j);
            const double d_m = geometry.distance_m[t];
            const double beta = geometry.direction_rad[t];  // eq. 5.6
            const bool centre = i == 0 && j == 0;
            // Eq. 5.5's distance term; the corners give exactly 0, never less.
            weight_[t] = centre ? 0.0 : std::fmax(0.0, a - config.b_per_m * d_m);
            sector_[t] = geometry.sector[t];
            if (config.enlarge && !centre) {
                // VFH+: gamma = asin(r / d), all sectors within it (a cell
                // inside the enlarged robot covers a half-circle).
                const double gamma = enlarge_m >= d_m ? kPi / 2.0 : std::asin(enlarge_m / d_m);
                const int first = sector_of(beta - gamma);
                const int last = sector_of(beta + gamma);
                first_sector_[t] = static_cast<uint8_t>(first);
                sector_span_[t] = static_cast<uint8_t>(ccw_steps(first, last) + 1);
            } else {
                first_sector_[t] = sector_[t];
                sector_span_[t] = 1;
            }
        }
    }
    reset();
}

void Vfh::reset() {
    for (int k = 0; k < kSectors; ++k) {
        h_[k] = 0.0;
        hs_[k] = 0.0;
        blocked_[k] = false;
        steering_blocked_[k] = false;
    }
    previous_theta_rad_ = -1.0;
}

void Vfh::set_turn_radius(double radius_m) { turn_radius_m_ = std::fmax(0.0, radius_m); }

// The VFH+ mask (VfhConfig::mask): the limits of the headings reachable on
// the turning circles, relative to the heading, then every sector outside
// them is blocked. A cell's direction needs one atan2, and only cells that
// bar a turn need it (those within reach of a circle).
void Vfh::mask_turns(const HistogramGrid& grid, int robot_ix, int robot_iy, double heading_rad) {
    const double r = turn_radius_m_;
    const double reach_m = r + config_.robot_radius_m + config_.safety_margin_m;
    const double reach2 = reach_m * reach_m;
    const double c = std::cos(heading_rad), s = std::sin(heading_rad);
    // The turning circles' centres, robot frame rotated to the world: right
    // (r sin, -r cos) and left (-r sin, r cos) of the heading.
    const double right_x = r * s, right_y = -r * c, left_x = -r * s, left_y = r * c;
    // Relative to the heading; out of the circle's range until a cell bars a side.
    double limit_left_rad = 2.0 * kPi, limit_right_rad = -2.0 * kPi;
    for (int j = -kHalfWindow; j <= kHalfWindow; ++j) {
        const uint8_t* row = grid.storage_row(robot_iy + j);
        const double y = kCellSize_m * j;
        for (int i = -kHalfWindow; i <= kHalfWindow; ++i) {
            if ((i == 0 && j == 0) || row[HistogramGrid::storage_column(robot_ix + i)] < config_.mask_certainty) {
                continue;
            }
            const double x = kCellSize_m * i;
            const bool bars_right = (x - right_x) * (x - right_x) + (y - right_y) * (y - right_y) < reach2;
            const bool bars_left = (x - left_x) * (x - left_x) + (y - left_y) * (y - left_y) < reach2;
            if (!bars_right && !bars_left) {
                continue;
            }
            const double relative_rad = angle_diff_rad(std::atan2(y, x), heading_rad);
            if (relative_rad >= 0.0 && bars_left) {
                limit_left_rad = std::fmin(limit_left_rad, relative_rad);
            }
            if (relative_rad <= 0.0 && bars_right) {
                limit_right_rad = std::fmax(limit_right_rad, relative_rad);
            }
        }
    }
    for (int k = 0; k < kSectors; ++k) {
        const double relative_rad = angle_diff_rad((k + 0.5) * kSectorWidth_rad, heading_rad);
        steering_blocked_[k] = blocked_[k] || relative_rad >= limit_left_rad || relative_rad <= limit_right_rad;
    }
}

void Vfh::polar_histogram_at(const HistogramGrid& grid, int ix, int iy, double min_weight, double* h) const {
    for (int k = 0; k < kSectors; ++k) {
        h[k] = 0.0;
    }
    int t = 0;
    for (int j = -kHalfWindow; j <= kHalfWindow; ++j) {
        const uint8_t* row = grid.storage_row(iy + j);
        for (int i = -kHalfWindow; i <= kHalfWindow; ++i, ++t) {
            const uint8_t c = row[HistogramGrid::storage_column(ix + i)];
            if (c == 0 || weight_[t] < min_weight) {
                continue;
            }
            // Eq. 5.5: m = c^2 (a - b d); eq. 5.8: h_k = sum of m in sector k.
            const double m = static_cast<double>(c * c) * weight_[t];
            if (sector_span_[t] == 1) {
                h[first_sector_[t]] += m;
            } else {
                for (int s = 0; s < sector_span_[t]; ++s) {
                    h[wrap_sector(first_sector_[t] + s)] += m;
                }
            }
        }
    }
}

void Vfh::set_distance_limit(double max_distance_m) {
    // a - b d >= a - b d_limit  <=>  d <= d_limit: compare weights, no square
    // root per cell. The weight is clamped at 0 beyond d_max, so a limit past
    // the window changes nothing.
    const double a = config_.b_per_m * kWindowMaxDistance_m;
    min_weight_ = max_distance_m < 0.0 ? -1.0 : a - config_.b_per_m * max_distance_m;
    distance_limit_m_ = max_distance_m < 0.0 ? -1.0 : max_distance_m;
}

Steering Vfh::update(const HistogramGrid& grid, double x_m, double y_m, double heading_rad, double target_rad) {
    const int robot_ix = cell_index(x_m);
    const int robot_iy = cell_index(y_m);
    FW_ASSERT(grid.contains(robot_ix - kHalfWindow, robot_iy - kHalfWindow) &&
              grid.contains(robot_ix + kHalfWindow, robot_iy + kHalfWindow));
    polar_histogram_at(grid, robot_ix, robot_iy, min_weight_, h_);
    smooth_polar_histogram(h_, hs_, config_.smoothing_l);
    const double high = config_.threshold;
    const double low = config_.hysteresis ? config_.hysteresis_low_fraction * config_.threshold : high;
    for (int k = 0; k < kSectors; ++k) {
        if (hs_[k] >= high) {
            blocked_[k] = true;  // "below the threshold" is free, so at it is blocked
        } else if (hs_[k] < low) {
            blocked_[k] = false;
        }
        // else (hysteresis only): keep last cycle's state.
        steering_blocked_[k] = blocked_[k];
    }
    if (config_.mask) {
        mask_turns(grid, robot_ix, robot_iy, heading_rad);
    }
    lookahead_nodes_ = 0;
    lookahead_found_ = false;
    if (!config_.cost_selection && !config_.lookahead) {
        return select_steering(steering_blocked_, target_rad, heading_rad, config_.s_max);
    }
    Steering steering =
        select_steering_by_cost(steering_blocked_, target_rad, heading_rad, previous_theta_rad_, config_.s_max,
                                direction_cost_of(config_));
    if (config_.lookahead && have_lookahead_goal_ && steering.kind != SteerKind::blocked) {
        steering = lookahead(grid, x_m, y_m, heading_rad, target_rad, steering);
    }
    previous_theta_rad_ = steering.kind == SteerKind::blocked ? -1.0 : steering.theta_star_rad;
    return steering;
}

}  // namespace nav
}  // namespace app
