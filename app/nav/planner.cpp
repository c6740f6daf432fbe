// The global plan on the robot's own grids: see planner.hpp.
#include "nav/planner.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "hal/assert.hpp"
#include "hal/cpu_features.hpp"

namespace app {
namespace nav {
namespace {

constexpr uint8_t kImpassable = 255;
constexpr uint8_t kSolidObstacle = 1;      // obstacle_[]: impassable
constexpr uint8_t kCrossableObstacle = 2;  // obstacle_[]: a relaxed plan's sonar cell
constexpr uint8_t kCameraOnlyObstacle = 3; // obstacle_[]: seen by the camera alone (partly, perhaps)
// The waypoint averages the path cells in sight from this fraction of the
// lookahead out to its end.
constexpr double kWaypointFrom = 0.75;
constexpr uint32_t kStraightStep = 10;  // a 10 cm step; the diagonal is 14 (10 sqrt 2)
constexpr uint32_t kDiagonalStep = 14;

struct Step {
    int dx, dy;
    uint32_t cost;
};
constexpr Step kSteps[8] = {{1, 0, kStraightStep},  {-1, 0, kStraightStep}, {0, 1, kStraightStep},
                            {0, -1, kStraightStep}, {1, 1, kDiagonalStep},  {1, -1, kDiagonalStep},
                            {-1, 1, kDiagonalStep}, {-1, -1, kDiagonalStep}};

int clamp_int(int value, int lo, int hi) { return value < lo ? lo : value > hi ? hi : value; }

// A cell's cost at distance d_m from an obstacle cell: impassable inside the
// lethal radius, then falling linearly to 0 at the band's edge.
uint8_t band_cost(double d_m, double lethal_m, double band_m, int cost_per_cell) {
    if (d_m < lethal_m) {
        return kImpassable;
    }
    if (d_m >= band_m) {
        return 0;
    }
    return static_cast<uint8_t>(std::lround((band_m - d_m) / (band_m - lethal_m) * cost_per_cell));
}

}  // namespace

Planner::Planner() { configure(PlannerConfig{}); }

void Planner::configure(const PlannerConfig& config) {
    FW_ASSERT(config.lethal_radius_m > 0.0 && config.clearance_band_m >= config.lethal_radius_m);
    FW_ASSERT(config.clearance_cost_per_cell >= 0 && config.clearance_cost_per_cell < kImpassable);
    FW_ASSERT(config.relaxed_sonar_cost > config.clearance_cost_per_cell && config.relaxed_sonar_cost < kImpassable);
    FW_ASSERT(config.off_path_cost >= 0 && config.off_path_cost < config.clearance_cost_per_cell);
    FW_ASSERT(config.smear_reach_cells >= 0 && config.smear_reach_cells <= 5);  // the smear rule's look round a cell
    config_ = config;
    // The band's cost by squared distance in cells, built once, so the
    // per-plan work is table lookups: for what the sonar sees, and, wider by
    // camera_only_extra_m, for what only the camera sees.
    const double camera_lethal_m = config.lethal_radius_m + config.camera_only_extra_m;
    const double camera_band_m = config.clearance_band_m + config.camera_only_extra_m;
    FW_ASSERT(camera_band_m <= kMaxStampRadius * kCellSize_m + 1e-9);
    stamp_radius_ = clamp_int(static_cast<int>(std::ceil(camera_band_m / kCellSize_m)), 0, kMaxStampRadius);
    // Indexed by any squared distance the distance transform yields (0..255):
    // nothing beyond the band's reach (stamp_radius_ cells), and for a
    // relaxed plan's crossable cells relaxed_sonar_cost instead of impassable.
    const int band2 = stamp_radius_ * stamp_radius_;
    for (int d2 = 0; d2 < kStampTableSize; ++d2) {
        const double d_m = kCellSize_m * std::sqrt(static_cast<double>(d2));
        const bool inside = d2 <= band2;
        stamp_by_distance2_[d2] = inside ? band_cost(d_m, config.lethal_radius_m, config.clearance_band_m,
                                                     config.clearance_cost_per_cell)
                                         : 0;
        crossable_stamp_by_distance2_[d2] = stamp_by_distance2_[d2] == kImpassable
                                                ? static_cast<uint8_t>(config.relaxed_sonar_cost)
                                                : stamp_by_distance2_[d2];
        camera_stamp_by_distance2_[d2] =
            inside ? band_cost(d_m, camera_lethal_m, camera_band_m, config.clearance_cost_per_cell) : 0;
    }
    // The static navigator's constructor configures its planner, and the
    // firmware's start again: the second finds the arrays as the first left
    // them (130 KB of fills, 0.23 M of b21r-sim's 1.54 M instructions of start-up).
    if (!arrays_as_configured_) {
        std::memset(obstacle_, 0, sizeof obstacle_);
        std::memset(cell_cost_, 0, sizeof cell_cost_);
        for (uint32_t& c : cost_to_goal_) {
            c = kUnreached;
        }
        arrays_as_configured_ = true;
    }
    searched_x0_ = 0;
    searched_y0_ = 0;
    searched_x1_ = -1;  // nothing searched yet: an empty box, which no search repeats
    searched_y1_ = -1;
    searches_repeated_ = 0;
    region_failed_ = false;
    whole_map_plain_ = false;
    robot_local_ = -1;
    path_length_ = 0;
}

int Planner::local_index(int ix, int iy) const {
    const int lx = ix - origin_ix_;
    const int ly = iy - origin_iy_;
    if (lx < 0 || lx >= kGridCells || ly < 0 || ly >= kGridCells) {
        return -1;
    }
    return ly * kGridCells + lx;
}

bool Planner::occupied(int ix, int iy) const {
    const int local = local_index(ix, iy);
    return local >= 0 && obstacle_[local] != 0;
}

uint32_t Planner::cost_to_goal(int ix, int iy) const {
    const int local = local_index(ix, iy);
    return local >= 0 && search_ran_ ? cost_to_goal_[local] : kUnreached;
}

uint8_t Planner::cell_cost(int ix, int iy) const {
    const int local = local_index(ix, iy);
    return local >= 0 ? cell_cost_[local] : kImpassable;
}

inline __attribute__((always_inline)) void Planner::build_cost_map_body(const HistogramGrid& sonar, bool use_sonar,
                                                                       const HistogramGrid& vision, bool use_vision,
                                                                       bool relaxed, const HistogramGrid* floor_seen) {
    // Off the remembered path every cell costs off_path_cost; on it (three
    // cells wide) nothing. The obstacles' stamps then take the larger cost.
    const bool hysteresis = path_length_ > 0 && config_.off_path_cost > 0;
    // Only the region's cells are ever read (the search, the connectivity
    // check, the waypoint's lines of sight and cell_cost() stay inside it):
    // its rows are filled, the rest of the window keeps what it had.
    std::memset(cell_cost_ + region_y0_ * kGridCells, hysteresis ? config_.off_path_cost : 0,
                static_cast<size_t>(region_y1_ - region_y0_ + 1) * kGridCells);
    for (int k = 0; hysteresis && k < path_length_; ++k) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const int local = local_index(path_ix_[k] + dx, path_iy_[k] + dy);
                if (local >= 0) {
                    cell_cost_[local] = 0;
                }
            }
        }
    }
    obstacle_cells_ = 0;
    // Obstacles up to the band's reach outside the region still reach into it.
    const int r = stamp_radius_;
    const int scan_y0 = clamp_int(region_y0_ - r, 0, kGridCells - 1), scan_y1 = clamp_int(region_y1_ + r, 0, kGridCells - 1);
    const int scan_x0 = clamp_int(region_x0_ - r, 0, kGridCells - 1), scan_x1 = clamp_int(region_x1_ + r, 0, kGridCells - 1);
    int cells_of_kind[4] = {0, 0, 0, 0};  // by obstacle_[] kind
    // Camera-only cells need a transform of their own only when their band
    // is wider; with the same table the solid cells' one transform gives
    // the same costs (a band's cost falls with the distance, so the larger
    // of two costs is the cost at the nearer cell).
    const bool camera_only_kind = config_.camera_only_extra_m > 0.0;
    // With one kind only (no relaxed plan, no camera-only band), a cell's
    // kind is 1 exactly where either sensor is sure of it: computed for
    // a whole row at once.
    static_assert(kSolidObstacle == 1, "a sure cell's mark is its kind");
    const bool smear = config_.smear_floor_frames > 0 && floor_seen != nullptr && use_vision;
    const bool one_kind = !relaxed && !camera_only_kind && !smear;
    // The marks: zero outside the scanned box (the transform reads whole
    // rows); with one kind the scan writes every cell of its rows itself.
    if (one_kind) {
        std::memset(obstacle_, 0, static_cast<size_t>(scan_y0) * kGridCells);
        std::memset(obstacle_ + (scan_y1 + 1) * kGridCells, 0, static_cast<size_t>(kGridCells - 1 - scan_y1) * kGridCells);
    } else {
        std::memset(obstacle_, 0, sizeof obstacle_);
    }
    const uint8_t sonar_sure = use_sonar ? config_.sonar_occupied : uint8_t{255};  // 255: never (a certainty is <= 50)
    const uint8_t camera_sure = use_vision ? config_.vision_occupied : uint8_t{255};
    FW_ASSERT(sonar.config().max_certainty < 255 && vision.config().max_certainty < 255);
    for (int ly = 0; ly < kGridCells; ++ly) {
        row_obstacles_[ly] = 0;
    }
    for (int ly = scan_y0; ly <= scan_y1; ++ly) {
        const int iy = origin_iy_ + ly;
        const uint8_t* sonar_row = sonar.storage_row(iy);
        const uint8_t* vision_row = vision.storage_row(iy);
        const uint8_t* floor_row = floor_seen != nullptr ? floor_seen->storage_row(iy) : nullptr;
        uint8_t* kinds = obstacle_ + ly * kGridCells;
        int in_row = 0;
        if (one_kind) {
            // Marks in storage order over the whole row (fixed-length loops
            // are the ones the compiler vectorizes at -O2), turned to window
            // order (storage column c is window column c - first), then
            // cleared outside the scanned columns and counted.
            uint8_t marks[kGridCells];
            for (int c = 0; c < kGridCells; ++c) {
                marks[c] = static_cast<uint8_t>((sonar_row[c] >= sonar_sure) | (vision_row[c] >= camera_sure));
            }
            const int first = static_cast<int>(HistogramGrid::storage_column(origin_ix_));  // window column 0's
            std::memcpy(kinds, marks + first, static_cast<size_t>(kGridCells - first));
            std::memcpy(kinds + (kGridCells - first), marks, static_cast<size_t>(first));
            std::memset(kinds, 0, static_cast<size_t>(scan_x0));
            std::memset(kinds + scan_x1 + 1, 0, static_cast<size_t>(kGridCells - 1 - scan_x1));
            int marked = 0;
            for (int x = 0; x < kGridCells; ++x) {
                marked += kinds[x];
            }
            in_row = marked;
            cells_of_kind[kSolidObstacle] += in_row;
        } else {
            for (int lx = scan_x0; lx <= scan_x1; ++lx) {
                const unsigned column = HistogramGrid::storage_column(origin_ix_ + lx);
                bool seen_by_sonar = use_sonar && sonar_row[column] >= config_.sonar_occupied;
                const bool seen_by_camera = use_vision && vision_row[column] >= config_.vision_occupied;
                if (seen_by_sonar && !seen_by_camera && smear && floor_row[column] >= config_.smear_floor_frames) {
                    // A blue base's echo on the beam's axis? (The vision grid round the cell.)
                    const int reach = config_.smear_reach_cells;
                    bool blue_near = false;
                    for (int dy = -reach; dy <= reach && !blue_near; ++dy) {
                        const uint8_t* row = vision.storage_row(iy + dy);
                        for (int dx = -reach; dx <= reach && !blue_near; ++dx) {
                            blue_near = row[HistogramGrid::storage_column(origin_ix_ + lx + dx)] >= config_.vision_occupied;
                        }
                    }
                    seen_by_sonar = !blue_near;
                }
                if (!seen_by_sonar && !seen_by_camera) {
                    continue;
                }
                const bool crossable =
                    relaxed && !seen_by_camera && crossable_sonar_cell(sonar_row, floor_row, column, use_vision);
                const uint8_t kind = crossable                                                       ? kCrossableObstacle
                                     : camera_only_kind && seen_by_camera && sonar_row[column] == 0 ? kCameraOnlyObstacle
                                                                                                     : kSolidObstacle;
                kinds[lx] = kind;
                ++cells_of_kind[kind];
                ++in_row;
            }
        }
        row_obstacles_[ly] = static_cast<uint8_t>(in_row > 0 ? 1 : 0);
        obstacle_cells_ += in_row;
    }
    // A kind with no cell stamps nothing: its transform is skipped.
    if (cells_of_kind[kSolidObstacle] > 0) {
        stamp_distances(kSolidObstacle, stamp_by_distance2_, scan_y0, scan_y1);
    }
    if (cells_of_kind[kCameraOnlyObstacle] > 0) {
        stamp_distances(kCameraOnlyObstacle, camera_stamp_by_distance2_, scan_y0, scan_y1);
    }
    if (cells_of_kind[kCrossableObstacle] > 0) {
        stamp_distances(kCrossableObstacle, crossable_stamp_by_distance2_, scan_y0, scan_y1);
    }
}

