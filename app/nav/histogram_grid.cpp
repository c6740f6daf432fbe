// The histogram grids and their updates: see histogram_grid.hpp.
#include "nav/histogram_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "hal/assert.hpp"
#include "hal/cpu_features.hpp"
#include "nav/blue_cells.hpp"

namespace app {
namespace nav {
namespace {

constexpr int kHalfGrid = kGridCells / 2;

}  // namespace

double cell_centre_m(int index) { return (static_cast<double>(index) + 0.5) * kCellSize_m; }

HistogramGrid::HistogramGrid() { clear(); }

void HistogramGrid::clear() {
    std::memset(cells_, 0, sizeof(cells_));
    origin_ix_ = 0;
    origin_iy_ = 0;
}

void HistogramGrid::clear_storage_column(int ix) {
    const unsigned column = storage_column(ix);
    for (int row = 0; row < kGridCells; ++row) {
        cells_[static_cast<unsigned>(row) * kGridCells + column] = 0;
    }
}

void HistogramGrid::clear_storage_row(int iy) {
    std::memset(cells_ + (static_cast<unsigned>(iy) & kGridMask) * kGridCells, 0, kGridCells);
}

void HistogramGrid::recenter(double x_m, double y_m) {
    const int new_ix = cell_index(x_m) - kHalfGrid;
    const int new_iy = cell_index(y_m) - kHalfGrid;
    const int shift_x = new_ix - origin_ix_;
    const int shift_y = new_iy - origin_iy_;
    if (shift_x >= kGridCells || shift_x <= -kGridCells || shift_y >= kGridCells || shift_y <= -kGridCells) {
        std::memset(cells_, 0, sizeof(cells_));
    } else {
        // The columns leaving on one side are the storage the entering ones
        // reuse: clearing the leaving world columns clears both.
        for (int ix = origin_ix_; ix < new_ix; ++ix) {
            clear_storage_column(ix);
        }
        for (int ix = new_ix + kGridCells; ix < origin_ix_ + kGridCells; ++ix) {
            clear_storage_column(ix);
        }
        for (int iy = origin_iy_; iy < new_iy; ++iy) {
            clear_storage_row(iy);
        }
        for (int iy = new_iy + kGridCells; iy < origin_iy_ + kGridCells; ++iy) {
            clear_storage_row(iy);
        }
    }
    origin_ix_ = new_ix;
    origin_iy_ = new_iy;
}

bool HistogramGrid::increment(int ix, int iy) { return increment_by(ix, iy, config_.increment); }

bool HistogramGrid::increment_by(int ix, int iy, uint8_t amount) {
    if (!contains(ix, iy)) {
        return false;
    }
    uint8_t& value = cell(ix, iy);
    const int raised = value + amount;
    value = static_cast<uint8_t>(raised > config_.max_certainty ? config_.max_certainty : raised);
    return true;
}

void HistogramGrid::decrement(int ix, int iy, uint8_t amount) {
    if (!contains(ix, iy)) {
        return;
    }
    uint8_t& value = cell(ix, iy);
    value = static_cast<uint8_t>(value > amount ? value - amount : 0);
}

void HistogramGrid::decrement_run(int ix0, int ix1, int iy, uint8_t amount) {
    if (iy < origin_iy_ || iy >= origin_iy_ + kGridCells) {
        return;
    }
    const int lo = std::max(ix0, origin_ix_), hi = std::min(ix1, origin_ix_ + kGridCells - 1);
    uint8_t* row = cells_ + (static_cast<unsigned>(iy) & kGridMask) * kGridCells;
#if defined(__SSE2__)
    // A run of up to 16 cells that does not wrap round the row: one masked
    // saturating subtraction of 16 bytes (the same numbers), without the
    // loop whose varying length a branch predictor misses (a cone's runs
    // are 3-4 cells, a row of them per reading).
    const unsigned start = static_cast<unsigned>(lo) & kGridMask;
    const int length = hi - lo + 1;
    if (length > 0 && length <= 16 && start + 16 <= static_cast<unsigned>(kGridCells)) {
        static const uint8_t kOnes[32] = {255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255};
        const __m128i in_run = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kOnes + 16 - length));
        const __m128i by = _mm_and_si128(_mm_set1_epi8(static_cast<char>(amount)), in_run);
        __m128i* const at = reinterpret_cast<__m128i*>(row + start);
        _mm_storeu_si128(at, _mm_subs_epu8(_mm_loadu_si128(at), by));
        return;
    }
#endif
    for (int ix = lo; ix <= hi; ++ix) {
        uint8_t& value = row[static_cast<unsigned>(ix) & kGridMask];
        value = static_cast<uint8_t>(value > amount ? value - amount : 0);
    }
}

void HistogramGrid::decrement_column_run(int ix, int iy0, int iy1, uint8_t amount) {
    if (ix < origin_ix_ || ix >= origin_ix_ + kGridCells) {
        return;
    }
    const int lo = std::max(iy0, origin_iy_), hi = std::min(iy1, origin_iy_ + kGridCells - 1);
    uint8_t* column = cells_ + (static_cast<unsigned>(ix) & kGridMask);
    for (int iy = lo; iy <= hi; ++iy) {
        // (A cell at 0 stays 0 and is not stored: most of a cone's are, and
        // each sits on a line of its own.)
        uint8_t& value = column[(static_cast<unsigned>(iy) & kGridMask) * kGridCells];
        if (value != 0) {
            value = static_cast<uint8_t>(value > amount ? value - amount : 0);
        }
    }
}

