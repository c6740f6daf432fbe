// The navigation core: see navigator.hpp.
#include "nav/navigator.hpp"

#include <algorithm>
#include <cmath>

#include "hal/assert.hpp"
#include "nav/angles.hpp"

namespace app {
namespace nav {

const char* controller_text(Controller controller) {
    switch (controller) {
        case Controller::none: return "none";
        case Controller::sonar: return "sonar";
        case Controller::vision: return "vision";
    }
    return "unknown";
}

Controller fuse_steering(const Steering& sonar, bool sonar_enabled, const Steering& vision, bool vision_enabled,
                         double target_rad, double* theta_star_rad) {
    const double sonar_dev = sonar_enabled ? std::fabs(angle_diff_rad(sonar.theta_star_rad, target_rad)) : 0.0;
    const double vision_dev = vision_enabled ? std::fabs(angle_diff_rad(vision.theta_star_rad, target_rad)) : 0.0;
    *theta_star_rad = wrap_2pi(target_rad);
    if (sonar_dev == 0.0 && vision_dev == 0.0) {
        return Controller::none;
    }
    if (vision_dev > sonar_dev) {
        *theta_star_rad = vision.theta_star_rad;
        return Controller::vision;
    }
    *theta_star_rad = sonar.theta_star_rad;
    return Controller::sonar;
}

Controller fuse_densities(const Vfh& sonar, const Vfh& vision, double target_rad, double heading_rad,
                          double previous_rad, bool cost, Steering* fused) {
    bool blocked[kSectors];
    const bool* sonar_blocked = sonar.steering_sectors();
    const bool* vision_blocked = vision.steering_sectors();
    for (int k = 0; k < kSectors; ++k) {
        blocked[k] = sonar_blocked[k] || vision_blocked[k];
    }
    const VfhConfig& rule = sonar.config();
    *fused = cost ? select_steering_by_cost(blocked, target_rad, heading_rad, previous_rad, rule.s_max,
                                            direction_cost_of(rule))
                  : select_steering(blocked, target_rad, heading_rad, rule.s_max);
    const int k_targ = sector_of(target_rad);
    if (!blocked[k_targ]) {
        return Controller::none;
    }
    const double sonar_share = sonar.smoothed_histogram()[k_targ] / rule.threshold;
    const double vision_share = vision.smoothed_histogram()[k_targ] / vision.config().threshold;
    return vision_share > sonar_share ? Controller::vision : Controller::sonar;
}

Pose2 frame_pose(const Pose2& odometry_pose, double v_mps, double omega_radps, double shift_s) {
    constexpr double kMaxShift_s = 0.2;  // a frame period (33 ms) and a report period, with room to spare
    const double dt_s = shift_s > kMaxShift_s ? kMaxShift_s : shift_s < -kMaxShift_s ? -kMaxShift_s : shift_s;
    // Over a few tens of milliseconds the arc is its chord along the heading.
    return Pose2{odometry_pose.x_m + v_mps * dt_s * std::cos(odometry_pose.theta_rad),
                 odometry_pose.y_m + v_mps * dt_s * std::sin(odometry_pose.theta_rad),
                 odometry_pose.theta_rad + omega_radps * dt_s};
}

Navigator::Navigator() { configure(NavigatorConfig{}); }

void Navigator::configure(const NavigatorConfig& config) {
    config_ = config;
    sonar_grid_.configure(config.sonar_grid);
    vision_grid_.configure(config.vision_grid);
    floor_grid_.configure(GridConfig{1, 15});
    sonar_vfh_.configure(config.sonar_vfh);
    vision_vfh_.configure(config.vision_vfh);
    planner_.configure(config.planner);
    mover_tracker_.configure(config.movers, config.vision);
    predicted_vision_.configure(config.vision_grid);
    reset();
}

void Navigator::reset() {
    sonar_grid_.clear();
    vision_grid_.clear();
    floor_grid_.clear();
    sonar_vfh_.reset();
    vision_vfh_.reset();
    no_path_cycles_ = 0;
    cycles_since_plan_ = 0;
    have_planned_ = false;
    sonar_taken_ = false;
    last_planned_ = false;
    last_relaxed_ = false;
    last_v_mps_ = 0.0;
    coast_estimate_mps_ = 0.0;
    fused_previous_rad_ = -1.0;
    mover_tracker_.reset();
    predicted_cells_ = 0;
    held_cycles_ = 0;
    held_count_ = 0;
    held_next_ = 0;
    cycles_since_progress_ = 0;
    best_distance_m_ = 1e300;
    planner_.forget_path();
}

namespace {

// The safety layer's tolerance for a cell beside the robot: driving on may
// bring it this much nearer (see free_along_m).
constexpr double kCloser_m = 0.02;
constexpr double kFreeCap_m = 2.0;

// How far the robot can drive straight on before its body, `reach_m` round
// its centre, meets the cell centred at (ox, oy) from it (heading cos c,
// sin s): the centre's distance along the line less the body's half-chord
// there; kFreeCap_m when the cell is behind or beside the line's reach.
double free_along_m(double ox, double oy, double c, double s, double reach_m) {
    const double along = ox * c + oy * s;
    const double across = std::fabs(-ox * s + oy * c);
    if (along <= 0.0 || across >= reach_m) {
        return kFreeCap_m;
    }
    // A cell already inside the reach beside the robot (a door's jamb as the
    // body passes it, a cell of doubt at a blue base's edge) is no reason to
    // stop when driving on brings it less than kCloser_m nearer (its distance
    // now against the closest approach, `across`): stopping there would
    // deadlock with a plan that goes straight on. What lies ahead still counts.
    const double distance_m = std::sqrt(ox * ox + oy * oy);
    if (distance_m < reach_m && distance_m - across < kCloser_m) {
        return kFreeCap_m;
    }
    return std::fmax(0.0, along - std::sqrt(reach_m * reach_m - across * across));
}

}  // namespace

// The safety layer's one question, for the safety and the squeeze radius
// in one pass over the active window: how far can the robot drive straight
// on before its body meets a cell either sensor is sure of?
void Navigator::clearance_ahead(const Pose2& pose, const HistogramGrid& vision, double* free_m, double* squeeze_free_m,
                                double* nearest_m) const {
    const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
    const int rx = cell_index(pose.x_m), ry = cell_index(pose.y_m);
    *free_m = kFreeCap_m;
    *squeeze_free_m = kFreeCap_m;
    double nearest2 = kFreeCap_m * kFreeCap_m;
    auto take = [&](int ix, int iy) {
        const double ox = cell_centre_m(ix) - pose.x_m, oy = cell_centre_m(iy) - pose.y_m;
        nearest2 = std::fmin(nearest2, ox * ox + oy * oy);
        *free_m = std::fmin(*free_m, free_along_m(ox, oy, c, s, config_.safety_radius_m));
        *squeeze_free_m = std::fmin(*squeeze_free_m, free_along_m(ox, oy, c, s, config_.squeeze_radius_m));
    };
    const uint8_t sonar_sure = config_.planner.sonar_occupied, camera_sure = config_.planner.vision_occupied;
    const bool same_window = sonar_grid_.origin_ix() == vision.origin_ix() &&
                             sonar_grid_.origin_iy() == vision.origin_iy();
    if (!same_window || sonar_sure == 0 || camera_sure == 0) {
        // (A threshold of 0 makes the cells outside the window obstacles: at() says 0 there.)
        for (int dy = -kHalfWindow; dy <= kHalfWindow; ++dy) {
            for (int dx = -kHalfWindow; dx <= kHalfWindow; ++dx) {
                const int ix = rx + dx, iy = ry + dy;
                if ((config_.sonar_enabled && sonar_grid_.at(ix, iy) >= sonar_sure) ||
                    (config_.vision_enabled && vision.at(ix, iy) >= camera_sure)) {
                    take(ix, iy);
                }
            }
        }
        *nearest_m = std::sqrt(nearest2);
        return;
    }
    // Cell by cell with at() this was a tenth of the navigator's time: the
    // marks are worked out a whole storage row at a time (a fixed-length
    // loop the compiler vectorizes), and the window's cells read from them;
    // a row or column outside the grids' window holds no obstacle (at()'s 0
    // is below both thresholds). The cells are taken in the same order.
    const uint8_t sonar_mark = config_.sonar_enabled ? sonar_sure : uint8_t{255};  // 255: never (a certainty is < 255)
    const uint8_t camera_mark = config_.vision_enabled ? camera_sure : uint8_t{255};
    FW_ASSERT(sonar_grid_.config().max_certainty < 255 && vision.config().max_certainty < 255);
    const int x_lo = std::max(rx - kHalfWindow, sonar_grid_.origin_ix());
    const int x_hi = std::min(rx + kHalfWindow, sonar_grid_.origin_ix() + kGridCells - 1);
    for (int dy = -kHalfWindow; dy <= kHalfWindow; ++dy) {
        const int iy = ry + dy;
        if (iy < sonar_grid_.origin_iy() || iy >= sonar_grid_.origin_iy() + kGridCells) {
            continue;
        }
        const uint8_t* sonar_row = sonar_grid_.storage_row(iy);
        const uint8_t* vision_row = vision.storage_row(iy);
        uint8_t marks[kGridCells];
        uint8_t any = 0;
        for (int k = 0; k < kGridCells; ++k) {
            marks[k] = static_cast<uint8_t>((sonar_row[k] >= sonar_mark) | (vision_row[k] >= camera_mark));
            any |= marks[k];
        }
        if (any == 0) {
            continue;
        }
        for (int ix = x_lo; ix <= x_hi; ++ix) {
            if (marks[HistogramGrid::storage_column(ix)] != 0) {
                take(ix, iy);
            }
        }
    }
    *nearest_m = std::sqrt(nearest2);
}

// The sonar cells that leave the robot less room ahead than the layer's
// clearance (and a cell of slack): the ones holding it still.
void Navigator::remember_blockers(const Pose2& pose) {
    const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
    const int rx = cell_index(pose.x_m), ry = cell_index(pose.y_m);
    const double holds_within_m = config_.min_clearance_m + kCellSize_m;
    for (int dy = -kHalfWindow; dy <= kHalfWindow; ++dy) {
        for (int dx = -kHalfWindow; dx <= kHalfWindow; ++dx) {
            const int ix = rx + dx, iy = ry + dy;
            if (sonar_grid_.at(ix, iy) < config_.planner.sonar_occupied) {
                continue;
            }
            const double ox = cell_centre_m(ix) - pose.x_m, oy = cell_centre_m(iy) - pose.y_m;
            if (free_along_m(ox, oy, c, s, config_.safety_radius_m) >= holds_within_m) {
                continue;
            }
            bool known = false;
            for (int k = 0; k < held_count_ && !known; ++k) {
                known = held_ix_[k] == ix && held_iy_[k] == iy;
            }
            if (!known) {
                held_ix_[held_next_] = ix;
                held_iy_[held_next_] = iy;
                held_next_ = (held_next_ + 1) % kMaxHeldCells;
                held_count_ = held_count_ < kMaxHeldCells ? held_count_ + 1 : kMaxHeldCells;
            }
        }
    }
}

// clear_under_body_m: the cells under the body are empty (both grids).
void Navigator::clear_under_body(const Pose2& pose) {
    const int reach = static_cast<int>(config_.clear_under_body_m / kCellSize_m) + 1;
    const int rx = cell_index(pose.x_m), ry = cell_index(pose.y_m);
    const double radius2 = config_.clear_under_body_m * config_.clear_under_body_m;
    for (int iy = ry - reach; iy <= ry + reach; ++iy) {
        for (int ix = rx - reach; ix <= rx + reach; ++ix) {
            const double ox = cell_centre_m(ix) - pose.x_m, oy = cell_centre_m(iy) - pose.y_m;
            if (ox * ox + oy * oy < radius2) {
                sonar_grid_.set(ix, iy, 0);
                vision_grid_.set(ix, iy, 0);
            }
        }
    }
}

namespace {

// The slowest approach to the goal under the safety layer: 5 cm/s covers the
// last centimetre in a fifth of a second and stops in a few millimetres.
constexpr double kGoalCreep_mps = 0.05;

Steering steering_at_target(double target_rad) {
    return Steering{target_rad, SteerKind::target_free, sector_of(target_rad), Valley{0, 0}, -1};
}

}  // namespace

// What the base may still be doing after a cycle commanded at v_mps: a
// command is reached at once (an upper bound while it speeds up), a lower
// one at brake_decel_mps2 (turn_only_below_mps).
void Navigator::note_commanded_speed(double v_mps) {
    coast_estimate_mps_ = std::fmax(v_mps, coast_estimate_mps_ - config_.brake_decel_mps2 * config_.cycle_s);
}

void Navigator::take_sonar(const Pose2& pose, const SonarSample* samples, int count) {
    // The grids move with the robot; then this cycle's readings go in.
    sonar_grid_.recenter(pose.x_m, pose.y_m);
    vision_grid_.recenter(pose.x_m, pose.y_m);
    floor_grid_.recenter(pose.x_m, pose.y_m);
    sonar_taken_cells_ = add_sonar_readings(sonar_grid_, config_.sonar, samples, count);
    sonar_taken_ = true;
    sonar_taken_pose_ = pose;
    sonar_taken_count_ = count;
}

NavOutput Navigator::step(const NavInput& input) {
    NavOutput out{};
    const Pose2& pose = input.pose;
    if (sonar_taken_) {
        // take_sonar() was given this cycle's pose and readings (a caller's error otherwise).
        FW_ASSERT(sonar_taken_pose_.x_m == pose.x_m && sonar_taken_pose_.y_m == pose.y_m &&
                  sonar_taken_pose_.theta_rad == pose.theta_rad && sonar_taken_count_ == input.sonar_count);
    } else {
        take_sonar(pose, input.sonar, input.sonar_count);
    }
    sonar_taken_ = false;
    out.sonar_cells_incremented = sonar_taken_cells_;
    if (input.new_frame) {
        // Where the camera was when it took the frame: its footprint, bare
        // floor and doubt go where its blue points went.
        const Pose2& camera = input.has_frame_pose ? input.frame_pose : pose;
        // The frame's blue points into cells, once for both readers: in the
        // tracker's square when it is on, else in the vision grid's window;
        // their extents across the cells for the spread rule alone.
        const bool tracking = config_.movers.horizon_s > 0.0;
        BlueCellCounts::Wanted wanted;
        wanted.square_cells = tracking ? kBlueSquareCells : config_.vision.window_cells;
        wanted.places = config_.vision.min_spread_m > 0.0;
        wanted.point_cells = tracking;
        blue_counts_.count(camera.x_m, camera.y_m, input.blue_points, input.blue_count, wanted);
        if (tracking) {
            // Which of the frame's blue bases move (the tracker keeps its own
            // last frame; the grid is read before this frame goes in).
            mover_tracker_.observe(blue_counts_, input.blue_points, input.blue_count, config_.cycle_s, camera.x_m,
                                   camera.y_m, camera.theta_rad, config_.camera_footprint, &vision_grid_);
        }
        out.vision_cells_incremented = vision_updater_.add_frame(vision_grid_, config_.vision, blue_counts_);
        if (config_.camera_clears_floor) {
            (void)vision_updater_.clear_floor(vision_grid_, floor_grid_, config_.vision, config_.camera_footprint,
                                              camera.x_m, camera.y_m, camera.theta_rad);
            if (config_.camera_doubt_m > 0.0) {
                (void)vision_updater_.mark_doubt_beside_blue(
                    vision_grid_, floor_grid_, config_.sonar_enabled ? &sonar_grid_ : nullptr, config_.vision,
                    config_.camera_footprint, config_.camera_doubt_m, config_.planner.vision_occupied, camera.x_m,
                    camera.y_m, camera.theta_rad, config_.robot_radius_m);
            }
            if ((config_.camera_doubt_depth_m > 0.0 || config_.camera_doubt_short_m > 0.0) && config_.sonar_enabled) {
                // This cycle's readings tell a short base from a tall one.
                (void)vision_updater_.mark_doubt_behind_short_blue(
                    vision_grid_, floor_grid_, sonar_grid_, input.sonar, input.sonar_count,
                    config_.camera_doubt_depth_m, config_.camera_doubt_short_m, config_.planner.vision_occupied,
                    camera.x_m, camera.y_m, config_.robot_radius_m);
            }
        }
    }

    if (config_.clear_under_body_m > 0.0) {
        clear_under_body(pose);
    }
    if (config_.movers.horizon_s > 0.0 && !input.new_frame) {
        mover_tracker_.coast(config_.cycle_s);
    }
    // What the plan and the safety layer take for the camera's grid: with a
    // mover moving, its way marked too (mover_tracker.hpp).
    predicted_cells_ = 0;
    const HistogramGrid* plan_vision = &vision_grid_;
    if (config_.movers.horizon_s > 0.0 && mover_tracker_.moving_count() > 0) {
        predicted_vision_ = vision_grid_;
        predicted_cells_ = mover_tracker_.stamp(&predicted_vision_, vision_grid_.config().max_certainty, pose.x_m,
                                                pose.y_m, config_.robot_radius_m + kCellSize_m);
        plan_vision = &predicted_vision_;
        cycles_since_plan_ = config_.plan_period_cycles;  // a mover's way changes by the cycle: plan now
    }

    out.theta_target_rad = target_direction_rad(pose, input.goal);
    out.distance_to_goal_m = distance_m(pose, input.goal);
    if (config_.use_planner) {
        ++cycles_since_plan_;
        if (cycles_since_plan_ >= config_.plan_period_cycles || !have_planned_) {
            have_planned_ = true;
            cycles_since_plan_ = 0;
            // What has held the robot is not floor a relaxed plan may cross,
            // whatever the camera saw (held_cycles), and no longer a cell
            // worth a look either: it is held at least at the certainty the
            // relaxed plan leaves alone (PlannerConfig::relaxed_unseen_below).
            const uint8_t confirmed = config_.planner.relaxed_unseen_below;
            for (int k = 0; k < held_count_; ++k) {
                floor_grid_.set(held_ix_[k], held_iy_[k], 0);
                if (sonar_grid_.at(held_ix_[k], held_iy_[k]) < confirmed) {
                    sonar_grid_.set(held_ix_[k], held_iy_[k], confirmed);
                }
            }
            // The region round the robot and the goal, then the whole window,
            // then the relaxed plan of last resort, in its own region (planner.hpp).
            // After a relaxed plan the strict tries most likely fail again:
            // asked first (the same plan; in the walled lab with the camera
            // 316 failed region searches of 2,700 cells each, 7 % of the run).
            const Planner::Outcome plan = planner_.plan_with_fallbacks(
                sonar_grid_, config_.sonar_enabled, *plan_vision, config_.vision_enabled, pose.x_m, pose.y_m,
                input.goal.x_m, input.goal.y_m, config_.camera_clears_floor ? &floor_grid_ : nullptr,
                !last_planned_ || last_relaxed_);
            last_planned_ = plan.planned;
            last_relaxed_ = plan.relaxed;
        }
        out.planned = last_planned_;
        out.relaxed_plan = last_relaxed_;
        no_path_cycles_ = out.planned ? 0 : no_path_cycles_ + 1;
        if (out.distance_to_goal_m < best_distance_m_ - config_.progress_m) {
            best_distance_m_ = out.distance_to_goal_m;
            cycles_since_progress_ = 0;
        } else {
            ++cycles_since_progress_;
        }
        out.stuck_rule = no_path_cycles_ >= config_.stuck_after_cycles        ? StuckRule::no_path
                         : cycles_since_progress_ >= config_.no_progress_cycles ? StuckRule::no_progress
                                                                                : StuckRule::none;
        out.stuck = out.stuck_rule != StuckRule::none;
        // Near the goal the goal itself is the waypoint.
        if (out.planned && out.distance_to_goal_m > config_.planner.lookahead_m &&
            planner_.waypoint(pose.x_m, pose.y_m, &out.waypoint.x_m, &out.waypoint.y_m)) {
            out.theta_target_rad = target_direction_rad(pose, out.waypoint);
        } else {
            out.waypoint = input.goal;
        }
    }
    if (config_.ignore_beyond_goal) {
        const double limit_m = std::hypot(input.goal.x_m - pose.x_m, input.goal.y_m - pose.y_m) + config_.goal_margin_m;
        sonar_vfh_.set_distance_limit(limit_m);
        vision_vfh_.set_distance_limit(limit_m);
    }
    if (config_.sonar_vfh.mask || config_.vision_vfh.mask) {
        // The tightest turn at the speed commanded last cycle (VfhConfig::mask).
        const double radius_m = config_.law.max_omega_radps > 0.0 ? last_v_mps_ / config_.law.max_omega_radps : 0.0;
        sonar_vfh_.set_turn_radius(radius_m);
        vision_vfh_.set_turn_radius(radius_m);
    }
    if (config_.sonar_vfh.lookahead || config_.vision_vfh.lookahead) {
        // VFH*'s nodes aim where theta_t* does: the plan's waypoint, or the goal.
        const Point2 aim = config_.use_planner ? out.waypoint : input.goal;
        sonar_vfh_.set_lookahead_goal(aim.x_m, aim.y_m, input.goal.x_m, input.goal.y_m);
        vision_vfh_.set_lookahead_goal(aim.x_m, aim.y_m, input.goal.x_m, input.goal.y_m);
    }
    out.sonar = config_.sonar_enabled
                    ? sonar_vfh_.update(sonar_grid_, pose.x_m, pose.y_m, pose.theta_rad, out.theta_target_rad)
                    : steering_at_target(out.theta_target_rad);
    out.vision = config_.vision_enabled
                     ? vision_vfh_.update(vision_grid_, pose.x_m, pose.y_m, pose.theta_rad, out.theta_target_rad)
                     : steering_at_target(out.theta_target_rad);
    out.sonar_deviation_rad = angle_diff_rad(out.sonar.theta_star_rad, out.theta_target_rad);
    out.vision_deviation_rad = angle_diff_rad(out.vision.theta_star_rad, out.theta_target_rad);
    bool fused_blocked = false;
    if (config_.fuse_densities && config_.sonar_enabled && config_.vision_enabled) {
        Steering fused{};
        out.controller = fuse_densities(sonar_vfh_, vision_vfh_, out.theta_target_rad, pose.theta_rad,
                                        fused_previous_rad_, config_.sonar_vfh.cost_selection, &fused);
        fused_blocked = fused.kind == SteerKind::blocked;
        fused_previous_rad_ = fused_blocked ? -1.0 : fused.theta_star_rad;
        out.theta_star_rad = fused.theta_star_rad;
    } else {
        out.controller = fuse_steering(out.sonar, config_.sonar_enabled, out.vision, config_.vision_enabled,
                                       out.theta_target_rad, &out.theta_star_rad);
    }

    out.arrived = goal_reached(config_.law, out.distance_to_goal_m);
    if (config_.use_planner && !config_.vfh_follows_plan) {
        // The plan already keeps the robot's width off what was mapped: it
        // steers, the VFH controllers only report (and the safety layer guards).
        out.theta_star_rad = out.theta_target_rad;
        out.controller = Controller::none;
    }
    // With the safety layer, a VFH controller that sees no free sector is
    // not a reason to stop: the layer stops the robot where it must.
    out.blocked = !config_.safety_layer && (fused_blocked ||
                                            (config_.sonar_enabled && out.sonar.kind == SteerKind::blocked) ||
                                            (config_.vision_enabled && out.vision.kind == SteerKind::blocked));
    if (out.arrived || out.blocked || out.stuck) {
        out.v_mps = 0.0;
        out.omega_radps = 0.0;
        last_v_mps_ = 0.0;
        note_commanded_speed(0.0);
        return out;
    }
    out.omega_radps = navigation_law_omega_radps(config_.law, pose.theta_rad, out.theta_star_rad);
    double v = goal_speed_mps(config_.law, out.distance_to_goal_m);
    const double floor_fraction = config_.min_speed_fraction;
    if (config_.slow_near_obstacles) {
        // VFH's V' = V (1 - min(h_c, h_m) / h_m), h_m the threshold.
        double ratio = 0.0;
        if (config_.sonar_enabled) {
            ratio = std::fmax(ratio, sonar_vfh_.density_at(pose.theta_rad) / config_.sonar_vfh.threshold);
        }
        if (config_.vision_enabled) {
            ratio = std::fmax(ratio, vision_vfh_.density_at(pose.theta_rad) / config_.vision_vfh.threshold);
        }
        v *= std::fmax(floor_fraction, 1.0 - std::fmin(1.0, ratio));
    }
    if (config_.slow_when_turning && config_.law.max_omega_radps > 0.0) {
        v *= std::fmax(floor_fraction, 1.0 - std::fabs(out.omega_radps) / config_.law.max_omega_radps);
    }
    if (config_.safety_layer) {
        double squeeze_free_m = 0.0;
        clearance_ahead(pose, *plan_vision, &out.free_ahead_m, &squeeze_free_m, &out.nearest_obstacle_m);
        if (config_.slow_by_clearance) {
            const double span_m = config_.clearance_far_m - config_.clearance_near_m;
            const double fraction =
                std::fmin(1.0, std::fmax(0.0, (out.nearest_obstacle_m - config_.clearance_near_m) / span_m));
            v = std::fmin(v, config_.clearance_slow_mps + (config_.law.cruise_speed_mps - config_.clearance_slow_mps) * fraction);
        }
        if (config_.relaxed_plan_mps > 0.0 && out.relaxed_plan) {
            // The relaxed plan crosses what a sensor reported, to look again
            // (planner.hpp), and what is about may be mapped only at the
            // last moment (glass answers the sonar only near square on): not
            // at the open floor's speed.
            v = std::fmin(v, config_.relaxed_plan_mps);
        }
        const double room_m = std::fmax(0.0, out.free_ahead_m - config_.min_clearance_m);
        const double squeeze_room_m = std::fmax(0.0, squeeze_free_m - config_.min_clearance_m);
        // Through a gap the plan found, the robot may squeeze at a crawl past
        // cells within the safety radius but outside the squeeze radius.
        v = std::fmin(v, std::fmax(std::sqrt(2.0 * config_.brake_decel_mps2 * room_m),
                                   std::fmin(config_.squeeze_speed_mps,
                                             std::sqrt(2.0 * config_.brake_decel_mps2 * squeeze_room_m))));
        // The goal too: at speed the law's linear slowdown inside 0.5 m asks
        // more braking than the base has (1 m/s to 0 in 0.5 m is 1 m/s^2), so
        // the robot would coast past; a creep speed keeps the last
        // centimetres short.
        const double to_stop_m = std::fmax(0.0, out.distance_to_goal_m - config_.law.stop_radius_m);
        v = std::fmin(v, std::fmax(kGoalCreep_mps, std::sqrt(2.0 * config_.brake_decel_mps2 * to_stop_m)));
        const double error_rad = std::fabs(angle_diff_rad(out.theta_star_rad, pose.theta_rad));
        const bool turn_in_place = error_rad > config_.turn_in_place_rad;
        v = turn_in_place ? 0.0 : v * std::cos(error_rad);
        note_commanded_speed(v);
        if (config_.turn_only_below_mps > 0.0 && turn_in_place && coast_estimate_mps_ > config_.turn_only_below_mps &&
            mover_tracker_.moving_count() == 0) {
            out.omega_radps = 0.0;  // brake straight first
        }
        // Held still facing its way (held_cycles): remember what holds it.
        constexpr double kStill_mps = 0.005;
        const bool held = config_.use_planner && config_.held_cycles > 0 && v < kStill_mps &&
                          error_rad <= config_.turn_in_place_rad;
        held_cycles_ = held ? held_cycles_ + 1 : 0;
        if (held && held_cycles_ >= config_.held_cycles) {
            held_cycles_ = 0;
            remember_blockers(pose);
            cycles_since_plan_ = config_.plan_period_cycles;  // plan again next cycle
        }
    }
    out.v_mps = v;
    last_v_mps_ = v;
    return out;
}

}  // namespace nav
}  // namespace app