// The band costs of one kind of obstacle cell: every cell of the region gets
// the stamp's cost at its exact Euclidean distance to the nearest such cell
// (the cost by squared distance looked up in the table configure() built).
// Only distances up to the band's reach r = stamp_radius_ cells matter, so
// the transform is the bounded one, exact wherever it matters:
// - down and up every column, the cells to the nearest `kind` cell in it,
//   capped at r + 1 (a cap that only ever stands for "beyond the band");
// - along each row, d2(x) = min over |dx| <= r of dx^2 + g(x + dx)^2: the
//   nearest cell within the band has |dx| <= r, and every capped term is
//   (r + 1)^2 or more, beyond the band, as the true distance is then.
// Both passes run over whole 128-cell rows of bytes, which the compiler
// turns into vector instructions; obstacle_[] is zero outside the scanned
// box, so the columns beyond it only add "beyond the band". (It replaces
// Felzenszwalb and Huttenlocher's lower envelope of parabolas, exact at any
// distance but scalar, with a division per cell: 4x the time.) Scratch:
// distance_scratch_.
inline __attribute__((always_inline)) void Planner::stamp_distances_body(uint8_t kind, const uint8_t* cost_by_distance2,
                                                                        int scan_y0, int scan_y1) {
    const int r = stamp_radius_;
    const uint8_t cap = static_cast<uint8_t>(r + 1);
    uint8_t* column_distance = distance_scratch_;
    uint8_t run[kGridCells];
    std::memset(run, cap, sizeof run);
    for (int y = scan_y0; y <= scan_y1; ++y) {
        const uint8_t* kinds = obstacle_ + y * kGridCells;
        uint8_t* g = column_distance + y * kGridCells;
        for (int x = 0; x < kGridCells; ++x) {
            const uint8_t further = run[x] < cap ? static_cast<uint8_t>(run[x] + 1) : cap;
            run[x] = kinds[x] == kind ? 0 : further;
            g[x] = run[x];
        }
    }
    std::memset(run, cap, sizeof run);
    for (int y = scan_y1; y >= scan_y0; --y) {
        const uint8_t* kinds = obstacle_ + y * kGridCells;
        uint8_t* g = column_distance + y * kGridCells;
        for (int x = 0; x < kGridCells; ++x) {
            const uint8_t further = run[x] < cap ? static_cast<uint8_t>(run[x] + 1) : cap;
            run[x] = kinds[x] == kind ? 0 : further;
            g[x] = run[x] < g[x] ? run[x] : g[x];
        }
    }
    // Squared column distances, padded with "beyond" past the window's edges.
    uint8_t squared[kMaxStampRadius + kGridCells + kMaxStampRadius];
    std::memset(squared, cap * cap, sizeof squared);
    uint8_t* sq = squared + kMaxStampRadius;
    uint8_t d2[kGridCells];
    uint8_t band[kGridCells];  // the row's band costs in the region, 0 outside it
    std::memset(band, 0, sizeof band);
    // A row with no obstacle cell (of any kind) within r rows has every
    // column distance at the cap, every squared distance beyond the band,
    // and so no cost to stamp: skipped. near[] counts the rows with one in
    // a sliding window of 2r + 1 rows.
    int near = 0;
    for (int y = region_y0_ - r; y < region_y0_ + r; ++y) {
        near += y >= 0 && y < kGridCells ? row_obstacles_[y] : 0;
    }
    for (int y = region_y0_; y <= region_y1_; ++y) {
        near += y + r < kGridCells ? row_obstacles_[y + r] : 0;
        const int leaving = y - r;
        const int near_here = near;
        near -= leaving >= 0 ? row_obstacles_[leaving] : 0;
        if (near_here == 0) {
            continue;
        }
        const uint8_t* g = column_distance + y * kGridCells;
        for (int x = 0; x < kGridCells; ++x) {
            sq[x] = static_cast<uint8_t>(g[x] * g[x]);  // <= 121
            d2[x] = sq[x];
        }
        for (int dx = 1; dx <= r; ++dx) {
            const uint8_t add = static_cast<uint8_t>(dx * dx);
            for (int x = 0; x < kGridCells; ++x) {
                const uint8_t nearer = sq[x - dx] < sq[x + dx] ? sq[x - dx] : sq[x + dx];
                const uint8_t candidate = static_cast<uint8_t>(nearer + add);  // <= 121 + 100
                d2[x] = candidate < d2[x] ? candidate : d2[x];
            }
        }
        // The table's lookups alone (no compare or branch between them),
        // then the larger cost over the whole row at once, vectorized: band[]
        // is zero outside the region, so cells outside it keep theirs.
        // (Unrolled: the loop's own count and test were half its instructions.)
#pragma GCC unroll 8
        for (int x = region_x0_; x <= region_x1_; ++x) {
            band[x] = cost_by_distance2[d2[x]];
        }
        uint8_t* cost_row = cell_cost_ + y * kGridCells;
        for (int x = 0; x < kGridCells; ++x) {
            cost_row[x] = band[x] > cost_row[x] ? band[x] : cost_row[x];
        }
    }
}

