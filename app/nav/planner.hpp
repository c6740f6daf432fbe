//! \file planner.hpp
//! Not getting trapped (issue 8 item 4, the thesis' own future work, section
//! 6): a global plan on the grids the robot has built, which the local
//! controller follows.
//!
//! The cost map. Both histogram grids share one window (the navigator
//! recentres them on the same pose), so a window cell is an obstacle when
//! either sensor is sure enough of it: sonar certainty >= sonar_occupied or
//! camera certainty >= vision_occupied (the fused grid). Every obstacle cell
//! stamps a disc around it:
//! - cells whose centre is closer than lethal_radius_m are impassable: the
//!   robot's radius (0.26 m), plus the half-diagonal of a 10 cm cell (the
//!   obstacle can be anywhere in its cell), less a little so that the 0.75 m
//!   corridors of the cellular-automaton fields stay open on the grid;
//! - out to clearance_band_m a cost that falls linearly from
//!   clearance_cost_per_cell to 0 keeps the path off the obstacles where
//!   there is room, and down the middle of a passage where there is not.
//! A wide sonar beam smears a doorway's jambs into the opening from afar
//! (the nearest reflector anywhere in the 15 deg cone answers), so a door
//! 2 m away can look closed; when no plan exists, a relaxed one (inside a
//! narrower region round the robot and the goal) lets the robot cross sonar cells at
//! a high cost, which brings it close enough for beams to pass through the
//! opening and clear it. The camera's cells stay
//! impassable, and the navigator's safety layer still stops the robot short
//! of anything mapped.
//! Unknown cells are free: the plan is optimistic and re-planned as the grid
//! fills, which is what finds the way out of a U-shaped trap.
//!
//! The plan. A search from the goal (8-connected, straight steps 10,
//! diagonal 14, plus the band cost of the cell entered) gives the cells it
//! settles their cost to the goal; it is A* towards the robot's cell (the
//! octile distance as the heuristic; the cells wait in a ring of buckets,
//! one priority each, in line within one) and stops when that cell is
//! settled, inside a region round the robot and the goal. Between re-plans the robot
//! follows the last plan from wherever it now is. A goal outside the window is replaced by the
//! window cell nearest to it along the line from the robot (the window is
//! 12.8 m; a large room's far wall may be outside it). The robot follows the
//! steepest descent from its cell; the waypoint is the mean of the descent
//! cells in the outer quarter of lookahead_m (0.6-0.8 m) that the robot can
//! reach in a straight line without crossing an impassable cell.
//!
//! Memory: seven arrays of one entry per window cell, 224 KiB; the
//! firmware keeps the navigator (and this inside it) static. Bounded: each
//! cell is settled once.
#pragma once

#include <cstdint>

#include "hal/cpu_features.hpp"
#include "nav/histogram_grid.hpp"

