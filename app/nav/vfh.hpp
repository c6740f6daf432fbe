//! \file vfh.hpp
//! The Vector Field Histogram (thesis section 5.3.2, eqs. 5.5-5.11): the
//! active window of the histogram grid mapped to a polar histogram of 72
//! sectors, smoothed, cut into valleys by a threshold, and the steering angle
//! taken in the valley nearest the target.
//!
//! Geometry. The active window is the 33 x 33 cells centred on the robot's
//! cell (section 5.3.1: w_s = 33, 10 cm cells). As in VFH the robot is taken
//! at its cell's centre, so a window cell at offset (i, j) cells has d =
//! 0.1 sqrt(i^2 + j^2) m and beta = atan2(j, i) (eq. 5.6), both fixed: they
//! and the sector k = floor(beta / alpha) (eq. 5.7) are tabulated once in
//! configure(), and the per-cycle loop only multiplies c^2 by a table entry.
//! The robot's own cell has no direction and contributes nothing (the sonar
//! band starts 0.46 m from the centre and the camera's floor 0.77 m ahead, so
//! it never holds a reading). Sectors are in the world frame, k = 0 along +x,
//! CCW; sector k spans [k alpha, (k + 1) alpha).
//!
//! The magnitude constants a and b (eq. 5.5). The thesis requires
//! a - b d_max = 0 with d_max = sqrt(2) (w_s - 1) / 2 = 16 sqrt(2) cells
//! = 2.2627 m, and quotes thresholds of 70,000 (sonar) and 40,000 (vision),
//! but not a or b. We take d in centimetres with b = 1 per cm, the unit the
//! thesis states its lengths in (10 cm cells, 10 cm/s, 27 cm, 50 cm):
//! b = 100 m^-1 and a = b d_max = 226.27. Then with the cap of 50:
//! - a single cell at full certainty (c^2 = 2500) at distance d has
//!   m = 2500 (226.27 - d_cm), and after eq. 5.9 its peak is 6/11 of that.
//!   It blocks the sonar controller (70,000) inside 1.75 m and the vision
//!   controller (40,000) inside 1.97 m: confirmed obstacles are seen as they
//!   enter the window, and vision, with the lower threshold, sees "the same
//!   object faster ... and avoids it in a wider field" (section 5.5);
//! - cells of low certainty never block on their own: c = 20 would need to
//!   be closer than 0 m for the sonar threshold, which is the noise rejection
//!   of the quadratic term the thesis describes;
//! - a metre away, a capped cell fills its own sector and +/- 3 neighbours
//!   above 70,000 after smoothing, about the robot's half-width (0.26 m) seen
//!   from there, so gaps of two diameters stay open.
//! With d in cells (b = 1 per cell) the same thresholds could never be
//! reached by one cell (peak 6/11 x 2500 x 21.6 = 29,500), and with the
//! magnitude normalised to 1 they would be unreachable by any window; both
//! would make the thesis' numbers meaningless. b is a config value (a follows
//! from it); scaling b by s scales every threshold's meaning by 1/s.
//!
//! Smoothing (eq. 5.9), circular, divided by 2l + 1 as written (the weights
//! sum to (l + 1)^2, so a flat histogram grows by 36/11 for l = 5).
//!
//! Steering. A sector is free when its smoothed density is below the
//! threshold; a valley is a maximal circular run of free sectors (a run may
//! wrap across sector 71/0). Then, in this order:
//! - the target sector k_targ = floor(theta_t* / alpha) is free: steer at
//!   theta_t* itself ("If there is no obstacle in its path, the output of the
//!   VFH controller will be equal to theta_t*", section 5.5);
//! - else take the valley nearest k_targ (circular distance to its nearer
//!   border); its border sector nearest k_targ is k_n. The valley is wide
//!   when it has at least S_max = 18 sectors: k_f = k_n + S_max (eq. 5.10,
//!   into the valley) and theta* = (k_n + k_f) / 2 (eq. 5.11), i.e. S_max / 2
//!   sectors in from the valley's near edge. A narrow valley is steered
//!   through its middle (eq. 5.11 with k_f its far border). Angles are taken
//!   at the sector edges (the valley of sectors s..e spans [s alpha,
//!   (e + 1) alpha)), which keeps left and right symmetric and makes the two
//!   rules meet at a width of S_max;
//! - no free sector at all: "blocked" (the navigator stops).
//! Ties (two valleys or two borders equally near the target) go to the one
//! nearer the current heading, then to the counterclockwise one.
//!
//! Options beyond the thesis (off by default; section "Options" below).
#pragma once

#include <cstdint>

#include "nav/histogram_grid.hpp"