void HistogramGrid::set(int ix, int iy, uint8_t value) {
    if (contains(ix, iy)) {
        cell(ix, iy) = value > config_.max_certainty ? config_.max_certainty : value;
    }
}

namespace {

// Decrements the cells the acoustic axis crosses from the sensor up to, and
// not including, the echo's cell. A grid traversal (Amanatides and Woo):
// every cell the segment enters, once; bounded by the cells of the longest
// range plus the corners.
void clear_beam(HistogramGrid& grid, const SonarSample& sample, int hit_ix, int hit_iy, uint8_t amount) {
    int ix = cell_index(sample.sensor_x_m);
    int iy = cell_index(sample.sensor_y_m);
    const double dx = std::cos(sample.axis_rad);
    const double dy = std::sin(sample.axis_rad);
    const int step_x = dx > 0.0 ? 1 : -1;
    const int step_y = dy > 0.0 ? 1 : -1;
    constexpr double kFar = 1e300;
    const double t_delta_x = dx != 0.0 ? kCellSize_m / std::fabs(dx) : kFar;
    const double t_delta_y = dy != 0.0 ? kCellSize_m / std::fabs(dy) : kFar;
    const double next_x = (static_cast<double>(ix) + (step_x > 0 ? 1.0 : 0.0)) * kCellSize_m;
    const double next_y = (static_cast<double>(iy) + (step_y > 0 ? 1.0 : 0.0)) * kCellSize_m;
    double t_max_x = dx != 0.0 ? (next_x - sample.sensor_x_m) / dx : kFar;
    double t_max_y = dy != 0.0 ? (next_y - sample.sensor_y_m) / dy : kFar;
    // 4 m of 10 cm cells crosses at most 2 x 40 + 2 cell borders.
    constexpr int kMaxSteps = 2 * 41 + 2;
    for (int step = 0; step < kMaxSteps; ++step) {
        if ((ix == hit_ix && iy == hit_iy) || std::fmin(t_max_x, t_max_y) > sample.range_m) {
            return;
        }
        grid.decrement(ix, iy, amount);
        if (t_max_x < t_max_y) {
            ix += step_x;
            t_max_x += t_delta_x;
        } else {
            iy += step_y;
            t_max_y += t_delta_y;
        }
    }
}

// Decrements every cell whose centre is inside the cone and nearer than
// the echo less one cell. Bounded: the cone's bounding box at 4 m and 7.5
// deg is under 45 x 45 cells.
// The trigonometry of one reading's cone: its axis (c, s) and the half
// angle's, worked out once by the caller (the axis's for the echo's cell
// too, the half angle's for every reading of a batch).
struct ConeTrig {
    double c, s;                // cos and sin of the axis
    double cos_half, sin_half;  // of the half angle
};

// Within this of a row interval's end the cone's exact test decides a cell
// (clear_cone); the interval's rounding is some 1e-7 m at worst.
constexpr double kUnsure_m = 1e-5;

// The first cell whose centre is at or above x_m, and the last at or below it
// (cell_index's rounding may make either one cell more or less where a
// centre lies within 1e-15 m of x_m: the callers' x_m lie kUnsure_m beyond
// an interval's end, where a cell is outside the cone either way).
int first_centre_at_or_above(double x_m) { return cell_index(x_m - 0.5 * kCellSize_m) + 1; }
int last_centre_at_or_below(double x_m) { return cell_index(x_m - 0.5 * kCellSize_m); }

// Whether both edges of a cone along (c, s) cross the rows well away from
// running along them: the inward normals' x components (n1x, n2x below)
// are 1e-3 or more in size.
bool edges_cross_rows(double c, double s, double cos_half, double sin_half) {
    return std::fabs(s * cos_half + c * sin_half) >= 1e-3 && std::fabs(-(s * cos_half - c * sin_half)) >= 1e-3;
}

// What a cone's rows (or columns: see clear_cone_lines()) meet it in, the
// numbers that are the same on every row.
struct ConeLines {
    double sensor_x_m, sensor_y_m;
    double reach2;                     // the reach squared
    double lower_slopes[2], upper_slopes[2];
    int lower_edges, upper_edges;      // how many slopes of each
    int x0, x1;                        // the bounding box's columns
};

// A batch of rows' meeting with the cone: for each, its offset from the
// sensor (oy), the interval of x the sector holds ([lo_m, hi_m], before
// the widening for rounding) and the first and last cells whose centres
// are not surely outside it (clamped to the box).
constexpr int kConeRowBatch = 4;
struct ConeRowBatch {
    double oy[kConeRowBatch];
    double lo_m[kConeRowBatch], hi_m[kConeRowBatch];
    int first[kConeRowBatch], last[kConeRowBatch];
};

// One row of the batch, entry j: the sector's chord, cut by each edge that
// bounds an end (x = slope * oy: a multiplication a row, not a division).
void cone_row(const ConeLines& cone, int iy, int j, ConeRowBatch* rows) {
    const double oy = cell_centre_m(iy) - cone.sensor_y_m;
    const double half_chord2 = cone.reach2 - oy * oy;
    const double half_chord = half_chord2 > 0.0 ? std::sqrt(half_chord2) : 0.0;
    double lo = -half_chord, hi = half_chord;
    // (Comparisons, not fmax/fmin: those are calls at -O2, and nothing here is NaN.)
    for (int k = 0; k < cone.lower_edges; ++k) {
        const double bound = cone.lower_slopes[k] * oy;
        lo = bound > lo ? bound : lo;
    }
    for (int k = 0; k < cone.upper_edges; ++k) {
        const double bound = cone.upper_slopes[k] * oy;
        hi = bound < hi ? bound : hi;
    }
    rows->oy[j] = oy;
    rows->lo_m[j] = cone.sensor_x_m + lo;
    rows->hi_m[j] = cone.sensor_x_m + hi;
    rows->first[j] = std::max(cone.x0, first_centre_at_or_above(rows->lo_m[j] - kUnsure_m));
    rows->last[j] = std::min(cone.x1, last_centre_at_or_below(rows->hi_m[j] + kUnsure_m));
}

#if defined(__x86_64__)
// cell_index() of four coordinates, one a lane: the same product,
// truncation and step down below a negative whole number.
__attribute__((target("avx2"), always_inline)) inline __m128i cell_index_of_four(__m256d coordinate_m) {
    const __m256d cells = _mm256_mul_pd(coordinate_m, _mm256_set1_pd(1.0 / kCellSize_m));
    const __m128i truncated = _mm256_cvttpd_epi32(cells);
    const __m256d above = _mm256_cmp_pd(_mm256_cvtepi32_pd(truncated), cells, _CMP_GT_OQ);
    // The compare's 64-bit lanes (all ones: -1) as 32-bit ones.
    const __m128i step_down = _mm256_castsi256_si128(
        _mm256_permutevar8x32_epi32(_mm256_castpd_si256(above), _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
    return _mm_add_epi32(truncated, step_down);
}

// cone_row() of rows iy .. iy + 3, a row a lane: the same operations in
// the same order (the square root is exact in both; max and min pick as
// the comparisons do, the second operand when equal).
__attribute__((target("avx2"))) void cone_rows_avx2(const ConeLines& cone, int iy, ConeRowBatch* rows) {
    const __m256d row = _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(iy), _mm_setr_epi32(0, 1, 2, 3)));
    // cell_centre_m(iy) - sensor_y_m.
    const __m256d centre = _mm256_mul_pd(_mm256_add_pd(row, _mm256_set1_pd(0.5)), _mm256_set1_pd(kCellSize_m));
    const __m256d oy = _mm256_sub_pd(centre, _mm256_set1_pd(cone.sensor_y_m));
    const __m256d half_chord2 = _mm256_sub_pd(_mm256_set1_pd(cone.reach2), _mm256_mul_pd(oy, oy));
    // (0 where the square is not positive: the root of a negative, NaN, masked away.)
    const __m256d half_chord = _mm256_and_pd(_mm256_sqrt_pd(half_chord2),
                                             _mm256_cmp_pd(half_chord2, _mm256_setzero_pd(), _CMP_GT_OQ));
    __m256d lo = _mm256_xor_pd(half_chord, _mm256_set1_pd(-0.0)), hi = half_chord;
    for (int k = 0; k < cone.lower_edges; ++k) {
        lo = _mm256_max_pd(_mm256_mul_pd(_mm256_set1_pd(cone.lower_slopes[k]), oy), lo);
    }
    for (int k = 0; k < cone.upper_edges; ++k) {
        hi = _mm256_min_pd(_mm256_mul_pd(_mm256_set1_pd(cone.upper_slopes[k]), oy), hi);
    }
    const __m256d lo_m = _mm256_add_pd(_mm256_set1_pd(cone.sensor_x_m), lo);
    const __m256d hi_m = _mm256_add_pd(_mm256_set1_pd(cone.sensor_x_m), hi);
    _mm256_storeu_pd(rows->oy, oy);
    _mm256_storeu_pd(rows->lo_m, lo_m);
    _mm256_storeu_pd(rows->hi_m, hi_m);
    // first_centre_at_or_above(lo_m - kUnsure_m) and last_centre_at_or_below(hi_m + kUnsure_m).
    const __m256d half_cell = _mm256_set1_pd(0.5 * kCellSize_m), unsure = _mm256_set1_pd(kUnsure_m);
    const __m128i first = _mm_add_epi32(
        cell_index_of_four(_mm256_sub_pd(_mm256_sub_pd(lo_m, unsure), half_cell)), _mm_set1_epi32(1));
    const __m128i last = cell_index_of_four(_mm256_sub_pd(_mm256_add_pd(hi_m, unsure), half_cell));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(rows->first), _mm_max_epi32(_mm_set1_epi32(cone.x0), first));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(rows->last), _mm_min_epi32(_mm_set1_epi32(cone.x1), last));
}
#else
void cone_rows_avx2(const ConeLines& cone, int iy, ConeRowBatch* rows) {
    for (int j = 0; j < kConeRowBatch; ++j) {
        cone_row(cone, iy + j, j, rows);
    }
}
#endif

