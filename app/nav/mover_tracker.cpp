// Obstacles that move: see mover_tracker.hpp.
#include "nav/mover_tracker.hpp"

#include <cmath>
#include <cstring>

#include "hal/assert.hpp"

namespace app {
namespace nav {
namespace {

constexpr int kHalfSquare = kMoverSquareCells / 2;
// A blob this near where a track was predicted is that track: a mover at
// 1.2 m/s goes 4 cm a frame at 30 fps, 12 cm a control cycle; the seen
// part's centroid moves by up to a base's radius as it turns in the view.
constexpr double kMatchRadius_m = 0.5;
// A track's evidence of moving: the fresh cells of its blobs, the older
// updates' weighing less by kEvidenceDecay each; a mover's leading edge
// enters a new row of cells every few updates (a 0.5 m base at 0.3 m/s:
// five cells every third of a second), a static base's edge a stray cell
// now and then (the pose's error): two cells, more than one stray one.
// Measured on the crossing sweep (52 of 64 reached): 3 reach 51, 4 reach 49.
constexpr double kEvidenceDecay = 0.9;
constexpr double kMovingEvidence = 2.0;
// Forgotten after two seconds unseen: a mover beside the robot stays on
// the map that long, out of the camera's view.
constexpr double kLostAfter_s = 2.0;
// A blob's velocity is measured over its cells and this many round them
// (a mover at 1.2 m/s goes 12 cm a control cycle), from at least this many
// points in each frame (a few cells' worth: fewer say little).
constexpr int kVelocityMarginCells = 2;
constexpr double kMinVelocityPoints = 30.0;
// Each measurement moves a track's velocity this share of the way: a frame
// pair's centroids jitter by a few cm, i.e. tenths of a m/s at 10 Hz.
constexpr double kVelocityGain = 0.3;
// The predicted way is marked at points this far apart (half a cell: no
// cell of the swept band is missed), and at most this many of them.
constexpr double kStampStep_m = 0.05;
constexpr int kMaxStampSteps = 64;
// A moving track's way is marked at least as long as at this speed: the
// measured speed is low by up to half where the view cuts the base (the
// part seen moves less than the base), its direction is not.
constexpr double kLeastWaySpeed_mps = 0.5;

// The tracker's square is the largest counts' less their last column and
// row (BlueCellCounts: the same corner); its cells are indexed as theirs.
static_assert(kMoverSquareCells < kBlueSquareCells && kHalfSquare == kBlueSquareHalf,
              "the counts' square holds the tracker's");
int square_index(int lx, int ly) { return ly * kBlueSquareCells + lx; }

// A blob's size: its cells' extent across, the larger of x and y.
double blob_size_m(int min_x, int max_x, int min_y, int max_y) {
    const int across = (max_x - min_x > max_y - min_y ? max_x - min_x : max_y - min_y) + 1;
    return across * kCellSize_m;
}

}  // namespace

void MoverTracker::configure(const MoverTrackerConfig& config, const VisionGridConfig& blue_rule) {
    // A moving track's direction is its velocity over its speed: the speed
    // must be bounded away from 0.
    FW_ASSERT(config.horizon_s >= 0.0 && config.min_speed_mps > 0.0 && config.max_size_m > 0.0);
    // A blue cell holds points (find_blobs() looks for blobs only where there are).
    FW_ASSERT(blue_rule.min_points_exclusive >= 0);
    config_ = config;
    min_points_exclusive_ = blue_rule.min_points_exclusive;
    min_spread_m_ = blue_rule.min_spread_m;
}

void MoverTracker::reset() {
    have_previous_ = false;
    for (MoverTrack& t : tracks_) {
        t = MoverTrack{};
    }
}

uint16_t MoverTracker::previous_points(int ix, int iy) const {
    const int lx = ix - previous_ox_, ly = iy - previous_oy_;
    return (lx >= 0 && lx < kMoverSquareCells && ly >= 0 && ly < kMoverSquareCells)
               ? previous_points_[square_index(lx, ly)]
               : static_cast<uint16_t>(0);
}

int MoverTracker::find_blobs(const BlueCellCounts& counts, const FloorPoint* blue, int count, double dt_s,
                             double robot_x_m, double robot_y_m, double heading_rad, const CameraFootprint& footprint,
                             const HistogramGrid* mapped) {
    // The counts are this frame's, in the largest square round the same cell.
    FW_ASSERT(counts.point_count() == count && counts.size() == kBlueSquareCells && counts.has_point_cells() &&
              counts.low_ix() == cell_index(robot_x_m) - kHalfSquare &&
              counts.low_iy() == cell_index(robot_y_m) - kHalfSquare);
    const int ox = counts.low_ix();
    const int oy = counts.low_iy();
    // The view in the world, this frame's and the last's; a cell is well
    // inside one with its centre a whole cell from every edge.
    PlacedFootprint view, last_view;
    view.place(footprint, robot_x_m, robot_y_m, heading_rad);
    last_view.place(footprint, previous_x_m_, previous_y_m_, previous_heading_rad_);  // unused before a first frame
    auto well_inside = [](const PlacedFootprint& v, int ix, int iy) {
        return v.inside(cell_centre_m(ix), cell_centre_m(iy), kCellSize_m);
    };
    std::memset(label_, 0, sizeof label_);
    // The box of the cells that hold a point, within the tracker's square
    // (empty: low > high).
    const int box_x0 = counts.box_x0(), box_y0 = counts.box_y0();
    const int box_x1 = counts.box_x1() < kMoverSquareCells ? counts.box_x1() : kMoverSquareCells - 1;
    const int box_y1 = counts.box_y1() < kMoverSquareCells ? counts.box_y1() : kMoverSquareCells - 1;
    // A cell is blue by the vision grid's rules: more points than its
    // threshold, spread across it at least min_spread_m in x and y (a
    // base's edge on a cell border puts a sliver into the next cell, which
    // grows and shrinks as the view moves: not a base's leading edge).
    const int min_spread = BlueCellCounts::spread_places(min_spread_m_);
    FW_ASSERT(min_spread == 0 || counts.has_places());
    auto is_blue = [&](int cell) { return counts.is_blue(cell, min_points_exclusive_, min_spread); };
    // 8-connected blobs of blue cells, labelled 1..kMaxBlobs; cells beyond
    // the last blob a frame can hold stay unlabelled (ignored). A blob
    // starts at its first cell in row order; a blue cell holds points, so
    // the starts are looked for in the points' box alone, in the same order
    // (the whole square was 4,096 tests a frame, 3 % of the lab's mission).
    int blobs = 0;
    int min_x[kMaxBlobs], max_x[kMaxBlobs], min_y[kMaxBlobs], max_y[kMaxBlobs];
    const int box_width = box_x1 - box_x0 + 1;
    const int box_cells = box_x1 >= box_x0 ? box_width * (box_y1 - box_y0 + 1) : 0;
    for (int k = 0; k < box_cells && blobs < kMaxBlobs; ++k) {
        const int start = square_index(box_x0 + k % box_width, box_y0 + k / box_width);
        if (!is_blue(start) || label_[start] != 0) {
            continue;
        }
        const int b = blobs++;
        blobs_[b] = Blob{0.0, 0.0, 0.0, 0, false, 0.0, 0.0};
        min_x[b] = max_x[b] = start % kBlueSquareCells;
        min_y[b] = max_y[b] = start / kBlueSquareCells;
        int head = 0, tail = 0;
        queue_[tail++] = static_cast<int16_t>(start);
        label_[start] = static_cast<int16_t>(b + 1);
        while (head < tail) {  // each cell enters the queue once: bounded by the square
            const int cell = queue_[head++];
            const int lx = cell % kBlueSquareCells, ly = cell / kBlueSquareCells;
            min_x[b] = lx < min_x[b] ? lx : min_x[b];
            max_x[b] = lx > max_x[b] ? lx : max_x[b];
            min_y[b] = ly < min_y[b] ? ly : min_y[b];
            max_y[b] = ly > max_y[b] ? ly : max_y[b];
            const int cx = lx + ox, cy = ly + oy;
            if (have_previous_ && previous_points(cx, cy) == 0 && well_inside(last_view, cx, cy) &&
                (mapped == nullptr || mapped->at(cx, cy) == 0)) {
                ++blobs_[b].fresh_cells;
            }
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = lx + dx, ny = ly + dy;
                    if (nx < 0 || nx >= kMoverSquareCells || ny < 0 || ny >= kMoverSquareCells) {
                        continue;
                    }
                    const int next = square_index(nx, ny);
                    if (is_blue(next) && label_[next] == 0) {
                        label_[next] = static_cast<int16_t>(b + 1);
                        queue_[tail++] = static_cast<int16_t>(next);
                    }
                }
            }
        }
    }
    // The centroids, of the points (a cell's points are where the base is).
    for (int b = 0; b < blobs; ++b) {
        sum_x_[b] = sum_y_[b] = 0.0;
        blob_points_[b] = 0;
    }
    // (The points come in image order, mostly many of one blob in a row:
    // that blob's sums are carried in registers meanwhile, not stored and
    // read back a point, the same additions in the same order.)
    int run_blob = -1;
    double run_sum_x = 0.0, run_sum_y = 0.0;
    int run_points = 0;
    auto end_run = [&]() {
        if (run_blob >= 0) {
            sum_x_[run_blob] = run_sum_x;
            sum_y_[run_blob] = run_sum_y;
            blob_points_[run_blob] = run_points;
        }
    };
    // (A point's cell is the counts'; a cell outside the tracker's square
    // has no label.)
    for (int k = 0; k < count; ++k) {
        const int cell = counts.point_cell(k);
        if (cell == BlueCellCounts::kNotInSquare) {
            continue;
        }
        const int b = label_[cell] - 1;
        if (b < 0) {
            continue;
        }
        if (b != run_blob) {
            end_run();
            run_blob = b;
            run_sum_x = sum_x_[b];
            run_sum_y = sum_y_[b];
            run_points = blob_points_[b];
        }
        run_sum_x += blue[k].x_m;
        run_sum_y += blue[k].y_m;
        ++run_points;
    }
    end_run();
    // Each blob's velocity, from this frame and the last, over the cells
    // round it that both views hold well inside: a part of the base out of
    // either view is left out of both centroids, so the view's own motion
    // does not move them (a base seen in part would seem to move with the
    // view's edge); what moves them is the base.
    // Not for a blob too large to be a mover (observe() passes it over: a
    // blue wall's, whose cells are most of the velocity's tests).
    for (int b = 0; b < blobs; ++b) {
        blobs_[b].size_m = blob_size_m(min_x[b], max_x[b], min_y[b], max_y[b]);
    }
    for (int b = 0; b < blobs && have_previous_ && dt_s > 0.0; ++b) {
        if (blobs_[b].size_m > config_.max_size_m) {
            continue;
        }
        double now_x = 0.0, now_y = 0.0, then_x = 0.0, then_y = 0.0;
        double now_n = 0.0, then_n = 0.0;
        for (int ly = min_y[b] - kVelocityMarginCells; ly <= max_y[b] + kVelocityMarginCells; ++ly) {
            for (int lx = min_x[b] - kVelocityMarginCells; lx <= max_x[b] + kVelocityMarginCells; ++lx) {
                if (lx < 0 || lx >= kMoverSquareCells || ly < 0 || ly >= kMoverSquareCells) {
                    continue;
                }
                const int cx = lx + ox, cy = ly + oy;
                const double now = counts.points_in(square_index(lx, ly)), then = previous_points(cx, cy);
                if ((now == 0.0 && then == 0.0) || !well_inside(view, cx, cy) ||
                    !well_inside(last_view, cx, cy)) {
                    continue;
                }
                now_x += now * cell_centre_m(cx);
                now_y += now * cell_centre_m(cy);
                now_n += now;
                then_x += then * cell_centre_m(cx);
                then_y += then * cell_centre_m(cy);
                then_n += then;
            }
        }
        if (now_n >= kMinVelocityPoints && then_n >= kMinVelocityPoints) {
            blobs_[b].has_velocity = true;
            blobs_[b].vx_mps = (now_x / now_n - then_x / then_n) / dt_s;
            blobs_[b].vy_mps = (now_y / now_n - then_y / then_n) / dt_s;
        }
    }
    // This frame's counts, for the next frame's fresh cells and velocity.
    std::memcpy(previous_points_, counts.points_per_cell(), sizeof previous_points_);
    previous_ox_ = ox;
    previous_oy_ = oy;
    for (int b = 0; b < blobs; ++b) {
        FW_ASSERT(blob_points_[b] > 0);  // a labelled cell has more than min_points_exclusive >= 0 points
        blobs_[b].x_m = sum_x_[b] / blob_points_[b];
        blobs_[b].y_m = sum_y_[b] / blob_points_[b];
    }
    return blobs;
}

