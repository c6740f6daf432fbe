// The navigation methods beyond the thesis: see methods.hpp.
#include "nav/methods.hpp"

namespace app {
namespace nav {

// The options beyond the thesis, one at a time (README, "Navigation").
void apply_sonar_model(NavigatorConfig* config) {
    // HIMM with the cone: +4 at a near echo (+1 beyond 1.2 m, where a 15 deg
    // beam is 0.3 m wide), capped at 15; the cone before the echo -1, and a
    // silent sonar's cone -1 out to 1 m (not farther: glass met at a steep
    // angle is silent too).
    config->sonar_grid.increment = 4;
    config->sonar_grid.max_certainty = 15;
    config->sonar.clear_cone = true;  // (clear_cone supersedes clear_along_beam)
    config->sonar.clear_amount = 1;
    config->sonar.clear_on_no_echo = true;
    config->sonar.no_echo_clear_range_m = 1.0;
    config->sonar.weigh_by_range = true;
    config->sonar.far_range_m = 1.2;
    config->sonar.far_increment = 1;
}

void apply_planner(NavigatorConfig* config) {
    // A plan on the fused grids (planner.hpp), re-planned five times a
    // second, steers; the VFH controllers still run and report.
    config->use_planner = true;
    config->vfh_follows_plan = false;
    config->plan_period_cycles = 2;  // 5 Hz; the safety layer still runs at 10
}

void apply_safety(NavigatorConfig* config) {
    // The safety layer caps the speed by the free distance ahead, and the
    // speed adapts to the clearance: up to 1 m/s (the B21r's limit) in the
    // open, 0.3 m/s next to obstacles.
    config->safety_layer = true;
    // Held still for 1 s facing a way the plan takes and the layer refuses:
    // what holds it is not crossable floor (NavigatorConfig::held_cycles).
    config->held_cycles = 10;
    config->slow_by_clearance = true;
    config->clearance_slow_mps = 0.3;
    // A relaxed plan at 0.6 m/s at most: in the walled lab with the camera,
    // one at 0.9 m/s met a glass pane the sonar mapped 0.16 m off, too late
    // to stop (coasting at 0.5 m/s^2 from 0.9 m/s takes 0.8 m; from 0.6,
    // 0.36 m). Measured over eight simulation seeds of that world: 3
    // collisions at 1 m/s, none at 0.6 (nor at 0.3 or 0.45, but those cost
    // the fields 5 of 100: approaches that slow time out).
    config->relaxed_plan_mps = 0.6;
    config->law.cruise_speed_mps = 1.0;
    // A turn on the spot waits until the base is below 0.6 m/s: a plan
    // flipping at 0.95 m/s turned the robot while it coasted 0.9 m, into a
    // box beside it (rooms 602 and 913 of those the benchmark does not
    // draw). Measured (five simulation seeds): rooms 1000 of 1000, rooms
    // 201-800 2,993 of 3,000, no collision in either, the mover sweep as before
    // (movers are exempt), the fields 450 of 500 against 454; at 0.2 m/s
    // the fields 436.
    config->turn_only_below_mps = 0.6;
}

void apply_best_method(NavigatorConfig* config) {
    // What was measured to be needed beyond the thesis (README, "Navigation";
    // tools/nav_bench.py measures it against the seed method): the square
    // window's far cells (a room's wall behind the goal) no longer block the
    // target; the sonar model; the camera's bare floor; the plan; the safety
    // layer and the speed.
    config->ignore_beyond_goal = true;
    apply_sonar_model(config);
    config->camera_clears_floor = true;
    apply_planner(config);
    // The camera's map where it was taken and without slivers (README
    // "Navigation"; nav.pose_at_frame, nav.camera_min_spread_m): the frame's
    // own pose for its blue points, footprint, floor and doubt (turning on
    // the spot, a base 1.6 m off fell 8.4 cm short of its face, 1.7 cm with
    // it), and a cell blue only when its points spread 2 cm across it (a
    // base's edge on a cell border, every 0.3 m in the fields, puts a sliver
    // into the next cell). Fields 87 of 100 against 83; rooms 200 of 200
    // still, 197 of 200 at 0.10 m/s (199 without), no collision anywhere.
    config->pose_at_frame_time = true;
    config->vision.min_spread_m = 0.02;
    // The look rule: a relaxed plan may go and look at a sonar cell the
    // camera has not looked at yet and fewer than two near echoes hold
    // (below 8), the fields' 0.75 m ways smeared shut from afar
    // (PlannerConfig::relaxed_unseen_below); and the body rule: the cells
    // under the body are empty (NavigatorConfig::clear_under_body_m). Fields
    // 90, 91, 90, 91, 89 of 100 at simulation seeds 1-5 against 87, 86, 87,
    // 88, 86; suite 14/14 and rooms 200/200 as before, no collision.
    config->planner.relaxed_unseen_below = 8;
    config->clear_under_body_m = 0.18;
    // Not on: the sonar smear rule (nav.smear_floor_frames 3,
    // nav.smear_reach_m 0.3; PlannerConfig::smear_floor_frames) takes the
    // fields from 87 to 90 of 100 at the benchmark's seed (88 and 87 against
    // 86 and 87 at simulation seeds 2 and 3) with no collision, but in the
    // 1.2 m corridor the plan's map flickers and the heading's standard
    // deviation is 3.7 deg, over issue 6's 3 (2.95 without).
    // Obstacles that move: the way a blue base seen moving takes over the
    // next 5 s is an obstacle (mover_tracker.hpp; nav.mover_horizon_s).
    // The crossing sweep: 52 of 64 reached and 12 collisions, against 37
    // and 27 without.
    config->movers.horizon_s = 5.0;
    apply_safety(config);
}

}  // namespace nav
}  // namespace app