// AVX2's instructions for a function (x86-64 only; use_avx2() checks the CPU).
#if defined(__x86_64__)
#define B21R_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define B21R_TARGET_AVX2
#endif

// The cost map's fills and its distance transform are rows of byte
// arithmetic that the compiler vectorizes: each is compiled twice, for the
// baseline and for AVX2, and avx2_ picks (the same operations on the same
// bytes: the same map; the tests build maps both ways). The walled lab with
// the camera: 3,171 M instructions to 3,027 M.
void Planner::build_cost_map(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                             bool relaxed, const HistogramGrid* floor_seen) {
    if (avx2_) {
        build_cost_map_avx2(sonar, use_sonar, vision, use_vision, relaxed, floor_seen);
    } else {
        build_cost_map_body(sonar, use_sonar, vision, use_vision, relaxed, floor_seen);
    }
}

B21R_TARGET_AVX2 void Planner::build_cost_map_avx2(const HistogramGrid& sonar, bool use_sonar,
                                                   const HistogramGrid& vision, bool use_vision, bool relaxed,
                                                   const HistogramGrid* floor_seen) {
    build_cost_map_body(sonar, use_sonar, vision, use_vision, relaxed, floor_seen);
}

void Planner::stamp_distances(uint8_t kind, const uint8_t* cost_by_distance2, int scan_y0, int scan_y1) {
    if (avx2_) {
        stamp_distances_avx2(kind, cost_by_distance2, scan_y0, scan_y1);
    } else {
        stamp_distances_body(kind, cost_by_distance2, scan_y0, scan_y1);
    }
}

B21R_TARGET_AVX2 void Planner::stamp_distances_avx2(uint8_t kind, const uint8_t* cost_by_distance2, int scan_y0,
                                                    int scan_y1) {
    stamp_distances_body(kind, cost_by_distance2, scan_y0, scan_y1);
}

bool Planner::use_avx2(bool on) {
    avx2_ = on && hal::cpu_has_avx2();
    return avx2_;
}

// A search is a function of its two ends, its region and the region's cell
// costs alone (nothing outside the region is read; the buckets and the
// heuristic are its own scratch), and leaves cost_to_goal_ holding its
// result until the next. When all of those are as they were at the last
// search, that result is still there, bit for bit, and the search is not
// run again: a robot waiting in place, or a goal walled in whose relaxed
// plan is asked for again each cycle over an unchanged map. The comparison
// is a memcmp of the region's rows (16 KB at most); so is the copy kept.
void Planner::search(int goal_local, int stop_local) {
    if (skip_repeated_searches_ && search_repeats(goal_local, stop_local)) {
        settled_cells_ = searched_settled_;
        ++searches_repeated_;
        return;
    }
    run_search(goal_local, stop_local);
    searched_goal_ = goal_local;
    searched_stop_ = stop_local;
    searched_settled_ = settled_cells_;
    const size_t width = static_cast<size_t>(region_x1_ - region_x0_ + 1);
    for (int y = region_y0_; y <= region_y1_; ++y) {
        const int row = y * kGridCells + region_x0_;
        std::memcpy(searched_costs_ + row, cell_cost_ + row, width);
    }
}

bool Planner::search_repeats(int goal_local, int stop_local) const {
    if (goal_local != searched_goal_ || stop_local != searched_stop_ || region_x0_ != searched_x0_ ||
        region_x1_ != searched_x1_ || region_y0_ != searched_y0_ || region_y1_ != searched_y1_) {
        return false;
    }
    const size_t width = static_cast<size_t>(region_x1_ - region_x0_ + 1);
    for (int y = region_y0_; y <= region_y1_; ++y) {
        const int row = y * kGridCells + region_x0_;
        if (std::memcmp(searched_costs_ + row, cell_cost_ + row, width) != 0) {
            return false;
        }
    }
    return true;
}