void MoverTracker::coast(double dt_s) {
    for (MoverTrack& t : tracks_) {
        if (!t.active) {
            continue;
        }
        t.unseen_s += dt_s;
        if (t.unseen_s > kLostAfter_s) {
            t = MoverTrack{};
        }
    }
}

void MoverTracker::observe(const BlueCellCounts& counts, const FloorPoint* blue, int count, double dt_s,
                           double robot_x_m, double robot_y_m, double heading_rad, const CameraFootprint& footprint,
                           const HistogramGrid* mapped) {
    coast(dt_s);
    if (config_.horizon_s <= 0.0) {
        return;
    }
    const int blobs = find_blobs(counts, blue, count, dt_s, robot_x_m, robot_y_m, heading_rad, footprint, mapped);
    have_previous_ = true;
    previous_x_m_ = robot_x_m;
    previous_y_m_ = robot_y_m;
    previous_heading_rad_ = heading_rad;
    bool matched[kMaxMoverTracks] = {};
    for (int b = 0; b < blobs; ++b) {
        const Blob& blob = blobs_[b];
        if (blob.size_m > config_.max_size_m) {
            continue;
        }
        int best = -1;
        double best2 = kMatchRadius_m * kMatchRadius_m;
        for (int k = 0; k < kMaxMoverTracks; ++k) {
            const MoverTrack& t = tracks_[k];
            if (!t.active || matched[k]) {
                continue;
            }
            const double px = t.x_m + t.vx_mps * t.unseen_s, py = t.y_m + t.vy_mps * t.unseen_s;
            const double d2 = (blob.x_m - px) * (blob.x_m - px) + (blob.y_m - py) * (blob.y_m - py);
            if (d2 < best2) {
                best2 = d2;
                best = k;
            }
        }
        if (best < 0) {
            // A new track, in a free slot or the longest unseen one's (never
            // one this frame has seen: with every slot seen, the blob waits).
            int slot = -1;
            for (int k = 0; k < kMaxMoverTracks; ++k) {
                if (!tracks_[k].active) {
                    slot = k;
                    break;
                }
                if (!matched[k] && (slot < 0 || tracks_[k].unseen_s > tracks_[slot].unseen_s)) {
                    slot = k;
                }
            }
            if (slot < 0) {
                continue;
            }
            MoverTrack& t = tracks_[slot];
            t = MoverTrack{};
            t.x_m = blob.x_m;
            t.y_m = blob.y_m;
            t.radius_m = 0.5 * blob.size_m;
            t.vx_mps = blob.has_velocity ? blob.vx_mps : 0.0;
            t.vy_mps = blob.has_velocity ? blob.vy_mps : 0.0;
            t.active = true;
            matched[slot] = true;
            continue;
        }
        MoverTrack& t = tracks_[best];
        matched[best] = true;
        // The measurement over what both views hold; without one (a base
        // at the view's edge the whole time), the centroid's own step.
        double vx = blob.vx_mps, vy = blob.vy_mps;
        if (!blob.has_velocity && t.unseen_s > 0.0) {
            vx = (blob.x_m - t.x_m) / t.unseen_s;
            vy = (blob.y_m - t.y_m) / t.unseen_s;
        }
        if (blob.has_velocity || t.unseen_s > 0.0) {
            t.vx_mps += kVelocityGain * (vx - t.vx_mps);
            t.vy_mps += kVelocityGain * (vy - t.vy_mps);
        }
        t.evidence = kEvidenceDecay * t.evidence + blob.fresh_cells;
        t.x_m = blob.x_m;
        t.y_m = blob.y_m;
        t.radius_m = 0.5 * blob.size_m;
        t.unseen_s = 0.0;
    }
}