namespace app {
namespace nav {

constexpr int kWindowCells = 33;                //!< w_s (section 5.3.1)
constexpr int kHalfWindow = kWindowCells / 2;   //!< 16
constexpr int kWindowCellCount = kWindowCells * kWindowCells;
constexpr int kSectors = 72;                    //!< n (section 5.3.2)
constexpr double kSectorWidth_rad = 2.0 * 3.14159265358979323846 / kSectors;  //!< alpha = 5 deg
constexpr int kMaxSmoothingL = 10;
constexpr int kMaxValleys = kSectors / 2;       //!< runs are separated by blocked sectors
//! d_max = sqrt(2) (w_s - 1) / 2 cells, in metres: 2.2627 m.
constexpr double kWindowMaxDistance_m = 1.41421356237309504880 * (kWindowCells - 1) / 2.0 * kCellSize_m;

static_assert(kHalfWindow + 1 < kGridCells / 2, "the active window must fit inside the scrolling grid");

struct VfhConfig {
    //! Valleys are the sectors whose smoothed density is below this: 70,000
    //! for sonar, 40,000 for vision (section 5.5).
    double threshold = 70000.0;
    //! b of eq. 5.5 per metre; a = b d_max so that a - b d_max = 0 (see the
    //! header for why 100 m^-1, i.e. d in centimetres).
    double b_per_m = 100.0;
    //! l of eq. 5.9: 5 (section 5.3.2); 0 disables the smoothing.
    int smoothing_l = 5;
    //! S_max: 18 sectors (section 5.3.2).
    int s_max = 18;