void Planner::run_search(int goal_local, int stop_local) {
    // Every cell is kUnreached before a search: a search writes costs only
    // inside its region, so clearing the last search's region restores that
    // (a whole-window memset per search was a tenth of the planner's
    // instructions in the walled lab, the region being smaller).
    // (kUnreached is all ones: a byte fill.)
    static_assert(kUnreached == 0xFFFFFFFFu, "a row of kUnreached is a row of 0xFF bytes");
    for (int y = searched_y0_; y <= searched_y1_; ++y) {
        std::memset(cost_to_goal_ + y * kGridCells + searched_x0_, 0xFF,
                    static_cast<size_t>(searched_x1_ - searched_x0_ + 1) * sizeof(uint32_t));
    }
    searched_x0_ = region_x0_;
    searched_x1_ = region_x1_;
    searched_y0_ = region_y0_;
    searched_y1_ = region_y1_;
    settled_cells_ = 0;
    // A*: cells wait in buckets by their priority, the cost so far plus the
    // octile distance to the robot's cell (10 a straight step, 14 a diagonal
    // one: never more than the true cost, and consistent, so a settled
    // cell's cost is final, the priorities taken out never fall, and the
    // search may stop at the robot's cell). A step raises a priority by at
    // most 14 + 254 + 14 (the step, the cell entered, the heuristic's
    // change), so the cells waiting span fewer than kBuckets priorities, and
    // a ring of buckets, one priority each, holds them in order (Dial's
    // queue): a cell is put in, moved and taken out in a few instructions
    // (the binary heap's ~14 levels of dependent loads were half the walled
    // lab's run). Within a bucket the cells wait in line: the first put in
    // comes out first, and a cell whose cost falls goes to the back of its
    // new priority's line. That order of equal priorities decides which of
    // equally cheap ways the plan takes (the tests run a plainly written
    // search with the same order beside this one).
    // The octile distances of the region's rows are worked out before the
    // search, a row at a time (16-bit lanes, vectorized: pmaxsw, pminsw),
    // and a step looks its cell's up.
    const int stop_x = stop_local % kGridCells, stop_y = stop_local / kGridCells;
    static_assert(kDiagonalStep * kGridCells <= INT16_MAX, "an octile distance across the window fits 16 bits");
    {
        int16_t column_distance[kGridCells];
        for (int x = 0; x < kGridCells; ++x) {
            column_distance[x] = static_cast<int16_t>(std::abs(x - stop_x));
        }
        for (int y = region_y0_; y <= region_y1_; ++y) {
            const int16_t dy = static_cast<int16_t>(std::abs(y - stop_y));
            uint16_t* const row = octile_to_robot_ + y * kGridCells;
            for (int x = 0; x < kGridCells; ++x) {
                const int16_t dx = column_distance[x];
                const int16_t lo = dx < dy ? dx : dy, hi = dx < dy ? dy : dx;
                row[x] = static_cast<uint16_t>(static_cast<int16_t>(kStraightStep) * hi +
                                               static_cast<int16_t>(kDiagonalStep - kStraightStep) * lo);
            }
        }
    }
    const auto& octile = octile_to_robot_;
    // Indices are unsigned (size_t) in the loop: a window cell's x and y
    // are then a mask and a shift.
    static_assert(kBuckets > 2 * kDiagonalStep + kImpassable - 1, "the waiting cells' priorities fit the ring");
    static_assert((kBuckets & (kBuckets - 1)) == 0 && kBuckets % 64 == 0, "a ring of whole 64-bit words");
    constexpr size_t kRingMask = kBuckets - 1;
    // The arrays are named by references to the members, not by pointers
    // copied into locals: every one is then an offset from `this`, one
    // register for all, where eight pointers and the loop's counters had
    // spilled to the stack. (The 179 searches of a dead_end run, dumped and
    // replayed alone: an empty bucket's tail at -1 1.03x, a cell's two links
    // in one word 1.03x, these references 1.07x, no count of the waiting
    // cells 1.09x; 1.22x together, the corridor's 1.15x.)
    auto& links = bucket_links_;
    auto& head = bucket_head_;
    auto& tail = bucket_tail_;
    auto& filled = bucket_filled_;  // bit b: bucket b holds a cell
    std::memset(filled, 0, sizeof bucket_filled_);
    std::memset(tail, 0xFF, sizeof bucket_tail_);  // every bucket empty: tail -1
    auto& cost = cost_to_goal_;
    const auto& cell_cost = cell_cost_;
    // (A cell's bucket is its priority's low bits; the head of an empty
    // bucket is stale, its bit in `filled` says so, and its tail is -1, so
    // a cell is put in without a look at the bit first.)
    constexpr size_t kNoCell = ~size_t{0};
    size_t following = kNoCell;  // the cell after the last one taken, in its bucket (take_lowest())
    auto put = [&](size_t cell, uint32_t priority) __attribute__((always_inline)) {
        const size_t b = priority & kRingMask;
        const uint64_t bit = uint64_t{1} << (b % 64);
        const int16_t last = tail[b];
        links[cell] = BucketLink{-1, last};  // next, prev: one store
        if (last >= 0) {
            links[last].next = static_cast<int16_t>(cell);
        } else {
            head[b] = static_cast<int16_t>(cell);
        }
        tail[b] = static_cast<int16_t>(cell);
        filled[b / 64] |= bit;
    };
    auto take_out = [&](size_t cell, uint32_t priority) __attribute__((always_inline)) {
        FW_ASSERT(cell != following);  // take_lowest()'s shortcut: see there
        const size_t b = priority & kRingMask;
        const BucketLink link = links[cell];
        const int16_t before = link.prev, after = link.next;
        if (before >= 0) {
            links[before].next = after;
        } else {
            head[b] = after;
        }
        if (after >= 0) {
            links[after].prev = before;
        } else {
            tail[b] = before;  // -1 when the bucket empties
        }
        if (before < 0 && after < 0) {
            filled[b / 64] &= ~(uint64_t{1} << (b % 64));
        }
    };
    // The lowest priority waiting: the first filled bucket from the last
    // one taken, round the ring (the lowest is at most kBuckets - 1 past it);
    // kNoCell when every bucket is empty (no count of the waiting cells is
    // kept: the bits are it).
    // While the lowest bucket holds the cell after the one just taken, that
    // cell is the next: no step puts a cell below the lowest priority, and
    // none of the lowest bucket's cells is taken out meanwhile (its cost
    // would fall below the lowest priority: consistency), so the bitmap and
    // the head are not read again (their loads, one on the other, were the
    // search's longest chain; replayed alone 1.24x in dead_end, 1.22x in the corridor).
    size_t at_bucket = 0;
    auto take_lowest = [&]() -> size_t {
        size_t b = at_bucket;
        size_t cell = following;
        if (cell == kNoCell) {
            size_t word = at_bucket / 64;
            uint64_t bits = filled[word] & (~uint64_t{0} << (at_bucket % 64));
            for (size_t looked = 0; bits == 0 && looked < kBuckets / 64; ++looked) {
                word = (word + 1) % (kBuckets / 64);
                bits = filled[word];
            }
            if (bits == 0) {
                return kNoCell;
            }
            b = word * 64 + static_cast<size_t>(__builtin_ctzll(bits));
            at_bucket = b;
            cell = static_cast<size_t>(head[b]);
        }
        const int16_t after = links[cell].next;
        following = after >= 0 ? static_cast<size_t>(after) : kNoCell;
        if (after >= 0) {
            head[b] = after;
            links[after].prev = -1;
        } else {
            filled[b / 64] &= ~(uint64_t{1} << (b % 64));
            tail[b] = -1;
        }
        return cell;
    };
    // A step onto `next` at the cost `candidate` (the current cell's, the
    // step's and next's own), passability already checked. A cell with a
    // cost waits in a bucket (a settled one is never bettered: consistency).
    // (Inlined at each of its nine calls.)
    auto relax = [&](size_t next, uint32_t candidate) __attribute__((always_inline)) {
        const uint32_t old = cost[next];
        if (candidate >= old) {
            return;
        }
        cost[next] = candidate;
        if (old != kUnreached) {
            take_out(next, old + octile[next]);
        }
        put(next, candidate + octile[next]);
    };

    cost[goal_local] = 0;
    at_bucket = octile[goal_local] & kRingMask;
    put(static_cast<size_t>(goal_local), octile[goal_local]);
    // The region's inside (every neighbour in it) as unsigned ranges: x - (x0 + 1) < x1 - x0 - 1.
    const size_t inner_x0 = static_cast<size_t>(region_x0_ + 1), inner_y0 = static_cast<size_t>(region_y0_ + 1);
    // (A region two cells wide or less has no inside.)
    const size_t inner_width = static_cast<size_t>(clamp_int(region_x1_ - region_x0_ - 1, 0, kGridCells));
    const size_t inner_height = static_cast<size_t>(clamp_int(region_y1_ - region_y0_ - 1, 0, kGridCells));
    const size_t stop = static_cast<size_t>(stop_local);
    int settled = 0;
    for (;;) {
        const size_t current = take_lowest();
        if (current == kNoCell) {
            break;  // every cell the goal reaches in the region settled
        }
        ++settled;
        if (current == stop) {
            // Every cell of the robot's way down to the goal has a lower cost
            // and is settled; what is left costs more and is never descended into.
            break;
        }
        const size_t cx = current % kGridCells, cy = current / kGridCells;
        const uint32_t current_cost = cost[current];
        if (cx - inner_x0 < inner_width && cy - inner_y0 < inner_height) {
            // Inside the region's border, as most cells are: all eight
            // neighbours are in the region, each read once, and relaxed in
            // kSteps' order (the buckets' order of equal keys depends on it).
            const uint8_t* c = cell_cost + current;
            const uint32_t east = c[1], west = c[-1], north = c[kGridCells], south = c[-kGridCells];
            const uint32_t straight = current_cost + kStraightStep, diagonal = current_cost + kDiagonalStep;
            if (east != kImpassable) relax(current + 1, straight + east);
            if (west != kImpassable) relax(current - 1, straight + west);
            if (north != kImpassable) relax(current + kGridCells, straight + north);
            if (south != kImpassable) relax(current - kGridCells, straight + south);
            // A diagonal step must not cut the corner of an impassable cell.
            if (east != kImpassable && north != kImpassable) {
                const uint32_t ne = c[kGridCells + 1];
                if (ne != kImpassable) relax(current + kGridCells + 1, diagonal + ne);
            }
            if (east != kImpassable && south != kImpassable) {
                const uint32_t se = c[1 - kGridCells];
                if (se != kImpassable) relax(current + 1 - kGridCells, diagonal + se);
            }
            if (west != kImpassable && north != kImpassable) {
                const uint32_t nw = c[kGridCells - 1];
                if (nw != kImpassable) relax(current + kGridCells - 1, diagonal + nw);
            }
            if (west != kImpassable && south != kImpassable) {
                const uint32_t sw = c[-1 - kGridCells];
                if (sw != kImpassable) relax(current - 1 - kGridCells, diagonal + sw);
            }
            continue;
        }
        const int icx = static_cast<int>(cx), icy = static_cast<int>(cy);
        for (const Step& st : kSteps) {
            const int nx = icx + st.dx, ny = icy + st.dy;
            if (nx < region_x0_ || nx > region_x1_ || ny < region_y0_ || ny > region_y1_) {
                continue;
            }
            const int next = ny * kGridCells + nx;
            if (cell_cost[next] == kImpassable) {
                continue;
            }
            if (st.dx != 0 && st.dy != 0 &&
                (cell_cost[icy * kGridCells + nx] == kImpassable || cell_cost[ny * kGridCells + icx] == kImpassable)) {
                continue;
            }
            relax(static_cast<size_t>(next), current_cost + st.cost + cell_cost[next]);
        }
    }
    settled_cells_ = settled;
    // What still waits needs no clearing: the next search starts with no
    // bucket filled, every bucket's tail -1 and every cell kUnreached, so no
    // stale link is read.
}

