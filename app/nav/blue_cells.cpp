// A frame's blue points counted into cells once: see blue_cells.hpp.
#include "nav/blue_cells.hpp"

#include <cstring>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "hal/assert.hpp"
#include "hal/cpu_features.hpp"

namespace app {
namespace nav {
namespace {

// A point in a square of `size` cells from its corner at (low_x_m,
// low_y_m): its coordinates from the corner in cells (fx, fy) and its
// column and row, or false outside. Inside the square the coordinates are
// in [0, size), where truncation is floor.
inline bool in_square(const FloorPoint& point, double low_x_m, double low_y_m, int size, double* fx, double* fy,
                      int* column, int* row) {
    const double extent = static_cast<double>(size);
    *fx = (point.x_m - low_x_m) * (1.0 / kCellSize_m);
    *fy = (point.y_m - low_y_m) * (1.0 / kCellSize_m);
    if (!(*fx >= 0.0 && *fx < extent && *fy >= 0.0 && *fy < extent)) {
        return false;
    }
    *column = static_cast<int>(*fx);
    *row = static_cast<int>(*fy);
    return true;
}

}  // namespace

void BlueCellCounts::place_points(const FloorPoint* points, int first, int n, double low_x_m, double low_y_m,
                                  int size, int16_t* cells, Placed* placed) {
    for (int k = first; k < n; ++k) {
        double fx = 0.0, fy = 0.0;
        int column = 0, row = 0;
        if (!in_square(points[k], low_x_m, low_y_m, size, &fx, &fy, &column, &row)) {
            cells[k] = kNotInSquare;
            continue;
        }
        cells[k] = static_cast<int16_t>(row * size + column);
        placed->at_x[k] = static_cast<uint8_t>((fx - column) * kPlacesPerCell);
        placed->at_y[k] = static_cast<uint8_t>((fy - row) * kPlacesPerCell);
        placed->widen(column, row);
    }
}

#if defined(__x86_64__)
namespace {

// The low 32 bits of each of four 64-bit lanes (a double's compare mask:
// all ones or all zeros) as four 32-bit lanes.
__attribute__((target("avx2"), always_inline)) inline __m128i narrow_mask(__m256d mask) {
    const __m256i picked =
        _mm256_permutevar8x32_epi32(_mm256_castpd_si256(mask), _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
    return _mm256_castsi256_si128(picked);
}

__attribute__((target("avx2"), always_inline)) inline int lanes_min(__m128i v) {
    v = _mm_min_epi32(v, _mm_shuffle_epi32(v, 0x4E));
    v = _mm_min_epi32(v, _mm_shuffle_epi32(v, 0xB1));
    return _mm_cvtsi128_si32(v);
}

__attribute__((target("avx2"), always_inline)) inline int lanes_max(__m128i v) {
    v = _mm_max_epi32(v, _mm_shuffle_epi32(v, 0x4E));
    v = _mm_max_epi32(v, _mm_shuffle_epi32(v, 0xB1));
    return _mm_cvtsi128_si32(v);
}

// Four 32-bit lanes of 0..255 as four bytes at `out`.
__attribute__((target("avx2"), always_inline)) inline void store_four_bytes(uint8_t* out, __m128i lanes) {
    const __m128i words = _mm_packs_epi32(lanes, lanes);
    const int bytes = _mm_cvtsi128_si32(_mm_packus_epi16(words, words));
    std::memcpy(out, &bytes, 4);
}

}  // namespace

__attribute__((target("avx2"))) void BlueCellCounts::place_points_avx2(const FloorPoint* points, int n, double low_x_m,
                                                                      double low_y_m, int size, int16_t* cells,
                                                                      Placed* placed) {
    static_assert(sizeof(FloorPoint) == 2 * sizeof(double), "a point is its x and y");
    const __m256d corner_x = _mm256_set1_pd(low_x_m), corner_y = _mm256_set1_pd(low_y_m);
    const __m256d per_metre = _mm256_set1_pd(1.0 / kCellSize_m);
    const __m256d extent = _mm256_set1_pd(static_cast<double>(size));
    const __m256d places = _mm256_set1_pd(kPlacesPerCell);
    const __m256d zero = _mm256_setzero_pd();
    const __m128i none_low = _mm_set1_epi32(size), none_high = _mm_set1_epi32(-1);
    __m128i box_x0 = _mm_set1_epi32(placed->box_x0), box_x1 = _mm_set1_epi32(placed->box_x1);
    __m128i box_y0 = _mm_set1_epi32(placed->box_y0), box_y1 = _mm_set1_epi32(placed->box_y1);
    int k = 0;
    for (; k + 4 <= n; k += 4) {
        // Four points (x0 y0 x1 y1, x2 y2 x3 y3) into their x's and y's.
        const __m256d a = _mm256_loadu_pd(&points[k].x_m), b = _mm256_loadu_pd(&points[k + 2].x_m);
        const __m256d x = _mm256_permute4x64_pd(_mm256_unpacklo_pd(a, b), 0xD8);
        const __m256d y = _mm256_permute4x64_pd(_mm256_unpackhi_pd(a, b), 0xD8);
        // place_points()'s products, tests and truncations, a point a lane
        // (a lane outside is zeroed first, which keeps its conversions in range).
        __m256d fx = _mm256_mul_pd(_mm256_sub_pd(x, corner_x), per_metre);
        __m256d fy = _mm256_mul_pd(_mm256_sub_pd(y, corner_y), per_metre);
        const __m256d inside =
            _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(fx, zero, _CMP_GE_OQ), _mm256_cmp_pd(fx, extent, _CMP_LT_OQ)),
                          _mm256_and_pd(_mm256_cmp_pd(fy, zero, _CMP_GE_OQ), _mm256_cmp_pd(fy, extent, _CMP_LT_OQ)));
        fx = _mm256_and_pd(fx, inside);
        fy = _mm256_and_pd(fy, inside);
        const __m128i column = _mm256_cvttpd_epi32(fx), row = _mm256_cvttpd_epi32(fy);
        const __m128i in = narrow_mask(inside);
        const __m128i cell = _mm_add_epi32(_mm_mullo_epi32(row, _mm_set1_epi32(size)), column);
        const __m128i cell_or_none = _mm_blendv_epi8(_mm_set1_epi32(kNotInSquare), cell, in);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(&cells[k]), _mm_packs_epi32(cell_or_none, cell_or_none));
        store_four_bytes(&placed->at_x[k],
                         _mm256_cvttpd_epi32(_mm256_mul_pd(_mm256_sub_pd(fx, _mm256_cvtepi32_pd(column)), places)));
        store_four_bytes(&placed->at_y[k],
                         _mm256_cvttpd_epi32(_mm256_mul_pd(_mm256_sub_pd(fy, _mm256_cvtepi32_pd(row)), places)));
        box_x0 = _mm_min_epi32(box_x0, _mm_blendv_epi8(none_low, column, in));
        box_x1 = _mm_max_epi32(box_x1, _mm_blendv_epi8(none_high, column, in));
        box_y0 = _mm_min_epi32(box_y0, _mm_blendv_epi8(none_low, row, in));
        box_y1 = _mm_max_epi32(box_y1, _mm_blendv_epi8(none_high, row, in));
    }
    placed->box_x0 = lanes_min(box_x0);
    placed->box_x1 = lanes_max(box_x1);
    placed->box_y0 = lanes_min(box_y0);
    placed->box_y1 = lanes_max(box_y1);
    // The upper lanes cleared before the scalar code: GCC may leave out its
    // own vzeroupper before a tail call (the SSE code after it then runs slow).
    _mm256_zeroupper();
    place_points(points, k, n, low_x_m, low_y_m, size, cells, placed);  // the last 0-3
}
#else
void BlueCellCounts::place_points_avx2(const FloorPoint* points, int n, double low_x_m, double low_y_m, int size,
                                       int16_t* cells, Placed* placed) {
    place_points(points, 0, n, low_x_m, low_y_m, size, cells, placed);
}
#endif