namespace app {
namespace nav {

struct PlannerConfig {
    uint8_t sonar_occupied = 4;   //!< with the HIMM sonar model (+4 a near hit): one near hit, four far ones
    uint8_t vision_occupied = 2;  //!< two frames with more than 5 blue pixels in the cell
    double lethal_radius_m = 0.36;
    double clearance_band_m = 0.80;
    int clearance_cost_per_cell = 60;
    double lookahead_m = 0.8;
    //! The search's region: the box round the robot and the goal, this much
    //! wider on every side (the window's 12.8 m at most).
    double region_margin_m = 3.0;
    //! The relaxed plan's region (the third try, of last resort): the same
    //! box, this much wider. It is there to take the robot to look again
    //! at what lies between it and the goal, not to find a way round: a
    //! relaxed search settles every cell cheaper than its way (a sonar cell
    //! crossed costs relaxed_sonar_cost), the whole region as often as not.
    //! Measured (best, five simulation seeds) against 3 m: the fields 455 of
    //! 500 against 450, the rooms 1000 of 1000 as before and rooms 201-800
    //! path for path the same, no collision; the walled lab's glass pane met
    //! at none of 30 seeds against 1; that lab's b21r-sim 1.13x (paired).
    //! At 1 m its run changed (stuck 41 s sooner, no faster).
    double relaxed_region_margin_m = 1.5;
    //! Hysteresis against flicker between two equally good ways: every cell
    //! off the last plan's path (and its neighbours) costs this much more per
    //! step (a straight step is 10), so the plan changes its way only when
    //! the new one is shorter by more than that share, or the old is blocked.
    int off_path_cost = 4;
    //! A relaxed plan's cost of a cell inside a sonar obstacle's lethal
    //! radius (see plan()): high, so it is crossed only where it must be.
    int relaxed_sonar_cost = 200;
    //! ... but a sonar cell at this certainty or more stays impassable even
    //! then (a wall seen again and again, never cleared by a beam through it).
    uint8_t relaxed_sonar_solid = 15;
    //! With the camera's floor grid, a relaxed plan crosses the sonar cells
    //! the camera has seen bare this many frames (a wide beam's smear) ...
    uint8_t relaxed_floor_frames = 3;
    //! ... and, when the camera is in use, those it has not looked at yet
    //! (floor count 0) held at less than this certainty (0: none). A 15 deg
    //! beam 1-2 m off paints the nearest reflector anywhere in its cone onto
    //! its axis, so a 0.75 m way between two bases looks closed from afar;
    //! until the camera has looked, a cell held by fewer than two near
    //! echoes (the HIMM model's +4, best's 8) may be such a smear, and the
    //! relaxed plan takes the robot there to look: the camera then sees it
    //! bare or blue, the cone's beams through the way clear it, or the
    //! safety layer holds the robot and the cell is confirmed
    //! (NavigatorConfig::held_cycles). Measured (best, 100 fields, simulation
    //! seeds 1-5): 89, 91, 90, 91, 89 reached against 87, 86, 87, 88, 86.
    uint8_t relaxed_unseen_below = 0;
    //! A cell only the camera sees (a short blue base, no sonar echo ever)
    //! keeps the robot this much farther off: the forward camera sees a short
    //! obstacle only in part, and nothing within 0.77 m of the robot (its
    //! near row), so the unseen rest may lie closer than the seen cells say.
    //! Off: measured, 0.15 m cut the cellular-automaton fields' success from
    //! 25 of 30 to 9 (their 0.75 m ways close).
    double camera_only_extra_m = 0.0;
    //! Sonar smear (0 off): in every plan, a sonar cell that the camera has
    //! seen bare at least this many frames, within smear_reach_cells of a
    //! cell the camera sees blue, is taken for the echo of that blue base
    //! placed on the beam's axis, not for an obstacle of its own.
    uint8_t smear_floor_frames = 0;
    int smear_reach_cells = 2;
};

constexpr int kMaxPathCells = 512;  //!< the remembered path: 51 m of 10 cm steps

constexpr int kPlannerCells = kGridCells * kGridCells;
constexpr uint32_t kUnreached = 0xFFFFFFFFu;

class Planner {
public:
    Planner();
    void configure(const PlannerConfig& config);
    const PlannerConfig& config() const { return config_; }

    //! Builds the cost map from the grids (either may be skipped) and plans
    //! from the goal. Returns true when the robot's cell (or the nearest
    //! passable cell within 3 cells, when the robot stands inside an inflated
    //! obstacle) reaches the goal.
    //! `relaxed`: the sonar's cells cost relaxed_sonar_cost to cross
    //! instead of being impassable (the camera's stay impassable): the plan
    //! of last resort, which takes the robot closer to look again.
    //! `floor_seen` (may be null): how many frames the camera saw each cell
    //! as bare floor; with it, a relaxed plan crosses only the sonar cells
    //! the camera has seen bare at least relaxed_floor_frames times.
    //! `whole_window`: search the whole window, not the region round the
    //! robot and the goal (the navigator's second try when the region holds
    //! no way: a dead end's way out may lie behind the robot).
    //! A whole-window or relaxed plan first asks whether the robot's cell
    //! can be reached at all (the same answer, less work when it cannot).
    bool plan(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision, double robot_x_m,
              double robot_y_m, double goal_x_m, double goal_y_m, bool relaxed = false,
              const HistogramGrid* floor_seen = nullptr, bool whole_window = false);

    //! The navigator's three tries, on the same grids, in order until one
    //! reaches the robot: the region, the whole window, and the relaxed plan
    //! in its own, narrower region (relaxed_region_margin_m; with `floor_seen`). Plans as those three plan() calls would, and
    //! leaves the same plan behind, with less work where a try must fail:
    //! `last_failed` (the previous call's strict tries found no way: it
    //! failed, or only its relaxed plan reached the robot) makes the region's
    //! try ask first whether a way exists at all, as does the previous
    //! call's region try having failed (its whole window's found a way),
    //! on the whole window's map, which that try then reuses; the relaxed
    //! try is skipped when no sonar cell is crossable (its map is then part
    //! of the whole window's, which holds no way).
    struct Outcome {
        bool planned;
        bool relaxed;  //!< only the relaxed plan reached the robot
    };
    Outcome plan_with_fallbacks(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision,
                                bool use_vision, double robot_x_m, double robot_y_m, double goal_x_m, double goal_y_m,
                                const HistogramGrid* floor_seen, bool last_failed);