bool Planner::crossable_sonar_cell(const uint8_t* sonar_row, const uint8_t* floor_row, unsigned column,
                                   bool camera_looks) const {
    if (floor_row == nullptr) {
        return sonar_row[column] < config_.relaxed_sonar_solid;
    }
    // Seen bare often enough: what the sonar put there is a wide beam's smear.
    if (floor_row[column] >= config_.relaxed_floor_frames) {
        return true;
    }
    // Not looked at yet and weakly held: worth going to look (see the
    // config), when there is a camera to look (without one, every cell is
    // unseen for good).
    return camera_looks && floor_row[column] == 0 && sonar_row[column] < config_.relaxed_unseen_below;
}

bool Planner::any_crossable_cell(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision,
                                 bool use_vision, const HistogramGrid* floor_seen) const {
    if (!use_sonar) {
        return false;
    }
    FW_ASSERT(vision.config().max_certainty < 255);
    for (int ly = 0; ly < kGridCells; ++ly) {
        const int iy = origin_iy_ + ly;
        const uint8_t* sonar_row = sonar.storage_row(iy);
        const uint8_t* vision_row = vision.storage_row(iy);
        const uint8_t* floor_row = floor_seen != nullptr ? floor_seen->storage_row(iy) : nullptr;
        // A whole row at once, without a branch a cell (a fixed-length
        // loop the compiler vectorizes); the first row with one answers.
        // The same rule as crossable_sonar_cell() (with camera_looks =
        // use_vision), cell by cell.
        const uint8_t sonar_sure = config_.sonar_occupied;
        const uint8_t camera_sure = use_vision ? config_.vision_occupied : uint8_t{255};  // 255: never (< 255 always)
        uint8_t any = 0;
        if (floor_row != nullptr) {
            const uint8_t frames = config_.relaxed_floor_frames;
            const uint8_t unseen_below = use_vision ? config_.relaxed_unseen_below : uint8_t{0};  // 0: none
            for (int column = 0; column < kGridCells; ++column) {
                const uint8_t seen_bare = static_cast<uint8_t>(floor_row[column] >= frames);
                const uint8_t unseen_weak =
                    static_cast<uint8_t>((floor_row[column] == 0) & (sonar_row[column] < unseen_below));
                any |= static_cast<uint8_t>((sonar_row[column] >= sonar_sure) & (vision_row[column] < camera_sure) &
                                            (seen_bare | unseen_weak));
            }
        } else {
            const uint8_t solid = config_.relaxed_sonar_solid;
            for (int column = 0; column < kGridCells; ++column) {
                any |= static_cast<uint8_t>((sonar_row[column] >= sonar_sure) & (vision_row[column] < camera_sure) &
                                            (sonar_row[column] < solid));
            }
        }
        if (any != 0) {
            return true;
        }
    }
    return false;
}

Planner::Outcome Planner::plan_with_fallbacks(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision,
                                              bool use_vision, double robot_x_m, double robot_y_m, double goal_x_m,
                                              double goal_y_m, const HistogramGrid* floor_seen, bool last_failed) {
    // In a run of failed plans (a goal walled in), or of relaxed ones, the
    // region's try most likely fails too: then it asks first whether a way
    // exists at all. So it does after a call whose region's try failed and
    // whose whole window's found a way (a way round that leaves the region):
    // in the walled lab with the camera, 57 failed region searches of 3,460
    // cells each, a seventh of the run's searching, became 3, and 3 of 126
    // region tries that found a way asked first for nothing.
    // (The floor seen bare matters to the strict plans only for the smear rule.)
    const HistogramGrid* strict_floor = config_.smear_floor_frames > 0 ? floor_seen : nullptr;
    // Then, too, the region's question is asked on the whole window's cost
    // map without the hysteresis, which the whole window's try then reuses
    // when the answer is no (a failed try forgets the path, so its own map
    // would lack the hysteresis too): inside the region the cells cost
    // what the region's own map gives them (the region's transform scans
    // the band's reach beyond it), but for the hysteresis, which never
    // makes a cell impassable, so the answer is the region's own map's;
    // nothing outside the region is read. When the answer is yes the
    // region's own map is built for its search (plan_try()). In the walled
    // lab with the camera, 371 plans asked so, 3 found a way.
    const bool ask_region = last_failed || region_failed_;
    const bool region_way =
        plan_try(sonar, use_sonar, vision, use_vision, robot_x_m, robot_y_m, goal_x_m, goal_y_m, false, strict_floor,
                 false, ask_region, ask_region ? CostMap::build_whole_window : CostMap::build);
    region_failed_ = !region_way;
    if (region_way ||
        plan_try(sonar, use_sonar, vision, use_vision, robot_x_m, robot_y_m, goal_x_m, goal_y_m, false, strict_floor,
                 true, true, whole_map_plain_ ? CostMap::reuse : CostMap::build)) {
        return Outcome{true, false};
    }
    // The relaxed plan's map differs from the whole window's just built only
    // by its crossable sonar cells (a kind of its own): with none, its region
    // is part of that map, which has just been found to hold no way, and
    // nothing is redone.
    if (!any_crossable_cell(sonar, use_sonar, vision, use_vision, floor_seen)) {
        return Outcome{false, false};
    }
    // The relaxed plan searches a region round the robot and the goal
    // (relaxed_region_margin_m, narrower than the strict tries'), not the
    // whole window: it is there to take the robot to look again at what
    // lies between it and the goal. A relaxed search settles every cell
    // cheaper than its way (a wall crossed costs it about 1,500), and where
    // the camera's floor grid makes a room's walls crossable (the camera
    // sees a wall's foot as bare floor, not blue) that is the free unknown
    // outside the room too: in the walled lab, 12,000 cells a search over
    // the whole window, every other cycle; 3,200 in the strict tries'
    // region (b21r-sim 1.58x), 790 in its own (1.13x more; README).
    const bool relaxed = plan_try(sonar, use_sonar, vision, use_vision, robot_x_m, robot_y_m, goal_x_m, goal_y_m, true,
                                  floor_seen, false, true, CostMap::build);
    return Outcome{relaxed, relaxed};
}