bool MoverTracker::moving(const MoverTrack& t) const {
    const double speed2 = t.vx_mps * t.vx_mps + t.vy_mps * t.vy_mps;
    return t.active && t.evidence >= kMovingEvidence && speed2 >= config_.min_speed_mps * config_.min_speed_mps;
}

int MoverTracker::moving_count() const {
    int n = 0;
    for (const MoverTrack& t : tracks_) {
        n += moving(t) ? 1 : 0;
    }
    return n;
}

int MoverTracker::stamp(HistogramGrid* grid, uint8_t certainty, double robot_x_m, double robot_y_m,
                        double keep_clear_m) const {
    int marked = 0;
    const double keep2 = keep_clear_m * keep_clear_m;
    for (const MoverTrack& t : tracks_) {
        if (!moving(t)) {
            continue;
        }
        const double speed = std::sqrt(t.vx_mps * t.vx_mps + t.vy_mps * t.vy_mps);
        const double length_m = std::fmax(speed, kLeastWaySpeed_mps) * config_.horizon_s;
        int steps = static_cast<int>(length_m / kStampStep_m) + 1;
        steps = steps > kMaxStampSteps ? kMaxStampSteps : steps;
        const double ux = t.vx_mps / speed, uy = t.vy_mps / speed;
        // The disc covers the cells its centre's reach touches: the seen
        // part's half extent and half a cell.
        const double reach_m = t.radius_m + 0.5 * kCellSize_m;
        const int reach_cells = static_cast<int>(reach_m / kCellSize_m) + 1;
        const double x0 = t.x_m + t.vx_mps * t.unseen_s, y0 = t.y_m + t.vy_mps * t.unseen_s;
        for (int step = 0; step < steps; ++step) {
            const double along = step * kStampStep_m < length_m ? step * kStampStep_m : length_m;
            const double px = x0 + ux * along, py = y0 + uy * along;
            const int cx = cell_index(px), cy = cell_index(py);
            for (int iy = cy - reach_cells; iy <= cy + reach_cells; ++iy) {
                for (int ix = cx - reach_cells; ix <= cx + reach_cells; ++ix) {
                    const double ex = cell_centre_m(ix) - px, ey = cell_centre_m(iy) - py;
                    const double rx = cell_centre_m(ix) - robot_x_m, ry = cell_centre_m(iy) - robot_y_m;
                    if (ex * ex + ey * ey > reach_m * reach_m || rx * rx + ry * ry < keep2 ||
                        !grid->contains(ix, iy) || grid->at(ix, iy) >= certainty) {
                        continue;
                    }
                    grid->set(ix, iy, certainty);
                    ++marked;
                }
            }
        }
    }
    return marked;
}

}  // namespace nav
}  // namespace app