// clear_cone()'s cells, line by line: the rows (x along them) or, with
// kByColumns, the columns, the caller having swapped x and y (the sensor's
// coordinates and the axis's cosine and sine): then "x" below is y, "iy" a
// column. Either way the cells cleared are those whose centre passes
// inside() (see clear_cone()).
template <bool kByColumns>
void clear_cone_lines(HistogramGrid& grid, double sensor_x_m, double sensor_y_m, double c, double s,
                      const ConeTrig& trig, double reach_m, uint8_t amount, bool lanes) {
    const double cos_half = trig.cos_half;
    const double spread_m = reach_m * trig.sin_half;
    // The cone's bounding box: the apex, and the far ends of its two edges and axis.
    const double far_x = sensor_x_m + reach_m * c, far_y = sensor_y_m + reach_m * s;
    ConeLines cone;
    cone.sensor_x_m = sensor_x_m;
    cone.sensor_y_m = sensor_y_m;
    cone.x0 = cell_index(std::fmin(sensor_x_m, far_x) - spread_m);
    cone.x1 = cell_index(std::fmax(sensor_x_m, far_x) + spread_m);
    const int y0 = cell_index(std::fmin(sensor_y_m, far_y) - spread_m);
    const int y1 = cell_index(std::fmax(sensor_y_m, far_y) + spread_m);
    const double reach2 = reach_m * reach_m;
    cone.reach2 = reach2;
    // Each row meets the cone (a sector: the disc of the reach and the wedge
    // between the two edges) in one interval of x. It is computed first,
    // widened by a cell on each side for rounding, and only its cells are
    // tested, with the exact test below: the same cells as the whole box's,
    // a fifth of the tests for a cone across the grid's diagonal. The
    // wedge's edges at +-half: inward normals n1 = (sin(a+h), -cos(a+h)) and
    // n2 = (-sin(a-h), cos(a-h)); a point is inside when n . (ox, oy) >= 0.
    const double sin_half = trig.sin_half;
    const double n1x = s * cos_half + c * sin_half, n1y = -(c * cos_half - s * sin_half);
    const double n2x = -(s * cos_half - c * sin_half), n2y = c * cos_half + s * sin_half;
    // Where an edge meets a row: x = slope * oy, slope = -ny / nx (the
    // interval's widening by a cell covers its rounding many times over).
    // An edge along the rows (|nx| < 1e-9) bounds nothing; nx > 0 bounds x
    // from below.
    struct EdgeBound {
        bool bounds;
        bool lower;
        double slope;
    };
    auto edge_bound = [](double nx, double ny) {
        return EdgeBound{!(std::fabs(nx) < 1e-9), nx > 0.0, std::fabs(nx) < 1e-9 ? 0.0 : -ny / nx};
    };
    const EdgeBound edges[2] = {edge_bound(n1x, n1y), edge_bound(n2x, n2y)};
    // The slopes of the edges that bound each end, in the edges' order (the
    // same on every row: sorted out once, not tested a row).
    cone.lower_edges = 0;
    cone.upper_edges = 0;
    for (const EdgeBound& edge : edges) {
        if (edge.bounds && edge.lower) {
            cone.lower_slopes[cone.lower_edges++] = edge.slope;
        } else if (edge.bounds) {
            cone.upper_slopes[cone.upper_edges++] = edge.slope;
        }
    }
    // An edge nearly along the rows meets a row at an x that rounding moves
    // far (its error over the edge's |nx|): then every cell near the
    // interval's ends is tested, as the widened interval's walk does. Else
    // the interval's ends are good to far better than kUnsure_m (the chord's
    // square root near the tangent rows included: about 1e-7 m at worst).
    const bool well_conditioned = edges_cross_rows(c, s, cos_half, sin_half);
    // The rows' intervals a batch at a time, with `lanes` (AVX2) a row a
    // lane (a cone's rows are independent; the same numbers either way).
    const int x0 = cone.x0, x1 = cone.x1;
    for (int batch_y = y0; batch_y <= y1; batch_y += kConeRowBatch) {
        ConeRowBatch rows;
        const int in_batch = std::min(kConeRowBatch, y1 - batch_y + 1);
        if (lanes) {
            cone_rows_avx2(cone, batch_y, &rows);
        } else {
            for (int j = 0; j < in_batch; ++j) {
                cone_row(cone, batch_y + j, j, &rows);
            }
        }
        for (int j = 0; j < in_batch; ++j) {
            const int iy = batch_y + j;
            const double oy = rows.oy[j];
            auto inside = [&](int ix) {
                const double ox = cell_centre_m(ix) - sensor_x_m;
                const double d2 = ox * ox + oy * oy;
                const double along = ox * c + oy * s;
                // Inside the cone: along > 0 and along / d >= cos(half angle).
                return !(d2 > reach2 || along <= 0.0 || along * along < cos_half * cos_half * d2);
            };
            // The cells inside are one run (a sector of less than a half disc
            // is convex, and so is its meeting with a row): its ends are found
            // with the exact test, and the cells between them are inside
            // without a test of their own.
            int first = 0, last = 0;
            const double lo_m = rows.lo_m[j], hi_m = rows.hi_m[j];
            if (well_conditioned) {
                // The interval [lo, hi] is where the exact test holds, up to
                // rounding far below kUnsure_m: a centre farther than that
                // inside it passes the test, one farther outside fails it.
                // Only centres within kUnsure_m of an end are tested (a cell
                // in a hundred thousand); the ends start at the first and
                // last centres not surely outside.
                // (Those lie inside the widened interval below, so only the
                // bounding box clamps them.)
                first = rows.first[j];
                last = rows.last[j];
                while (first <= last && cell_centre_m(first) <= lo_m + kUnsure_m && !inside(first)) {
                    ++first;
                }
                while (last >= first && cell_centre_m(last) >= hi_m - kUnsure_m && !inside(last)) {
                    --last;
                }
                if (first > last) {
                    continue;
                }
            } else {
                // From each end of the interval widened by a cell inwards.
                const int row_x0 = std::max(x0, cell_index(lo_m) - 1);
                const int row_x1 = std::min(x1, cell_index(hi_m) + 1);
                first = row_x0;
                last = row_x1;
                while (first <= row_x1 && !inside(first)) {
                    ++first;
                }
                if (first > row_x1) {
                    continue;
                }
                while (last > first && !inside(last)) {
                    --last;
                }
            }
            if (kByColumns) {
                grid.decrement_column_run(iy, first, last, amount);
            } else {
                grid.decrement_run(first, last, iy, amount);
            }
        }
    }
}