bool Planner::plan(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                   double robot_x_m, double robot_y_m, double goal_x_m, double goal_y_m, bool relaxed,
                   const HistogramGrid* floor_seen, bool whole_window) {
    return plan_try(sonar, use_sonar, vision, use_vision, robot_x_m, robot_y_m, goal_x_m, goal_y_m, relaxed, floor_seen,
                    whole_window, whole_window || relaxed, CostMap::build);
}

bool Planner::plan_try(const HistogramGrid& sonar, bool use_sonar, const HistogramGrid& vision, bool use_vision,
                       double robot_x_m, double robot_y_m, double goal_x_m, double goal_y_m, bool relaxed,
                       const HistogramGrid* floor_seen, bool whole_window, bool ask_first, CostMap map) {
    FW_ASSERT(sonar.origin_ix() == vision.origin_ix() && sonar.origin_iy() == vision.origin_iy());
    FW_ASSERT(map != CostMap::reuse || (whole_map_plain_ && origin_ix_ == sonar.origin_ix() &&
                                        origin_iy_ == sonar.origin_iy()));
    arrays_as_configured_ = false;  // the arrays change from here on
    // (Kept only through a reuse; set again below by a whole window's build.)
    whole_map_plain_ = whole_map_plain_ && map == CostMap::reuse;
    origin_ix_ = sonar.origin_ix();
    origin_iy_ = sonar.origin_iy();

    const int robot_lx = cell_index(robot_x_m) - origin_ix_;
    const int robot_ly = cell_index(robot_y_m) - origin_iy_;
    // A goal outside the window: the window cell nearest to it on the line
    // from the robot (2 cells in from the edge).
    double gx = static_cast<double>(cell_index(goal_x_m) - origin_ix_);
    double gy = static_cast<double>(cell_index(goal_y_m) - origin_iy_);
    const double lo = 2.0, hi = static_cast<double>(kGridCells - 3);
    double t = 1.0;
    const double ux = gx - robot_lx, uy = gy - robot_ly;
    if (gx < lo) t = std::fmin(t, (lo - robot_lx) / ux);
    if (gx > hi) t = std::fmin(t, (hi - robot_lx) / ux);
    if (gy < lo) t = std::fmin(t, (lo - robot_ly) / uy);
    if (gy > hi) t = std::fmin(t, (hi - robot_ly) / uy);
    const int goal_lx = clamp_int(static_cast<int>(std::lround(robot_lx + t * ux)), 0, kGridCells - 1);
    const int goal_ly = clamp_int(static_cast<int>(std::lround(robot_ly + t * uy)), 0, kGridCells - 1);
    const int goal_local = goal_ly * kGridCells + goal_lx;
    robot_local_ = -1;
    if (robot_lx < 0 || robot_lx >= kGridCells || robot_ly < 0 || robot_ly >= kGridCells) {
        path_length_ = 0;
        return false;
    }
    // The search's region: the box round the robot and the goal, with a
    // margin for the ways round what lies between (bounded work per plan).
    const double margin_m = relaxed ? config_.relaxed_region_margin_m : config_.region_margin_m;
    const int margin = whole_window ? kGridCells : static_cast<int>(margin_m / kCellSize_m);
    region_x0_ = clamp_int((robot_lx < goal_lx ? robot_lx : goal_lx) - margin, 0, kGridCells - 1);
    region_x1_ = clamp_int((robot_lx > goal_lx ? robot_lx : goal_lx) + margin, 0, kGridCells - 1);
    region_y0_ = clamp_int((robot_ly < goal_ly ? robot_ly : goal_ly) - margin, 0, kGridCells - 1);
    region_y1_ = clamp_int((robot_ly > goal_ly ? robot_ly : goal_ly) + margin, 0, kGridCells - 1);
    if (map == CostMap::build) {
        build_cost_map(sonar, use_sonar, vision, use_vision, relaxed, floor_seen);
    } else if (map == CostMap::build_whole_window) {
        // The whole window's map without the hysteresis (plan_with_fallbacks()).
        const int x0 = region_x0_, x1 = region_x1_, y0 = region_y0_, y1 = region_y1_;
        const int path_length = path_length_;
        region_x0_ = 0;
        region_y0_ = 0;
        region_x1_ = kGridCells - 1;
        region_y1_ = kGridCells - 1;
        path_length_ = 0;
        build_cost_map(sonar, use_sonar, vision, use_vision, relaxed, floor_seen);
        path_length_ = path_length;
        region_x0_ = x0;
        region_x1_ = x1;
        region_y0_ = y0;
        region_y1_ = y1;
        whole_map_plain_ = true;
    }
    // The goal's own cell may be inside an inflated obstacle (a goal next to
    // a wall): the plan starts there anyway, so the robot gets as near as it can.
    cell_cost_[goal_local] = 0;
    // Where the search stops: the robot's cell, or, when the robot stands
    // inside an inflated obstacle (it was mapped too late), the passable cell
    // within 3 cells nearest to it, so that it can get out.
    const int stop_local = nearest_passable(robot_ly * kGridCells + robot_lx);
    if (stop_local < 0) {
        path_length_ = 0;
        return false;
    }
    // The second and third tries (the whole window, the relaxed plan) come
    // after a try that found no way, and fail most often: a search that
    // fails settles every cell the goal can reach in its box (the whole
    // window's 12,000 in the walled lab). Whether the robot's cell can
    // be reached at all is a cheaper question (costs do not matter to it),
    // answered first for them (`ask_first`); only when it can does the
    // search run.
    search_ran_ = false;
    if (ask_first && !connected(goal_local, stop_local)) {
        path_length_ = 0;
        return false;
    }
    if (whole_map_plain_ && !whole_window && path_length_ > 0 && config_.off_path_cost > 0) {
        // The region's search on its own map, with the hysteresis the whole
        // window's lacks (the same cells impassable: the same stop).
        build_cost_map(sonar, use_sonar, vision, use_vision, relaxed, floor_seen);
        whole_map_plain_ = false;
        cell_cost_[goal_local] = 0;
    }
    search(goal_local, stop_local);
    search_ran_ = true;
    if (cost_to_goal_[stop_local] == kUnreached) {
        path_length_ = 0;
        return false;
    }
    robot_local_ = stop_local;
    remember_path();
    return true;
}

