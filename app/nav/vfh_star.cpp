// VFH*: the look-ahead of VfhConfig::lookahead (see vfh.hpp). Ulrich and
// Borenstein, "VFH*: Local Obstacle Avoidance with Look-Ahead Verification"
// (ICRA 2000), as summarised in ../shared/docs/vfh-navigation.md section 1.3:
// the VFH+ candidates are projected one step d_s ahead, the histogram is
// built again there on the same grid, and A* over the tree, with the step
// costs discounted by lambda per level and a heuristic of the goal-direction
// terms alone (admissible), picks the first direction of the best branch.
#include <cmath>

#include "hal/assert.hpp"
#include "nav/angles.hpp"
#include "nav/vfh.hpp"

namespace app {
namespace nav {

void Vfh::set_lookahead_goal(double aim_x_m, double aim_y_m, double goal_x_m, double goal_y_m) {
    have_lookahead_goal_ = true;
    lookahead_goal_x_m_ = aim_x_m;
    lookahead_goal_y_m_ = aim_y_m;
    final_goal_x_m_ = goal_x_m;
    final_goal_y_m_ = goal_y_m;
}

Steering Vfh::lookahead(const HistogramGrid& grid, double x_m, double y_m, double heading_rad, double target_rad,
                        const Steering& plain) {
    FW_ASSERT(config_.lookahead_depth >= 1 && config_.lookahead_depth <= kMaxLookaheadDepth);
    FW_ASSERT(config_.lookahead_step_m > 0.0 && config_.lookahead_discount > 0.0);
    FW_ASSERT(config_.lookahead_max_nodes >= 1 && config_.lookahead_max_nodes <= kMaxLookaheadNodes);
    const int max_nodes = config_.lookahead_max_nodes;
    const DirectionCost cost = direction_cost_of(config_);
    const int depth_goal = config_.lookahead_depth;
    const double step_m = config_.lookahead_step_m;
    // The heuristic: from a node whose branch goes on and whose way in was
    // `direction`, any next step
    // c costs mu_1 |c - goal| + (mu_2 + mu_3) |c - direction| >= min(mu_1,
    // mu_2 + mu_3) |goal - direction| (the triangle inequality on the
    // circle), discounted to its level: admissible, so the first node popped
    // at the depth ends the cheapest branch.
    const double heuristic_weight = std::fmin(cost.target, cost.heading + cost.previous);
    // In [0, 2 pi), as every direction here: direction_cost() reads a
    // negative previous direction as "none".
    const auto goal_direction = [&](double px_m, double py_m) {
        return wrap_2pi(std::atan2(lookahead_goal_y_m_ - py_m, lookahead_goal_x_m_ - px_m));
    };
    // A node that ends its branch (the depth, the aim within a step, the
    // grid's edge: see the search) has nothing left to pay.
    const auto ends_branch = [&](double px_m, double py_m, int depth) {
        const int ix = cell_index(px_m), iy = cell_index(py_m);
        return depth >= depth_goal ||
               std::hypot(lookahead_goal_x_m_ - px_m, lookahead_goal_y_m_ - py_m) <= step_m ||
               !grid.contains(ix - kHalfWindow, iy - kHalfWindow) || !grid.contains(ix + kHalfWindow, iy + kHalfWindow);
    };
    const auto heuristic = [&](const LookaheadNode& node) {
        if (node.ends_branch) {
            return 0.0;
        }
        return std::pow(config_.lookahead_discount, node.depth) * heuristic_weight *
               std::fabs(angle_diff_rad(goal_direction(node.x_m, node.y_m), node.direction_rad));
    };
    // The limit beyond the goal (set_distance_limit) moves with each node:
    // the same margin past the goal (the mission's, not the aim) as the robot's.
    const double goal_distance_m = std::hypot(final_goal_x_m_ - x_m, final_goal_y_m_ - y_m);
    const double beyond_margin_m = distance_limit_m_ < 0.0 ? -1.0 : distance_limit_m_ - goal_distance_m;
    const double a = config_.b_per_m * kWindowMaxDistance_m;

    // The step itself crosses no cell of mask_certainty or more (sampled
    // every half cell): VFH's histogram weighs a near wall by few cells.
    const auto step_is_clear = [&](const HistogramGrid& g, double px_m, double py_m, double direction_rad) {
        constexpr int kSamples = 2 * 10;  // up to a 1 m step at half-cell spacing
        const int samples = static_cast<int>(std::fmin(kSamples, std::ceil(step_m / (0.5 * kCellSize_m))));
        for (int k = 1; k <= samples; ++k) {
            const double t_m = step_m * k / samples;
            if (g.at(cell_index(px_m + t_m * std::cos(direction_rad)), cell_index(py_m + t_m * std::sin(direction_rad))) >=
                config_.mask_certainty) {
                return false;
            }
        }
        return true;
    };

    int count = 0;
    const auto add_node = [&](double px_m, double py_m, double direction_rad, double g, int depth, int first) {
        if (count >= max_nodes) {
            return;
        }
        LookaheadNode& node = nodes_[count++];
        node = LookaheadNode{px_m + step_m * std::cos(direction_rad), py_m + step_m * std::sin(direction_rad),
                             direction_rad, g, 0.0, depth, first, true, false};
        node.ends_branch = ends_branch(node.x_m, node.y_m, node.depth);
        node.f = node.g + heuristic(node);
    };

    // The root: the robot's own mask (hysteresis and mask included) and its
    // cost terms (the heading, the last choice).
    const int root_count = steering_candidates(steering_blocked_, target_rad, config_.s_max, root_candidates_);
    for (int k = 0; k < root_count; ++k) {
        const double c = root_candidates_[k].direction_rad;
        if (!step_is_clear(grid, x_m, y_m, c)) {
            continue;
        }
        add_node(x_m, y_m, c, direction_cost(c, target_rad, heading_rad, previous_theta_rad_, cost), 1, k);
    }

    double h[kSectors];
    double hs[kSectors];
    bool blocked[kSectors];
    Candidate candidates[kMaxCandidates];
    int reached = -1;
    // Bounded: every pass closes one node, and nodes are never reopened.
    for (int pass = 0; pass < kMaxLookaheadNodes; ++pass) {
        int best = -1;
        for (int n = 0; n < count; ++n) {
            if (nodes_[n].open && (best < 0 || nodes_[n].f < nodes_[best].f - 1e-12)) {
                best = n;
            }
        }
        if (best < 0) {
            break;  // every branch is a dead end
        }
        LookaheadNode node = nodes_[best];
        nodes_[best].open = false;
        // The depth, the aim within a step, or the edge of what the grid
        // holds: the branch is as good as the look-ahead can tell.
        if (node.ends_branch) {
            reached = best;
            break;
        }
        const int ix = cell_index(node.x_m);
        const int iy = cell_index(node.y_m);
        const double limit_m =
            beyond_margin_m < 0.0 ? -1.0
                                  : std::hypot(final_goal_x_m_ - node.x_m, final_goal_y_m_ - node.y_m) + beyond_margin_m;
        polar_histogram_at(grid, ix, iy, limit_m < 0.0 ? -1.0 : a - config_.b_per_m * limit_m, h);
        smooth_polar_histogram(h, hs, config_.smoothing_l);
        for (int k = 0; k < kSectors; ++k) {
            blocked[k] = hs[k] >= config_.threshold;
        }
        const double node_target_rad = goal_direction(node.x_m, node.y_m);
        const int n_candidates = steering_candidates(blocked, node_target_rad, config_.s_max, candidates);
        const double discount = std::pow(config_.lookahead_discount, node.depth);
        for (int k = 0; k < n_candidates; ++k) {
            const double c = candidates[k].direction_rad;
            if (std::fabs(angle_diff_rad(c, node.direction_rad)) > kMaxLookaheadTurn_rad) {
                continue;  // a projected path does not turn back
            }
            if (!step_is_clear(grid, node.x_m, node.y_m, c)) {
                continue;  // a near wall's few cells may leave its sector free
            }
            const double step_cost = direction_cost(c, node_target_rad, node.direction_rad, node.direction_rad, cost);
            add_node(node.x_m, node.y_m, c, node.g + discount * step_cost, node.depth + 1, node.first);
        }
    }
    lookahead_nodes_ = count;
    lookahead_cost_ = 0.0;
    if (reached < 0) {
        // No branch reached the depth: keep the plain cost rule's choice (a
        // trap wider than the look-ahead, or the budget spent).
        return plain;
    }
    lookahead_found_ = true;
    lookahead_cost_ = nodes_[reached].g;
    const Candidate& first = root_candidates_[nodes_[reached].first];
    Steering steering = plain;
    steering.theta_star_rad = wrap_2pi(first.direction_rad);
    steering.kind = first.kind;
    steering.valley = first.valley;
    steering.near_sector = first.near_sector;
    return steering;
}

}  // namespace nav
}  // namespace app