// The cells whose centre is inside the cone and nearer than the echo less
// one cell, decremented. A cone along the columns crosses many rows in
// short runs (the rows' work is per row: some 120 instructions a row, 3.8
// cells a run in the walled lab), so it is cleared column by column, which
// clears the same cells: where both ways are well conditioned (no edge near
// a row or a column) each finds exactly the cells whose centre passes
// inside(), whose sums and products (ox * ox + oy * oy, ox * c + oy * s)
// are the same numbers with x and y swapped (IEEE addition and
// multiplication commute); and a cell's decrement does not depend on
// another's. Otherwise (an edge along a row or a column, where rounding
// decides the cells on it and a line's run is its hull) the rows, as ever.
// (Measured: the walled lab's cones 33.0 M instructions to 27.6 M, its whole run
// 302.6 M to 297.1 M; the lab mission's 86.8 M to 84.8 M.)
void clear_cone(HistogramGrid& grid, const SonarSample& sample, const ConeTrig& trig, uint8_t amount, bool lanes) {
    const double reach_m = sample.range_m - kCellSize_m;
    if (reach_m <= 0.0) {
        return;
    }
    const double c = trig.c, s = trig.s;
    const double cos_half = trig.cos_half, sin_half = trig.sin_half;
    // clear_cone_lines()'s well_conditioned, for the rows and for the
    // columns (x and y swapped).
    const bool rows_conditioned = edges_cross_rows(c, s, cos_half, sin_half);
    const bool columns_conditioned = edges_cross_rows(s, c, cos_half, sin_half);
    if (std::fabs(s) > std::fabs(c) && rows_conditioned && columns_conditioned) {
        clear_cone_lines<true>(grid, sample.sensor_y_m, sample.sensor_x_m, s, c, trig, reach_m, amount, lanes);
    } else {
        clear_cone_lines<false>(grid, sample.sensor_x_m, sample.sensor_y_m, c, s, trig, reach_m, amount, lanes);
    }
}

}  // namespace