// Whether the search from goal_local would reach stop_local. The search's
// moves are 8-connected onto passable cells inside the region, but a
// diagonal step needs both cells beside it passable, and then the two
// straight steps through either of them reach the same cell: the cells the
// search can reach are the 4-connected component of goal_local among the
// passable cells of the region. connected_by_rows() answers that with one
// bit a cell, a row at a time; in a maze that needs more sweeps than
// kMaxConnectSweeps, the floods (bounded by the cells) answer instead.
bool Planner::connected(int goal_local, int stop_local) {
    if (goal_local == stop_local) {
        return true;
    }
    const int by_rows = connected_by_rows(goal_local, stop_local);
    if (by_rows >= 0) {
        return by_rows == 1;
    }
    return connected_by_floods(goal_local, stop_local);
}

namespace {

using RowBits = unsigned __int128;  // one bit a window column (x = bit x)

// Within a row, every passable cell (a bit of `passable`) joined to a
// reached one by passable cells: the reached bits spread up each run of
// passable bits by a carry (adding the run to its reached bits carries
// through the run from the lowest reached bit up), and down each run by
// doubling shifts (after the shift by k, a bit knows of a reached one up to
// 2k - 1 bits above it across passable bits).
RowBits fill_runs(RowBits reached, RowBits passable) {
    RowBits up = (((reached + passable) ^ passable) & passable) | reached;
    RowBits run = passable;
    for (int shift = 1; shift < 128; shift *= 2) {
        up |= run & (up >> shift);
        run &= run >> shift;
    }
    return up;
}

}  // namespace

// The region's rows as bit masks of passable cells; from the goal's bit,
// sweeps down and up the rows spread the reached bits to the row before or
// after (straight steps) and along each row (fill_runs), until the robot's
// bit is reached (1) or a sweep changes nothing (0). settled_cells_ counts
// the cells reached. -1: no answer within kMaxConnectSweeps sweeps.
int Planner::connected_by_rows(int goal_local, int stop_local) {
    static_assert(kGridCells == 128, "a window row is one 128-bit mask");
    static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the row's bytes read eight at a time, the first lowest");
    const RowBits one = 1;
    const RowBits region_columns = (region_x1_ - region_x0_ + 1 == 128 ? ~RowBits{0}
                                                                        : ((one << (region_x1_ - region_x0_ + 1)) - 1))
                                   << region_x0_;
    for (int y = region_y0_; y <= region_y1_; ++y) {
        const uint8_t* costs = cell_cost_ + y * kGridCells;
        RowBits bits = 0;
#if defined(__SSE2__)
        // Sixteen cells a step: a byte compare with 255 (impassable) and the
        // bytes' high bits gathered into a 16-bit mask (SSE2, every x86-64).
        uint64_t halves[2] = {0, 0};
        for (int x = 0; x < kGridCells; x += 16) {
            const __m128i cells = _mm_loadu_si128(reinterpret_cast<const __m128i*>(costs + x));
            const unsigned blocked = static_cast<unsigned>(
                _mm_movemask_epi8(_mm_cmpeq_epi8(cells, _mm_set1_epi8(static_cast<char>(kImpassable)))));
            halves[x / 64] |= static_cast<uint64_t>(~blocked & 0xFFFFu) << (x % 64);
        }
        bits = (static_cast<RowBits>(halves[1]) << 64) | halves[0];
#else
        // Eight cells a step: a byte of 255 (impassable) is the only one whose
        // complement is 0; the exact zero-byte test marks those bytes' high
        // bits, and a multiplication gathers the eight marks into one byte.
        for (int x = 0; x < kGridCells; x += 8) {
            uint64_t word = 0;
            std::memcpy(&word, costs + x, sizeof word);
            const uint64_t inverted = ~word;
            const uint64_t low7 = 0x7F7F7F7F7F7F7F7Full;
            const uint64_t zero_bytes = ~(((inverted & low7) + low7) | inverted | low7);  // 0x80 where a byte was 255
            const uint64_t impassable = ((zero_bytes >> 7) * 0x0102040810204080ull) >> 56;  // byte k's mark at bit k
            bits |= static_cast<RowBits>(~impassable & 0xFFu) << x;
        }
#endif
        passable_rows_[y] = bits & region_columns;
        reached_rows_[y] = 0;
    }
    const int goal_x = goal_local % kGridCells, goal_y = goal_local / kGridCells;
    const int stop_x = stop_local % kGridCells, stop_y = stop_local / kGridCells;
    const RowBits stop_bit = one << stop_x;
    reached_rows_[goal_y] = fill_runs(one << goal_x, passable_rows_[goal_y]);
    auto answer = [&](int result) {
        int cells = 0;
        for (int y = region_y0_; y <= region_y1_; ++y) {
            const RowBits r = reached_rows_[y];
            cells += __builtin_popcountll(static_cast<uint64_t>(r)) + __builtin_popcountll(static_cast<uint64_t>(r >> 64));
        }
        settled_cells_ = cells;
        return result;
    };
    // Each sweep starts at the goal's row, where the reached cells are.
    for (int sweep = 0; sweep < kMaxConnectSweeps; ++sweep) {
        bool changed = false;
        const bool down = sweep % 2 == 0;
        const int step = down ? -1 : 1;
        const int first = down ? region_y1_ - 1 : region_y0_ + 1;
        const int end = down ? region_y0_ - 1 : region_y1_ + 1;
        for (int y = first; y != end; y += step) {
            const RowBits from_next = reached_rows_[y - step] & passable_rows_[y];
            if ((from_next & ~reached_rows_[y]) == 0) {
                continue;  // nothing more from the row before
            }
            const RowBits now = fill_runs(reached_rows_[y] | from_next, passable_rows_[y]);
            reached_rows_[y] = now;
            changed = true;
        }
        if ((reached_rows_[stop_y] & stop_bit) != 0) {
            return answer(1);
        }
        if (!changed && sweep > 0) {
            return answer(0);
        }
    }
    return -1;
}