    //! After a successful plan: the point to steer at (see the header).
    bool waypoint(double robot_x_m, double robot_y_m, double* x_m, double* y_m) const;

    //! Whether a world cell was an obstacle in the last plan's fused grid.
    bool occupied(int ix, int iy) const;  //!< inside the last plan's region
    //! Cost to the goal of a world cell in the last plan (kUnreached: none;
    //! every cell after a plan that asked first and found no way, while a
    //! search that ran and failed leaves the costs it reached).
    uint32_t cost_to_goal(int ix, int iy) const;
    //! The last plan's cost of entering a world cell (255: impassable), inside its region.
    uint8_t cell_cost(int ix, int iy) const;
    int obstacle_cells() const { return obstacle_cells_; }
    int settled_cells() const { return settled_cells_; }
    //! Searches not run because they would have repeated the last one
    //! exactly (the same ends, region and cell costs), since configure().
    uint32_t searches_repeated() const { return searches_repeated_; }
    //! Whether the cost map is built with AVX2 (the default where the CPU
    //! has it) or the baseline's instructions: the same map either way.
    //! Asks for `on` and returns what it got (for the tests).
    bool use_avx2(bool on);
    //! Whether a search that would repeat the last one is skipped (the
    //! default): for the tests, which compare the planner's state both ways.
    void skip_repeated_searches(bool on) { skip_repeated_searches_ = on; }
    //! Forgets the remembered path (a new goal).
    void forget_path() { path_length_ = 0; }

private:
    int local_index(int ix, int iy) const;  // -1 outside the last plan's window
    void build_cost_map(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                        bool relaxed, const HistogramGrid* floor_seen);
    void build_cost_map_body(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                             bool relaxed, const HistogramGrid* floor_seen);  // build_cost_map()'s, inlined twice
    void build_cost_map_avx2(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                             bool relaxed, const HistogramGrid* floor_seen);
    void run_search(int goal_local, int stop_local);
    // run_search(), or nothing when it would repeat the last one (below).
    void search(int goal_local, int stop_local);
    bool search_repeats(int goal_local, int stop_local) const;
    // A try's cost map: its own (the region's, or the window's), the whole
    // window's without the hysteresis though the try is the region's (its
    // search, if it comes to one, builds its own), or the last try's as it
    // is (the same grids and kind of plan, that whole window's map).
    enum class CostMap {
        build,
        build_whole_window,
        reuse,
    };
    bool plan_try(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                  double robot_x_m, double robot_y_m, double goal_x_m, double goal_y_m, bool relaxed,
                  const HistogramGrid* floor_seen, bool whole_window, bool ask_first, CostMap map);
    bool crossable_sonar_cell(const uint8_t* sonar_row, const uint8_t* floor_row, unsigned column,
                              bool camera_looks) const;
    bool any_crossable_cell(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                            const HistogramGrid* floor_seen) const;
    bool connected(int goal_local, int stop_local);  // whether the search would reach stop_local
    // connected()'s two ways: row masks swept until nothing changes (0 or 1;
    // -1 when it gave up after kMaxConnectSweeps), and the breadth-first floods.
    int connected_by_rows(int goal_local, int stop_local);
    bool connected_by_floods(int goal_local, int stop_local);
    int nearest_passable(int local) const;  // within 3 cells, in the region; -1 none
    int nearest_reached(int local) const;   // the lowest cost to go within 3 cells; -1 none
    bool line_passable(int from_local, int to_local) const;
    int descend(int local) const;  // the neighbour with the lowest cost to go, or -1