int add_sonar_readings(HistogramGrid& grid, const SonarGridConfig& config, const SonarSample* samples, int count) {
    FW_ASSERT(count >= 0 && count <= kMaxSonarSamples);
    FW_ASSERT(count == 0 || samples != nullptr);
    FW_ASSERT(config.max_range_m <= 4.0 + 1e-9);  // clear_beam's step bound
    FW_ASSERT(config.cone_half_angle_rad > 0.0 && config.cone_half_angle_rad < 1.5707963267948966);  // convex: clear_cone's runs
    ConeTrig trig{0.0, 0.0, std::cos(config.cone_half_angle_rad), std::sin(config.cone_half_angle_rad)};
    const bool lanes = config.cone_lanes && hal::cpu_has_avx2();
    int incremented = 0;
    for (int i = 0; i < count; ++i) {
        const SonarSample& sample = samples[i];
        if (sample.no_echo && config.clear_on_no_echo) {
            SonarSample silent = sample;
            silent.range_m = config.no_echo_clear_range_m;
            trig.c = std::cos(silent.axis_rad);
            trig.s = std::sin(silent.axis_rad);
            if (config.clear_cone) {
                clear_cone(grid, silent, trig, config.clear_amount, lanes);
            } else {
                const int far_ix = cell_index(silent.sensor_x_m + silent.range_m * trig.c);
                const int far_iy = cell_index(silent.sensor_y_m + silent.range_m * trig.s);
                clear_beam(grid, silent, far_ix, far_iy, config.clear_amount);
            }
            continue;
        }
        if (!sample.valid || !(sample.range_m >= config.min_range_m) || !(sample.range_m <= config.max_range_m)) {
            continue;
        }
        trig.c = std::cos(sample.axis_rad);
        trig.s = std::sin(sample.axis_rad);
        // Section 5.3.1: the cell on the acoustic axis at the measured range.
        const int hit_ix = cell_index(sample.sensor_x_m + sample.range_m * trig.c);
        const int hit_iy = cell_index(sample.sensor_y_m + sample.range_m * trig.s);
        if (config.clear_cone) {
            clear_cone(grid, sample, trig, config.clear_amount, lanes);
        } else if (config.clear_along_beam) {
            clear_beam(grid, sample, hit_ix, hit_iy, config.clear_amount);
        }
        if (grid.increment_by(hit_ix, hit_iy,
                                     config.weigh_by_range && sample.range_m > config.far_range_m
                                         ? config.far_increment
                                         : grid.config().increment)) {
            ++incremented;
        }
    }
    return incremented;
}