// Whether the search from goal_local would reach stop_local: the same moves
// (8-connected inside the region, onto passable cells, no diagonal step past
// an impassable corner), which join cells both ways, so two breadth-first
// floods, one from each end, taking a cell in turn, answer it: yes when they
// meet, no when either runs out of cells first (the robot's pocket or the
// goal's walled box is all there is on that side). The work is at most
// twice the smaller side's cells, a byte per cell. Scratch: the transform's
// array as the marks, the search's bucket links as the two queues.
// settled_cells_ counts the cells flooded.
bool Planner::connected_by_floods(int goal_local, int stop_local) {
    if (goal_local == stop_local) {
        return true;
    }
    uint8_t* side = distance_scratch_;  // 0 not reached, 1 from the goal, 2 from the robot
    std::memset(side, 0, kPlannerCells);
    // The goal's queue in the bucket links' `next` fields, the robot's in
    // their `prev` fields: both scratch between searches (a search reads a
    // link only after writing it).
    int head[2] = {0, 0}, tail[2] = {1, 1};
    bucket_links_[0].next = static_cast<int16_t>(goal_local);
    bucket_links_[0].prev = static_cast<int16_t>(stop_local);
    side[goal_local] = 1;
    side[stop_local] = 2;
    settled_cells_ = 0;
    // One cell of side k taken from its queue and its neighbours visited, in
    // kSteps' order (the order decides which meeting is found first, and so
    // settled_cells_): 1 the floods met, 0 not yet, -1 the side ran out.
    // Instantiated once per side (k a constant), so the queue and the mark
    // are chosen at compile time.
    auto flood_one = [&](auto side_tag) {
        constexpr int k = decltype(side_tag)::value;
        if (head[k] == tail[k]) {
            return -1;
        }
        int current = 0;
        if constexpr (k == 0) {
            current = bucket_links_[head[0]].next;
        } else {
            current = bucket_links_[head[1]].prev;
        }
        ++head[k];
        ++settled_cells_;
        const int cx = current % kGridCells, cy = current / kGridCells;
        constexpr uint8_t mine = static_cast<uint8_t>(k + 1);
        bool met = false;
        auto visit = [&](int next) {
            if (met || side[next] == mine) {
                return;
            }
            if (side[next] != 0) {
                met = true;  // the other flood's cell
                return;
            }
            side[next] = mine;
            if constexpr (k == 0) {
                bucket_links_[tail[0]++].next = static_cast<int16_t>(next);
            } else {
                bucket_links_[tail[1]++].prev = static_cast<int16_t>(next);
            }
        };
        if (cx > region_x0_ && cx < region_x1_ && cy > region_y0_ && cy < region_y1_) {
            // Inside the region's border: the search's fast path (run_search).
            const uint8_t* c = cell_cost_ + current;
            const bool east = c[1] != kImpassable, west = c[-1] != kImpassable;
            const bool north = c[kGridCells] != kImpassable, south = c[-kGridCells] != kImpassable;
            if (east) visit(current + 1);
            if (west) visit(current - 1);
            if (north) visit(current + kGridCells);
            if (south) visit(current - kGridCells);
            if (east && north && c[kGridCells + 1] != kImpassable) visit(current + kGridCells + 1);
            if (east && south && c[1 - kGridCells] != kImpassable) visit(current + 1 - kGridCells);
            if (west && north && c[kGridCells - 1] != kImpassable) visit(current + kGridCells - 1);
            if (west && south && c[-1 - kGridCells] != kImpassable) visit(current - 1 - kGridCells);
            return met ? 1 : 0;
        }
        for (const Step& st : kSteps) {
            const int nx = cx + st.dx, ny = cy + st.dy;
            if (nx < region_x0_ || nx > region_x1_ || ny < region_y0_ || ny > region_y1_) {
                continue;
            }
            const int next = ny * kGridCells + nx;
            if (cell_cost_[next] == kImpassable) {
                continue;
            }
            if (st.dx != 0 && st.dy != 0 &&
                (cell_cost_[cy * kGridCells + nx] == kImpassable || cell_cost_[ny * kGridCells + cx] == kImpassable)) {
                continue;
            }
            visit(next);
        }
        return met ? 1 : 0;
    };
    for (;;) {
        const int goal_side = flood_one(std::integral_constant<int, 0>{});
        if (goal_side != 0) {
            return goal_side > 0;
        }
        const int robot_side = flood_one(std::integral_constant<int, 1>{});
        if (robot_side != 0) {
            return robot_side > 0;
        }
    }
}

int Planner::nearest_passable(int local) const {
    const int x0 = local % kGridCells, y0 = local / kGridCells;
    int best = -1;
    int best_d2 = 1 << 30;
    for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
            const int x = x0 + dx, y = y0 + dy;
            if (x < region_x0_ || x > region_x1_ || y < region_y0_ || y > region_y1_ ||
                cell_cost_[y * kGridCells + x] == kImpassable || dx * dx + dy * dy >= best_d2) {
                continue;
            }
            best_d2 = dx * dx + dy * dy;
            best = y * kGridCells + x;
        }
    }
    return best;
}

int Planner::nearest_reached(int local) const {
    const int x0 = local % kGridCells, y0 = local / kGridCells;
    int best = -1;
    uint32_t best_cost = kUnreached;
    for (int radius = 0; radius <= 3 && best < 0; ++radius) {
        for (int dy = -radius; dy <= radius; ++dy) {
            for (int dx = -radius; dx <= radius; ++dx) {
                const int x = x0 + dx, y = y0 + dy;
                if (x < 0 || x >= kGridCells || y < 0 || y >= kGridCells) {
                    continue;
                }
                if (cost_to_goal_[y * kGridCells + x] < best_cost) {
                    best_cost = cost_to_goal_[y * kGridCells + x];
                    best = y * kGridCells + x;
                }
            }
        }
    }
    return best;
}

void Planner::remember_path() {
    path_length_ = 0;
    int current = robot_local_;
    while (current >= 0 && path_length_ < kMaxPathCells) {
        path_ix_[path_length_] = static_cast<int16_t>(origin_ix_ + current % kGridCells);
        path_iy_[path_length_] = static_cast<int16_t>(origin_iy_ + current / kGridCells);
        ++path_length_;
        current = descend(current);
    }
}

int Planner::descend(int local) const {
    const int cx = local % kGridCells, cy = local / kGridCells;
    int best = -1;
    uint32_t best_cost = cost_to_goal_[local];
    for (const Step& s : kSteps) {
        const int nx = cx + s.dx, ny = cy + s.dy;
        if (nx < 0 || nx >= kGridCells || ny < 0 || ny >= kGridCells) {
            continue;
        }
        const int next = ny * kGridCells + nx;
        if (cost_to_goal_[next] < best_cost) {
            best_cost = cost_to_goal_[next];
            best = next;
        }
    }
    return best;
}

bool Planner::line_passable(int from_local, int to_local) const {
    const double x0 = from_local % kGridCells, y0 = from_local / kGridCells;
    const double x1 = to_local % kGridCells, y1 = to_local / kGridCells;
    const int samples = 2 * static_cast<int>(std::fmax(std::fabs(x1 - x0), std::fabs(y1 - y0))) + 1;
    for (int i = 1; i <= samples; ++i) {
        const double f = static_cast<double>(i) / samples;
        const int x = static_cast<int>(std::lround(x0 + f * (x1 - x0)));
        const int y = static_cast<int>(std::lround(y0 + f * (y1 - y0)));
        if (cell_cost_[y * kGridCells + x] == kImpassable) {
            return false;
        }
    }
    return true;
}

bool Planner::waypoint(double robot_x_m, double robot_y_m, double* x_m, double* y_m) const {
    if (robot_local_ < 0) {
        return false;
    }
    // The robot's cell now (it has moved since the plan when the plan is
    // reused between re-plans), or the reached cell nearest to it.
    const int here = local_index(cell_index(robot_x_m), cell_index(robot_y_m));
    const int from = here >= 0 ? nearest_reached(here) : -1;
    if (from < 0) {
        return false;
    }
    // Down the path from the robot's cell, as far as lookahead_m: the
    // waypoint is the mean of the cells the robot sees in a straight line
    // in the outer quarter of that stretch (0.6-0.8 m). One cell would step the steering
    // angle by up to 7 deg (a 10 cm cell 0.8 m away) each time the path's
    // next cell changes; the mean moves smoothly (the corridor test's
    // heading deviation falls from 3 to under 2 deg).
    const int start = from;
    const int sx = start % kGridCells, sy = start / kGridCells;
    const int max_steps = static_cast<int>(config_.lookahead_m / kCellSize_m * 1.5) + 1;
    double sum_x = 0.0, sum_y = 0.0;
    int used = 0;
    int current = start;
    for (int step = 0; step < max_steps; ++step) {
        const int next = descend(current);
        if (next < 0) {
            break;  // the goal cell
        }
        current = next;
        const double dx = (current % kGridCells - sx) * kCellSize_m;
        const double dy = (current / kGridCells - sy) * kCellSize_m;
        const double d = std::hypot(dx, dy);
        if (d > config_.lookahead_m) {
            break;
        }
        if (d >= kWaypointFrom * config_.lookahead_m && line_passable(start, current)) {
            sum_x += current % kGridCells;
            sum_y += current / kGridCells;
            ++used;
        }
    }
    double lx, ly;
    if (used > 0) {
        lx = sum_x / used;
        ly = sum_y / used;
    } else {
        // Nothing in sight out there (a turn right at the robot): the next cell down.
        const int next = descend(start);
        const int cell = next >= 0 ? next : start;
        lx = cell % kGridCells;
        ly = cell / kGridCells;
    }
    *x_m = (origin_ix_ + lx + 0.5) * kCellSize_m;
    *y_m = (origin_iy_ + ly + 0.5) * kCellSize_m;
    return true;
}

}  // namespace nav
}  // namespace app