    // ---- Options (not in the thesis; off by default) ----
    //! VFH+ enlargement: each cell fills every sector within
    //! gamma = asin((robot_radius + safety) / d) of its direction, so the
    //! robot's width is geometric instead of implicit in l.
    bool enlarge = false;
    double robot_radius_m = 0.26;  //!< the B21r's 52 cm diameter
    double safety_margin_m = 0.05;
    //! Two-threshold hysteresis (VFH+): a sector becomes blocked above
    //! threshold and free again only below hysteresis_low_fraction x
    //! threshold; in between it keeps last cycle's state.
    bool hysteresis = false;
    double hysteresis_low_fraction = 0.6;
    //! VFH+ masked polar histogram (issue 8 item 2; Ulrich and Borenstein,
    //! 1998): at speed v the robot turns on circles of radius r = v /
    //! omega_max to either side (Vfh::set_turn_radius); a cell of certainty
    //! mask_certainty or more closer than r + robot_radius + safety_margin to
    //! the left circle's centre bars every heading left of the cell's own
    //! direction, and likewise on the right. Masked sectors are blocked for
    //! the steering rule (not for the hysteresis state). A synchro drive at
    //! rest (r = 0) masks only behind cells inside its own enlarged radius.
    bool mask = false;
    uint8_t mask_certainty = 4;
    //! VFH+ direction cost (issue 8 item 3) instead of the valley nearest
    //! the target: the candidates are the target direction when its sector
    //! is free, a wide valley's two directions S_max / 2 in from its borders
    //! and a narrow valley's middle; the one with the least
    //! cost_target |c - target| + cost_heading |c - heading| +
    //! cost_previous |c - previous choice| wins (angles on the circle, in
    //! radians). 5, 2, 2 are the VFH+ paper's goal-oriented weights
    //! (mu_1 > mu_2 + mu_3).
    bool cost_selection = false;
    double cost_target = 5.0;
    double cost_heading = 2.0;
    double cost_previous = 2.0;
    //! VFH* look-ahead (issue 8 item 4; Ulrich and Borenstein, ICRA 2000):
    //! each candidate direction (as for cost_selection) is followed
    //! lookahead_step_m to a projected position, where the binary histogram
    //! of the same grid gives that node's candidates, to lookahead_depth
    //! steps (d_t = n_g d_s). A* over that tree, a step's cost the direction
    //! cost above discounted by lookahead_discount per level, picks the first
    //! direction of the cheapest branch that reaches the depth (or the goal,
    //! set_lookahead_goal). A branch whose node has no way on within
    //! kMaxLookaheadTurn_rad of the way it came is a dead end and is dropped:
    //! of two gaps alike from here, the one that leads on wins. No step
    //! crosses a cell of mask_certainty or more, so n_g = 1 is the direction
    //! cost over the candidates whose first step is clear. The nodes'
    //! histograms use the threshold without hysteresis or mask (those are the
    //! robot's state, not the node's). It steers only where the VFH steering
    //! is used: not under fuse_densities, nor with the planner's waypoint as
    //! theta* (best), where it would only be reported.
    bool lookahead = false;
    int lookahead_depth = 3;          //!< n_g: 1.5 m ahead with the step below
    double lookahead_step_m = 0.5;    //!< d_s: about the B21r's diameter (0.52 m)
    double lookahead_discount = 0.8;  //!< lambda: nearer steps count more
    int lookahead_max_nodes = 96;     //!< the budget, <= kMaxLookaheadNodes
};

//! VFH*'s bounds: the deepest tree, the nodes one search may create (each
//! costs one polar histogram of the window, about 3 us), and the sharpest
//! turn between a node and its children (a projected path does not reverse).
constexpr int kMaxLookaheadDepth = 5;
constexpr int kMaxLookaheadNodes = 96;  // VfhConfig::lookahead_max_nodes' bound
constexpr double kMaxLookaheadTurn_rad = 1.5707963267948966;  // 90 deg

//! The weights of the VFH+ direction cost (VfhConfig::cost_selection).
struct DirectionCost {
    double target;
    double heading;
    double previous;
};

inline DirectionCost direction_cost_of(const VfhConfig& config) {
    return DirectionCost{config.cost_target, config.cost_heading, config.cost_previous};
}

//! VFH+'s g(c) = mu_1 |c - target| + mu_2 |c - heading| + mu_3 |c - previous|
//! (angles on the circle, radians); `previous_rad` < 0 leaves its term out.
double direction_cost(double c_rad, double target_rad, double heading_rad, double previous_rad,
                      const DirectionCost& cost);

enum class SteerKind : uint8_t {
    target_free,    //!< the target sector is free: theta* = theta_t*
    wide_valley,    //!< S_max / 2 in from the near border (eqs. 5.10-5.11)
    narrow_valley,  //!< the middle of the valley
    blocked,        //!< no free sector: theta* = theta_t*, and the navigator stops
};

const char* steer_kind_text(SteerKind kind);

struct Valley {
    int start;  //!< first sector (counterclockwise order), 0..71
    int width;  //!< number of sectors, 1..72 (72: the whole circle is free)
};

struct Steering {
    double theta_star_rad;  //!< in [0, 2 pi)
    SteerKind kind;
    int target_sector;  //!< k_targ
    Valley valley;      //!< the chosen valley (width 0 when none)
    int near_sector;    //!< k_n (-1 when target_free or blocked)
};

//! The sector of a direction, eq. 5.7 (any angle; wrapped first).
int sector_of(double angle_rad);

//! Eq. 5.9, circular, with l = smoothing_l (0: a copy).
void smooth_polar_histogram(const double* h, double* smoothed, int smoothing_l);

//! The valleys (maximal circular runs of free sectors) of a blocked mask,
//! in counterclockwise order starting from the first run after a blocked
//! sector. Returns their number (0 when everything is blocked; one valley of
//! 72 when nothing is).
int find_valleys(const bool* blocked, Valley* valleys, int max_valleys);

//! The steering rule of section 5.3.2 on a blocked mask (see the header).
Steering select_steering(const bool* blocked, double target_rad, double heading_rad, int s_max);

//! A candidate direction of the VFH+ cost rule: the target when its sector
//! is free, a wide valley's two directions S_max / 2 in from its borders, a
//! narrow valley's middle.
struct Candidate {
    double direction_rad;
    SteerKind kind;
    Valley valley;
    int near_sector;
};
constexpr int kMaxCandidates = 2 * kMaxValleys + 1;

//! The candidates of a blocked mask, counterclockwise from the first valley
//! (the target first in its own valley). Returns their number (0: blocked).
int steering_candidates(const bool* blocked, double target_rad, int s_max, Candidate* out);

//! The VFH+ rule on a blocked mask: the candidate of least cost (see
//! VfhConfig::cost_selection). `previous_rad` < 0: no previous choice (its
//! term is left out). Ties go to the candidate found first
//! (counterclockwise from the first valley).
Steering select_steering_by_cost(const bool* blocked, double target_rad, double heading_rad, double previous_rad,
                                 int s_max, const DirectionCost& cost);

//! One VFH controller: its tables, its polar histograms and (for the
//! hysteresis option) its last blocked mask. About 16 KB; the firmware keeps
//! it static.
class Vfh {
public:
    Vfh();

    //! Builds the tables (the only trigonometry) and resets the state.
    void configure(const VfhConfig& config);
    const VfhConfig& config() const { return config_; }

    //! Forgets the hysteresis state.
    void reset();

    //! One cycle: eqs. 5.5-5.8 on the active window around the robot (the
    //! grid must have been recentred on it), eq. 5.9, the threshold and the
    //! steering rule.
    Steering update(const HistogramGrid& grid, double x_m, double y_m, double heading_rad, double target_rad);

    //! Option beyond the thesis: cells farther than `max_distance_m` from the
    //! robot add nothing to the polar histogram (the navigator passes the
    //! goal's distance plus the robot's radius, so what lies beyond the goal
    //! cannot block the way to it; the square window's corners reach 2.3 m).
    //! A negative value, the default, keeps the whole window (the thesis).
    void set_distance_limit(double max_distance_m);