int VisionGridUpdater::add_frame(HistogramGrid& grid, const VisionGridConfig& config, const BlueCellCounts& counts) {
    FW_ASSERT(config.window_cells >= 1 && config.window_cells <= kMaxVisionWindowCells && config.window_cells % 2 == 1);
    // The window is the middle of the counts' square (both centred on the
    // camera's cell), or the square itself.
    const int size = config.window_cells;
    FW_ASSERT(counts.size() >= size);
    const int offset = (counts.size() - size) / 2;
    last_size_ = size;
    last_low_ix_ = counts.low_ix() + offset;
    last_low_iy_ = counts.low_iy() + offset;
    const int min_spread = BlueCellCounts::spread_places(config.min_spread_m);
    FW_ASSERT(min_spread == 0 || counts.has_places());
    // Only the box of the cells holding a point can hold a blue cell (a
    // count of 0 is no more than min_points_exclusive, when that is >= 0):
    // the rest of the window is marked not blue at once.
    int x0 = 0, x1 = size - 1, y0 = 0, y1 = size - 1;
    if (counts.has_point_cells() && config.min_points_exclusive >= 0) {
        std::memset(blue_, 0, static_cast<size_t>(size) * static_cast<size_t>(size));
        x0 = std::max(0, counts.box_x0() - offset);
        x1 = std::min(size - 1, counts.box_x1() - offset);
        y0 = std::max(0, counts.box_y0() - offset);
        y1 = std::min(size - 1, counts.box_y1() - offset);
    }
    box_x0_ = x0;
    box_x1_ = x1;
    box_y0_ = y0;
    box_y1_ = y1;
    int incremented = 0;
    for (int dy = y0; dy <= y1; ++dy) {
        for (int dx = x0; dx <= x1; ++dx) {
            const int cell = counts.index(dx + offset, dy + offset);
            // (Without the rule the count alone: the same answer, one array read.)
            const bool blue = min_spread > 0 ? counts.is_blue(cell, config.min_points_exclusive, min_spread)
                                             : counts.points_in(cell) > config.min_points_exclusive;
            blue_[dy * size + dx] = blue ? 1 : 0;
            if (blue && grid.increment(last_low_ix_ + dx, last_low_iy_ + dy)) {
                ++incremented;
            }
        }
    }
    return incremented;
}

void PlacedFootprint::place(const CameraFootprint& footprint, double camera_x_m, double camera_y_m,
                            double heading_rad) {
    const double c = std::cos(heading_rad), s = std::sin(heading_rad);
    for (int k = 0; k < 4; ++k) {
        const FloorPoint& p = footprint.corners[k];
        x_m[k] = camera_x_m + c * p.x_m - s * p.y_m;
        y_m[k] = camera_y_m + s * p.x_m + c * p.y_m;
    }
    for (int k = 0; k < 4; ++k) {
        const int n = (k + 1) & 3;
        edge_m[k] = std::hypot(x_m[n] - x_m[k], y_m[n] - y_m[k]);
    }
}

bool PlacedFootprint::run_along_x(double py_m, double margin_m, double* lo_m, double* hi_m) const {
    // Edge k holds where a (py - y_k) - b (px - x_k) >= margin x edge (a, b
    // its run along x and y): b (px - x_k) <= c, an upper bound on px for
    // b > 0, a lower one for b < 0. With |b| >= 1 mm the bound's rounding
    // (some 1e-11 m for coordinates of metres) is far below kUnsureRun_m,
    // and a point farther than that inside it passes inside()'s test of the
    // edge, one farther outside fails it.
    constexpr double kLeastRun_m = 1e-3;
    double lo = -1e300, hi = 1e300;
    for (int k = 0; k < 4; ++k) {
        const int n = (k + 1) & 3;
        const double a = x_m[n] - x_m[k], b = y_m[n] - y_m[k];
        if (std::fabs(b) < kLeastRun_m) {
            return false;
        }
        const double bound = x_m[k] + (a * (py_m - y_m[k]) - margin_m * edge_m[k]) / b;
        if (b > 0.0) {
            hi = bound < hi ? bound : hi;
        } else {
            lo = bound > lo ? bound : lo;
        }
    }
    *lo_m = lo;
    *hi_m = hi;
    return true;
}