    PlannerConfig config_;
    // No plan since the last configure(): the arrays hold what its fills
    // wrote, and the next configure() need not write them again.
    bool arrays_as_configured_ = false;
    int origin_ix_ = 0;  // the window's low corner, world cells, at the last plan
    int origin_iy_ = 0;
    int region_x0_ = 0, region_y0_ = 0, region_x1_ = kGridCells - 1, region_y1_ = kGridCells - 1;  // local cells
    int robot_local_ = -1;  // where the descent starts
    int obstacle_cells_ = 0;
    int settled_cells_ = 0;  // by the last plan's search (or its connectivity check, when that said no)
    bool search_ran_ = false;  // the last plan ran its search: cost_to_goal_ is its result
    // plan_with_fallbacks()'s last region try found no way (its next asks first).
    bool region_failed_ = false;
    // cell_cost_ holds the whole window's map without the hysteresis, built
    // by the try just made (CostMap::build_whole_window), which the next try
    // of the same call may reuse.
    bool whole_map_plain_ = false;
    // The last search's region, local cells: the only cells of cost_to_goal_
    // that are not kUnreached (empty when x1 < x0).
    int searched_x0_ = 0, searched_y0_ = 0, searched_x1_ = -1, searched_y1_ = -1;
    // Everything else the last search read: its two ends, and its region's
    // cell costs (the rows of searched_costs_ inside the searched box), with
    // what it settled; search_repeats() compares a new search's with them.
    int searched_goal_ = -1, searched_stop_ = -1;
    int searched_settled_ = 0;
    uint32_t searches_repeated_ = 0;
    bool skip_repeated_searches_ = true;
    bool avx2_ = hal::cpu_has_avx2();  // build_cost_map()'s instructions (use_avx2())
    uint8_t searched_costs_[kPlannerCells];
    // The disc each obstacle cell stamps: per offset, its cost (255 impassable).
    static constexpr int kMaxStampRadius = 10;  // cells: the widest band (camera-only, 0.95 m)
    // By squared distance in cells, 0 beyond the band's reach (stamp_radius_).
    static constexpr int kStampTableSize = 256;
    uint8_t stamp_by_distance2_[kStampTableSize];            // the band's cost at squared distance d2 cells
    uint8_t crossable_stamp_by_distance2_[kStampTableSize];  // the same, relaxed_sonar_cost for impassable
    uint8_t camera_stamp_by_distance2_[kStampTableSize];     // the same, camera-only cells
    void stamp_distances(uint8_t kind, const uint8_t* cost_by_distance2, int scan_y0, int scan_y1);
    void stamp_distances_body(uint8_t kind, const uint8_t* cost_by_distance2, int scan_y0, int scan_y1);
    void stamp_distances_avx2(uint8_t kind, const uint8_t* cost_by_distance2, int scan_y0, int scan_y1);
    uint8_t distance_scratch_[kPlannerCells];  // the transform's column distances
    uint8_t row_obstacles_[kGridCells];         // 1: the row holds an obstacle cell of any kind
    int stamp_radius_ = 0;
    uint8_t obstacle_[kPlannerCells];
    uint8_t cell_cost_[kPlannerCells];  // 255 impassable, else the band cost
    uint32_t cost_to_goal_[kPlannerCells];
    uint16_t octile_to_robot_[kPlannerCells];  // the search's heuristic, its region's rows (run_search)
    // Window cells number 16384: a local index fits 16 bits.
    int16_t path_ix_[kMaxPathCells];        // the last plan's path, world cells, robot first
    int16_t path_iy_[kMaxPathCells];
    int path_length_ = 0;
    void remember_path();
    // connected_by_rows(): one bit a window column (kGridCells is 128), per row of the region.
    static constexpr int kMaxConnectSweeps = 24;  // sweeps down and up before the floods take over
    unsigned __int128 passable_rows_[kGridCells];
    unsigned __int128 reached_rows_[kGridCells];
    // run_search()'s queue: a ring of buckets, one priority each (cost to
    // the goal plus the octile distance to the robot, modulo kBuckets), each
    // a line of the cells waiting at it, linked through the cells (-1 none;
    // a cell's two links in one word: put and taken out with one store and one load).
    // Between searches the links are the connectivity floods' two queues.
    static constexpr int kBuckets = 512;  // a power of two over the 282 a step can raise a priority
    struct BucketLink {
        int16_t next, prev;
    };
    BucketLink bucket_links_[kPlannerCells];
    int16_t bucket_head_[kBuckets];               // stale where the bucket's bit is clear
    int16_t bucket_tail_[kBuckets];               // -1 where the bucket is empty (run_search())
    uint64_t bucket_filled_[kBuckets / 64] = {};  // bit b: bucket b holds a cell
};

}  // namespace nav
}  // namespace app