    //! With the mask option: the radius of the tightest turn at the robot's
    //! speed, v / omega_max, for the next update() (0 until set).
    void set_turn_radius(double radius_m);

    //! With the lookahead option: where the target direction points (the
    //! aim: the goal, or the plan's waypoint) and the mission's goal, for the
    //! next update(): each node's own target direction is towards the aim, a
    //! node within one step of it ends its branch, and the distance limit
    //! (set_distance_limit) moves with each node past the goal. Unset (or
    //! after configure()), the look-ahead is not run.
    void set_lookahead_goal(double aim_x_m, double aim_y_m, double goal_x_m, double goal_y_m);
    //! The last update's look-ahead: the nodes it created (0 when it did not
    //! run), and whether a branch reached the depth or the goal (false: every
    //! branch ended in a dead end, or the node budget ran out first, and the
    //! plain cost rule steered).
    int lookahead_nodes() const { return lookahead_nodes_; }
    bool lookahead_found() const { return lookahead_found_; }
    //! The chosen branch's discounted cost (0 when none was found).
    double lookahead_cost() const { return lookahead_cost_; }

    const double* polar_histogram() const { return h_; }      //!< h_k, eq. 5.8
    const double* smoothed_histogram() const { return hs_; }  //!< h^_k, eq. 5.9
    const bool* blocked_sectors() const { return blocked_; }
    //! What the steering rule saw: blocked_sectors(), plus the mask option's
    //! sectors out of reach at the robot's speed.
    const bool* steering_sectors() const { return steering_blocked_; }
    //! The smoothed density in the sector of a direction.
    double density_at(double angle_rad) const { return hs_[sector_of(angle_rad)]; }
    //! The table entries of a window cell at offset (i, j) cells from the
    //! robot's (for the tests): its sector and a - b d.
    int table_sector(int i, int j) const { return sector_[table_index(i, j)]; }
    double table_weight(int i, int j) const { return weight_[table_index(i, j)]; }

private:
    static int table_index(int i, int j) { return (j + kHalfWindow) * kWindowCells + (i + kHalfWindow); }
    //! Eqs. 5.5-5.8 round cell (ix, iy) into h, cells whose a - b d is below
    //! min_weight left out.
    void polar_histogram_at(const HistogramGrid& grid, int ix, int iy, double min_weight, double* h) const;
    void mask_turns(const HistogramGrid& grid, int robot_ix, int robot_iy, double heading_rad);
    //! VFH* (vfh_star.cpp): the root's candidates on steering_blocked_.
    Steering lookahead(const HistogramGrid& grid, double x_m, double y_m, double heading_rad, double target_rad,
                       const Steering& plain);

    //! A node of the look-ahead tree.
    struct LookaheadNode {
        double x_m;
        double y_m;
        double direction_rad;  //!< the step's direction into the node
        double g;              //!< the discounted costs of the steps to it
        double f;              //!< g + the heuristic
        int depth;             //!< 1 for the root's children
        int first;             //!< the root candidate its branch starts with
        bool open;
        bool ends_branch;  //!< the depth, the aim within a step, or the grid's edge
    };

    VfhConfig config_;
    // What the window's tables were built from (configure()): a configure()
    // with the same four builds the same tables and skips them.
    bool tables_built_ = false;
    double tables_b_per_m_ = 0.0;
    double tables_enlarge_m_ = 0.0;  // robot_radius_m + safety_margin_m
    bool tables_enlarge_ = false;
    double min_weight_ = -1.0;  // cells whose a - b d is below this are past the distance limit
    double weight_[kWindowCellCount];  //!< a - b d per window cell (0 for the centre)
    uint8_t sector_[kWindowCellCount];  //!< eq. 5.7 per window cell
    uint8_t first_sector_[kWindowCellCount];  //!< enlargement: first sector covered
    uint8_t sector_span_[kWindowCellCount];   //!< enlargement: sectors covered
    double h_[kSectors];
    double hs_[kSectors];
    bool blocked_[kSectors];
    bool steering_blocked_[kSectors];
    double turn_radius_m_ = 0.0;
    double previous_theta_rad_ = -1.0;  // the cost rule's previous choice (-1: none yet)
    double distance_limit_m_ = -1.0;    // set_distance_limit's, or -1
    bool have_lookahead_goal_ = false;
    double lookahead_goal_x_m_ = 0.0;
    double lookahead_goal_y_m_ = 0.0;
    double final_goal_x_m_ = 0.0;
    double final_goal_y_m_ = 0.0;
    int lookahead_nodes_ = 0;
    bool lookahead_found_ = false;
    double lookahead_cost_ = 0.0;
    LookaheadNode nodes_[kMaxLookaheadNodes];
    Candidate root_candidates_[kMaxCandidates];
};

}  // namespace nav
}  // namespace app