int VisionGridUpdater::clear_floor(HistogramGrid& grid, HistogramGrid& floor, const VisionGridConfig& config,
                                   const CameraFootprint& footprint, double robot_x_m, double robot_y_m,
                                   double heading_rad) {
    (void)config;  // add_frame() of the same frame has applied it: blue_
    // The footprint in the world, then the inside test per cell centre of
    // the last frame's square: a cell counts only with its centre half a
    // cell inside, so the view's edges, where a blue base shows only in
    // part, clear nothing.
    PlacedFootprint view;
    view.place(footprint, robot_x_m, robot_y_m, heading_rad);
    // (A row's cells are inside between the ends of its run, run_along_x():
    // only a centre within kUnsureRun_m of an end is tested, and a row with
    // an edge along it is tested cell by cell.)
    const double margin_m = 0.5 * kCellSize_m;
    constexpr double kUnsure_m = PlacedFootprint::kUnsureRun_m;
    // A centre inside the view lies within its corners' box: the rows of
    // the square beyond that box by more than a cell (far beyond any
    // rounding) are out of view whole.
    double view_y0_m = view.y_m[0], view_y1_m = view.y_m[0];
    for (int k = 1; k < 4; ++k) {
        view_y0_m = std::min(view_y0_m, view.y_m[k]);
        view_y1_m = std::max(view_y1_m, view.y_m[k]);
    }
    int seen = 0;
    for (int dy = 0; dy < last_size_; ++dy) {
        const int iy = last_low_iy_ + dy;
        const double py = cell_centre_m(iy);
        if (py < view_y0_m - kCellSize_m || py > view_y1_m + kCellSize_m) {
            std::memset(&in_view_[dy * last_size_], 0, static_cast<size_t>(last_size_));
            continue;
        }
        double lo_m = 0.0, hi_m = 0.0;
        const bool run = view.run_along_x(py, margin_m, &lo_m, &hi_m);
        for (int dx = 0; dx < last_size_; ++dx) {
            const int ix = last_low_ix_ + dx;
            const double px = cell_centre_m(ix);
            const bool surely_in = run && px > lo_m + kUnsure_m && px < hi_m - kUnsure_m;
            const bool surely_out = run && (px < lo_m - kUnsure_m || px > hi_m + kUnsure_m);
            const bool inside = surely_in || (!surely_out && view.inside(px, py, margin_m));
            in_view_[dy * last_size_ + dx] = inside ? 1 : 0;
            if (!inside) {
                continue;
            }
            if (blue_[dy * last_size_ + dx] != 0) {
                floor.set(ix, iy, 0);
                continue;
            }
            grid.decrement(ix, iy, 1);
            (void)floor.increment(ix, iy);
            ++seen;
        }
    }
    return seen;
}

namespace {

// Whether the sonar grid holds an echo (any certainty) in the cell or one
// of its eight neighbours: a blue cell the ring also hears is a tall base,
// which neither doubt below applies to.
bool echo_near(const HistogramGrid& sonar, int ix, int iy) {
    for (int ey = -1; ey <= 1; ++ey) {
        for (int ex = -1; ex <= 1; ++ex) {
            if (sonar.at(ix + ex, iy + ey) > 0) {
                return true;
            }
        }
    }
    return false;
}

}  // namespace

int VisionGridUpdater::mark_doubt_beside_blue(HistogramGrid& grid, const HistogramGrid& floor,
                                              const HistogramGrid* sonar, const VisionGridConfig& config,
                                              const CameraFootprint& footprint, double radius_m, uint8_t level,
                                              double robot_x_m, double robot_y_m, double heading_rad,
                                              double keep_clear_m) {
    (void)config;  // add_frame() of the same frame has applied it: blue_
    FW_ASSERT(radius_m >= 0.0 && radius_m <= 0.5);
    const int reach = static_cast<int>(radius_m / kCellSize_m + 1e-9);  // cells; at most 5
    const int reach2 = reach * reach;
    const double keep2 = keep_clear_m * keep_clear_m;
    // The view's far edge, ahead of the robot (corners 2 and 3 are the far ones).
    const double far_ahead_m = std::fmin(footprint.corners[2].x_m, footprint.corners[3].x_m);
    const double c = std::cos(heading_rad), s = std::sin(heading_rad);
    int raised = 0;
    for (int dy = box_y0_; dy <= box_y1_; ++dy) {  // (add_frame(): no blue cell outside)
        for (int dx = box_x0_; dx <= box_x1_; ++dx) {
            if (blue_[dy * last_size_ + dx] == 0) {
                continue;
            }
            if (sonar != nullptr && echo_near(*sonar, last_low_ix_ + dx, last_low_iy_ + dy)) {
                continue;
            }
            // A blue cell: its neighbours within the radius (a disc of cells).
            for (int ny = dy - reach; ny <= dy + reach; ++ny) {
                for (int nx = dx - reach; nx <= dx + reach; ++nx) {
                    const int ox = nx - dx, oy = ny - dy;
                    if (ox * ox + oy * oy > reach2) {
                        continue;
                    }
                    // Outside the frame's square: unknown whether in view (the
                    // far edge reaches beyond the square ahead), and far off.
                    if (nx < 0 || nx >= last_size_ || ny < 0 || ny >= last_size_ ||
                        in_view_[ny * last_size_ + nx] != 0) {
                        continue;  // or seen this frame: blue (counted) or bare (cleared)
                    }
                    const int ix = last_low_ix_ + nx, iy = last_low_iy_ + ny;
                    if (floor.at(ix, iy) != 0 || grid.at(ix, iy) >= level) {
                        continue;
                    }
                    const double rx = cell_centre_m(ix) - robot_x_m, ry = cell_centre_m(iy) - robot_y_m;
                    if (rx * rx + ry * ry < keep2 || rx * c + ry * s > far_ahead_m) {
                        continue;
                    }
                    grid.set(ix, iy, level);
                    ++raised;
                }
            }
        }
    }
    return raised;
}