// A frame's points, all in one cell, fit the count.
static_assert(kMaxBluePoints <= 0xFFFF, "a cell's count is a uint16_t");

void BlueCellCounts::count(double centre_x_m, double centre_y_m, const FloorPoint* points, int count,
                           const Wanted& wanted) {
    FW_ASSERT(count >= 0 && count <= kMaxBluePoints);
    FW_ASSERT(count == 0 || points != nullptr);
    const int square_cells = wanted.square_cells;
    FW_ASSERT(square_cells >= 1 && square_cells <= kBlueSquareCells && square_cells % 2 == 1);
    const bool places = wanted.places;
    size_ = square_cells;
    places_ = places;
    point_cells_ = places || wanted.point_cells;  // (the places' pass finds the cells too)
    low_ix_ = cell_index(centre_x_m) - square_cells / 2;
    low_iy_ = cell_index(centre_y_m) - square_cells / 2;
    point_count_ = count;
    const size_t cells_in_square = static_cast<size_t>(square_cells) * static_cast<size_t>(square_cells);
    std::memset(points_, 0, cells_in_square * sizeof points_[0]);
    // (Without places every extent reads 0: is_blue()'s rule off passes.)
    std::memset(low_x_, places ? 255 : 0, cells_in_square);
    std::memset(low_y_, places ? 255 : 0, cells_in_square);
    std::memset(high_x_, 0, cells_in_square);
    std::memset(high_y_, 0, cells_in_square);
    const double low_x_m = static_cast<double>(low_ix_) * kCellSize_m;
    const double low_y_m = static_cast<double>(low_iy_) * kCellSize_m;
    Placed placed;
    placed.box_x0 = placed.box_y0 = square_cells;
    placed.box_x1 = placed.box_y1 = -1;
    if (!places) {
        // The counts (and the points' cells) alone: place_points()'s cells,
        // each counted in as it is found.
        const bool cells_wanted = point_cells_;
        for (int k = 0; k < count; ++k) {
            double fx = 0.0, fy = 0.0;
            int column = 0, row = 0;
            if (!in_square(points[k], low_x_m, low_y_m, square_cells, &fx, &fy, &column, &row)) {
                if (cells_wanted) {
                    point_cell_[k] = kNotInSquare;
                }
                continue;
            }
            const int cell = row * square_cells + column;
            ++points_[cell];
            if (cells_wanted) {
                point_cell_[k] = static_cast<int16_t>(cell);
                placed.widen(column, row);
            }
        }
    } else {
        // A batch at a time: the points' cells and places first (with AVX2
        // four points a step), then each counted in.
        for (int first = 0; first < count; first += kBatch) {
            const int n = count - first < kBatch ? count - first : kBatch;
            int16_t* cells = &point_cell_[first];
            if (hal::cpu_has_avx2()) {
                place_points_avx2(points + first, n, low_x_m, low_y_m, square_cells, cells, &placed);
            } else {
                place_points(points + first, 0, n, low_x_m, low_y_m, square_cells, cells, &placed);
            }
            for (int k = 0; k < n; ++k) {
                const int cell = cells[k];
                if (cell == kNotInSquare) {
                    continue;
                }
                ++points_[cell];
                const uint8_t at_x = placed.at_x[k], at_y = placed.at_y[k];
                low_x_[cell] = at_x < low_x_[cell] ? at_x : low_x_[cell];
                high_x_[cell] = at_x > high_x_[cell] ? at_x : high_x_[cell];
                low_y_[cell] = at_y < low_y_[cell] ? at_y : low_y_[cell];
                high_y_[cell] = at_y > high_y_[cell] ? at_y : high_y_[cell];
            }
        }
    }
    box_x0_ = placed.box_x0;
    box_x1_ = placed.box_x1;
    box_y0_ = placed.box_y0;
    box_y1_ = placed.box_y1;
}

}  // namespace nav
}  // namespace app