int VisionGridUpdater::mark_doubt_behind_short_blue(HistogramGrid& grid, const HistogramGrid& floor,
                                                    const HistogramGrid& sonar, const SonarSample* samples,
                                                    int sample_count, double depth_m, double round_m,
                                                    uint8_t level, double camera_x_m, double camera_y_m,
                                                    double keep_clear_m) {
    FW_ASSERT(sample_count >= 0 && sample_count <= kMaxSonarSamples);
    FW_ASSERT(sample_count == 0 || samples != nullptr);
    FW_ASSERT(depth_m >= 0.0 && depth_m <= 1.0);
    FW_ASSERT(round_m >= 0.0 && round_m <= 0.5);
    // Each reading's axis once (not once a blue cell), and only when a blue
    // cell with no echo near it asks (most frames have none: no blue, or
    // tall bases the ring echoes from).
    double axis_c[kMaxSonarSamples], axis_s[kMaxSonarSamples];
    bool axes_known = false;
    const double cos_axis = std::cos(kPassedOverAxis_rad);
    auto passed_over = [&](double x_m, double y_m) {
        if (!axes_known) {
            for (int i = 0; i < sample_count; ++i) {
                axis_c[i] = std::cos(samples[i].axis_rad);
                axis_s[i] = std::sin(samples[i].axis_rad);
            }
            axes_known = true;
        }
        for (int i = 0; i < sample_count; ++i) {
            const SonarSample& sample = samples[i];
            if (!sample.valid) {
                continue;
            }
            const double ox = x_m - sample.sensor_x_m, oy = y_m - sample.sensor_y_m;
            const double along = ox * axis_c[i] + oy * axis_s[i];
            const double d2 = ox * ox + oy * oy;
            // In front, near the axis (along / d >= cos), and short of the echo.
            if (along > 0.0 && along * along >= cos_axis * cos_axis * d2 &&
                std::sqrt(d2) < sample.range_m - kPassedOverMargin_m) {
                return true;
            }
        }
        return false;
    };
    // The ray sampled every half cell: a cell met twice is at `level` the
    // second time and left alone; one the ray only clips at a corner may be
    // missed, which the planner's inflation (0.36 m) covers.
    const double step_m = 0.5 * kCellSize_m;
    const int steps = static_cast<int>(depth_m / step_m + 1e-9);  // at most 20
    const int reach = static_cast<int>(round_m / kCellSize_m + 1e-9);  // cells; at most 5
    const double keep2 = keep_clear_m * keep_clear_m;
    int raised = 0;
    // A cell in doubt unless the camera saw it this frame (blue, counted,
    // or bare, cleared) or ever saw it bare, it is at the level already, or
    // it lies within keep_clear_m of the camera.
    auto raise = [&](int ix, int iy) {
        const int nx = ix - last_low_ix_, ny = iy - last_low_iy_;
        const bool in_square = nx >= 0 && nx < last_size_ && ny >= 0 && ny < last_size_;
        if (in_square && in_view_[ny * last_size_ + nx] != 0) {
            return;
        }
        if (!grid.contains(ix, iy) || floor.at(ix, iy) != 0 || grid.at(ix, iy) >= level) {
            return;
        }
        const double rx = cell_centre_m(ix) - camera_x_m, ry = cell_centre_m(iy) - camera_y_m;
        if (rx * rx + ry * ry < keep2) {
            return;
        }
        grid.set(ix, iy, level);
        ++raised;
    };
    for (int dy = box_y0_; dy <= box_y1_; ++dy) {  // (add_frame(): no blue cell outside)
        for (int dx = box_x0_; dx <= box_x1_; ++dx) {
            if (blue_[dy * last_size_ + dx] == 0) {
                continue;
            }
            const int bx = last_low_ix_ + dx, by = last_low_iy_ + dy;
            const double blue_x_m = cell_centre_m(bx), blue_y_m = cell_centre_m(by);
            if (echo_near(sonar, bx, by) || !passed_over(blue_x_m, blue_y_m)) {
                continue;
            }
            const double ray_x = blue_x_m - camera_x_m, ray_y = blue_y_m - camera_y_m;
            const double ray_m = std::hypot(ray_x, ray_y);
            if (ray_m <= 0.0) {
                continue;
            }
            for (int k = 1; k <= steps; ++k) {
                const double t = step_m * k / ray_m;
                raise(cell_index(blue_x_m + t * ray_x), cell_index(blue_y_m + t * ray_y));
            }
            for (int oy = -reach; oy <= reach; ++oy) {
                for (int ox = -reach; ox <= reach; ++ox) {
                    if (ox * ox + oy * oy <= reach * reach) {
                        raise(bx + ox, by + oy);
                    }
                }
            }
        }
    }
    return raised;
}

}  // namespace nav
}  // namespace app
