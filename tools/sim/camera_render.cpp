// The simulated camera's renderer: see camera_render.hpp.
#include "sim/camera_render.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>

#include <pthread.h>  // the helper's CPU (place_apart())
#include <sched.h>

#include "hal/cpu_features.hpp"

#if defined(__x86_64__)
#include <immintrin.h>  // AVX2's intrinsics (a compiler header), for the functions marked target("avx2")
#endif

namespace sim {
namespace {

constexpr int kRows = app::vision::kFrameHeight;  // the thesis' 120 rows (section 4.1.1)
constexpr int kCols = app::vision::kFrameWidth;   // and 160 columns
constexpr int kBandRows = 8;                      // rows culled together: 15 bands, a few shapes each
constexpr int kBands = kRows / kBandRows;
static_assert(kRows % kBandRows == 0, "the bands must tile the image");
static_assert(kBands == CameraRenderer::kBandCount, "the header's band count");
constexpr int kMaxSamplesPerAxis = 8;             // 64 samples a pixel: beyond that nothing visible changes
constexpr double kMaxTextureLevels = 20.0;        // a speckle beyond +-20 levels is no longer "slight"
constexpr double kSpeckleCell_m = 0.02;           // 2 cm flecks, a linoleum's grain
constexpr int kSpeckleSize = 64;                  // the speckle repeats every 64 cells (1.28 m)
static_assert(kSpeckleSize == 1 << 6, "floor_run_avx2() shifts by 6");
constexpr double kSpeckleScale = 1.0 / 127.0;     // table entries are -127..127
constexpr double kSpeckleShift = 1048576.0;       // 2^20 cells: see floor_speckle()
constexpr uint64_t kNoiseStream = 1;              // derive_seed streams: the sensor noise,
constexpr uint64_t kSpeckleStream = 2;            // and the floor's speckle
// The span renderer (render()): per row, the columns where a region's
// per-pixel test has a certain outcome, with margins against rounding.
// kRoundingMargin: each span's threshold is moved by this fraction of the
// magnitudes involved (coordinates, sizes, the row's extent); the per-pixel
// test and the span's algebra are chains of a few (< 20) double operations
// on those numbers, so they differ by < 20 x 2^-53 of them, 2e-15: a margin
// of 1e-9 is 5e5 times that, and costs a nanometre at a 1 m scale.
constexpr double kRoundingMargin = 1e-9;
constexpr double kSpanPadColumns = 1.0;  // and a column more at each end of every span (the margin already holds)
constexpr double kFarJc = 1e6;           // spans are clipped to +-1e6 columns before rounding to int
constexpr double kFirstJc = 1.0 - kCols / 2.0;  // column 0's jc = col + 1 - 80 (eq. 3.20's j - 80)
// A row's classes per column: a Material (0..5) for a certain outcome, or
constexpr uint8_t kExactPixel = 0xFE;  // the per-pixel test decides (near an edge)
constexpr uint8_t kUnresolved = static_cast<uint8_t>(Material::floor);  // no region seen (yet): the floor
static_assert(kMaterialCount < kExactPixel, "the row classes must not collide with materials");

// The scene's colours under nominal light. Ratios against the thesis'
// classes (tests/unit/sim/camera_render_test.cpp checks them, and that they
// still hold at the extremes of light):
// * red tape (190, 45, 50): R/G = 4.2 against eq. 4.1's 1.8, R/B = 3.8
//   against 1.7; at gain 0.6 and offset +20, the worst case for ratios,
//   (134, 47, 50): 2.85 and 2.68, still inside with margin.
// * green tape (40, 150, 70): G/R = 3.75 and G/B = 2.14 against eq. 4.2's
//   1.3; at gain 0.6, offset +20: (44, 110, 62): 2.5 and 1.77. Not blue
//   (B < 1.10 G).
// * blue base (35, 75, 190): B/R = 5.4 against eq. 5.12's 1.28, B/G = 2.53
//   against 1.10, B = 190 against B > 80; at gain 0.6 and offset -20, the
//   darkest light, B = 94 > 80; at gain 0.6, offset +20: B/R = 3.3,
//   B/G = 2.06.
// * floor (172, 170, 164): a light grey; every ratio near 1, far from every
//   class at any light in the ranges (B/R <= 1.0 < 1.28).
// * plain base (64, 60, 56): a dark grey (the thesis' "black" obstacles that
//   only the sonars see, Figure 5.28); B < R, never blue.
// * wall (212, 206, 190): an off-white paint, warm so that B < R.
constexpr SceneColour kColours[kMaterialCount] = {
    {172.0, 170.0, 164.0},  // floor
    {212.0, 206.0, 190.0},  // wall
    {190.0, 45.0, 50.0},    // red tape
    {40.0, 150.0, 70.0},    // green tape
    {35.0, 75.0, 190.0},    // blue base
    {64.0, 60.0, 56.0},     // plain base
};

void set_error(char* error, size_t capacity, const char* message) {
    if (error != nullptr && capacity > 0) {
        std::snprintf(error, capacity, "%s", message);
    }
}

// Irwin-Hall: the sum of four 16-bit uniforms (one 64-bit draw), centred
// and scaled to unit variance. Each lane's variance is 65536^2 / 12, so the
// sum's standard deviation is 65536 / sqrt(3) = 37837.23; the mean is
// 4 x 65535 / 2 = 131070. Bounded at +-sqrt(12) = 3.46.
// approx_normal() as first written, lane by lane: render_reference() keeps
// it, so that the tests hold approx_normal() below to it.
double approx_normal_reference(Rng* rng) {
    const uint64_t bits = rng->next_u64();
    const uint64_t sum = (bits & 0xFFFFu) + ((bits >> 16) & 0xFFFFu) + ((bits >> 32) & 0xFFFFu) + (bits >> 48);
    return (static_cast<double>(sum) - 131070.0) * (1.0 / 37837.23);
}

// The same value in fewer instructions: the lanes summed pairwise in 32-bit
// halves (each pair's sum < 2^17 fits), and the sum (< 2^18) converted
// exactly through a signed integer.
inline double approx_normal(Rng* rng) {
    const uint64_t bits = rng->next_u64();
    const uint64_t pairs = (bits & 0x0000FFFF0000FFFFull) + ((bits >> 16) & 0x0000FFFF0000FFFFull);
    const uint64_t sum = (pairs & 0xFFFFFFFFull) + (pairs >> 32);
    return (static_cast<double>(static_cast<int64_t>(sum)) - 131070.0) * (1.0 / 37837.23);
}

inline uint8_t to_level(double v) {
    if (v <= 0.0) {
        return 0;
    }
    if (v >= 255.0) {
        return 255;
    }
    return static_cast<uint8_t>(v + 0.5);
}

// The jc range (the column's offset, jc = col + 1 - 80) where |p + q jc| <= h;
// false when it is empty. q == 0: every column or none.
bool abs_linear_range(double p, double q, double h, double* lo_jc, double* hi_jc) {
    if (!(h >= 0.0)) {
        return false;
    }
    if (q == 0.0) {
        *lo_jc = -kFarJc;
        *hi_jc = kFarJc;
        return std::fabs(p) <= h;
    }
    const double a = (-h - p) / q;
    const double b = (h - p) / q;
    *lo_jc = std::min(a, b);
    *hi_jc = std::max(a, b);
    return true;
}

// The jc range where a point moving by (step_x, step_y) per column is within
// `reach` of a centre: t0 the column of closest approach, d the distance
// there, step_m the step's length.
// The end of the run of equal classes that starts at `col`: eight columns
// at a time while they all match.
int run_end(const uint8_t* classes, int col) {
    constexpr uint64_t kEveryByte = 0x0101010101010101ull;
    const uint8_t c = classes[col];
    const uint64_t pattern = kEveryByte * c;
    int end = col + 1;
    while (end + 8 <= kCols) {
        uint64_t word = 0;
        std::memcpy(&word, classes + end, sizeof word);
        if (word != pattern) {
            break;
        }
        end += 8;
    }
    while (end < kCols && classes[end] == c) {
        ++end;
    }
    return end;
}

bool circle_range(double t0, double d, double step_m, double reach, double* lo_jc, double* hi_jc) {
    if (!(reach >= 0.0) || d > reach) {
        return false;
    }
    const double half = std::sqrt(std::max(0.0, reach * reach - d * d)) / step_m;
    *lo_jc = t0 - half;
    *hi_jc = t0 + half;
    return true;
}

// Light, noise (drawn when sigma > 0) and clamping: level out =
// clamp(round(factor x level + offset + noise)), per channel in order.
// kReference: with approx_normal_reference().
template <bool kReference = false>
inline app::vision::Rgb finish_levels(const double* rgb, float factor_f, double offset, double sigma, Rng* noise) {
    const double factor = static_cast<double>(factor_f);
    double red = rgb[0] * factor + offset;
    double green = rgb[1] * factor + offset;
    double blue = rgb[2] * factor + offset;
    if (sigma > 0.0) {
        red += sigma * (kReference ? approx_normal_reference(noise) : approx_normal(noise));
        green += sigma * (kReference ? approx_normal_reference(noise) : approx_normal(noise));
        blue += sigma * (kReference ? approx_normal_reference(noise) : approx_normal(noise));
    }
    return app::vision::Rgb{to_level(red), to_level(green), to_level(blue)};
}

}  // namespace

SceneColour material_colour(Material material) { return kColours[static_cast<int>(material)]; }

Illumination random_illumination(Rng* rng) {
    Illumination light;
    light.gain = 0.6 + 0.7 * rng->uniform();              // 0.6 .. 1.3
    light.offset_levels = -20.0 + 40.0 * rng->uniform();  // -20 .. +20
    light.gradient = 0.3 * rng->uniform();                // up to +-15 % across the image
    light.gradient_angle_rad = kTwoPi * rng->uniform();
    light.noise_sigma_levels = 2.0 + 3.0 * rng->uniform();  // a CCD's few levels
    return light;
}

CameraRenderer::CameraRenderer() = default;
CameraRenderer::~CameraRenderer() {
    m_helper.reset();  // first: the helper may still be drawing a band from the tables below
}

void CameraRenderer::BandScratch::size_for(size_t shape_count) {
    band_shapes.assign(shape_count, 0u);
    row_shapes.assign(shape_count, 0u);
    row_near.assign(shape_count, ColumnSpan{0, 0});
    pixel_shapes.assign(shape_count, 0u);
}

bool CameraRenderer::init(const World& world, const CameraRenderConfig& config, char* error, size_t error_capacity) {
    m_helper.reset();  // its scratch is sized for the last world: start_band_helper() again
    if (config.camera.rows != kRows || config.camera.cols != kCols) {
        set_error(error, error_capacity, "camera: the renderer draws 160x120 frames only");
        return false;
    }
    if (config.samples_per_axis < 1 || config.samples_per_axis > kMaxSamplesPerAxis) {
        set_error(error, error_capacity, "camera: samples_per_axis out of range (1..8)");
        return false;
    }
    if (!(config.floor_texture_levels >= 0.0 && config.floor_texture_levels <= kMaxTextureLevels)) {
        set_error(error, error_capacity, "camera: floor_texture_levels out of range (0..20)");
        return false;
    }
    m_camera = app::vision::ThesisCamera(config.camera);
    m_samples = config.samples_per_axis;
    (void)use_avx2(true);
    m_bounds = world.bounds;
    m_texture_levels = config.floor_texture_levels;
    for (int k = 0; k < kMaterialCount; ++k) {
        m_colours[k] = kColours[k];
    }
    const int s = m_samples;
    const double inv_s = 1.0 / s;
    const double centre_col = kCols / 2.0;  // eq. 3.20's 80: j_C = 0 there

    // Sub-rows and pixel rows: eq. 3.19's distance (x forward) and eq.
    // 3.20's lateral step per column (y left per unit of j - 80), exact
    // because eq. 3.20 is linear in j.
    const size_t sub_rows = static_cast<size_t>(kRows * s);
    m_sub_forward_m.assign(sub_rows, 0.0);
    m_sub_lateral_m.assign(sub_rows, 0.0);
    for (size_t r = 0; r < sub_rows; ++r) {
        const double i = 0.5 + (static_cast<double>(r) + 0.5) * inv_s;
        const app::vision::FloorPoint p0 = m_camera.pixel_to_floor(i, centre_col);
        const app::vision::FloorPoint p1 = m_camera.pixel_to_floor(i, centre_col + 1.0);
        m_sub_forward_m[r] = p0.x_m;
        m_sub_lateral_m[r] = p1.y_m - p0.y_m;
    }
    const size_t sub_cols = static_cast<size_t>(kCols * s);
    m_sub_column.assign(sub_cols, 0.0);
    for (size_t c = 0; c < sub_cols; ++c) {
        m_sub_column[c] = 0.5 + (static_cast<double>(c) + 0.5) * inv_s - centre_col;
    }
    m_row_forward_m.assign(kRows, 0.0);
    m_row_lateral_m.assign(kRows, 0.0);
    m_row_radius_m.assign(kRows, 0.0);
    for (int row = 0; row < kRows; ++row) {
        const double i = row + 1.0;
        const app::vision::FloorPoint p0 = m_camera.pixel_to_floor(i, centre_col);
        const app::vision::FloorPoint p1 = m_camera.pixel_to_floor(i, centre_col + 1.0);
        const size_t r = static_cast<size_t>(row);
        m_row_forward_m[r] = p0.x_m;
        m_row_lateral_m[r] = p1.y_m - p0.y_m;
        // The samples' largest distance from their pixel centre: a pixel's
        // footprint is a trapezoid skewed by |j - 80|, so the extremes are
        // at the outer columns (and the spread is convex in j).
        double radius = 0.0;
        for (const int col : {0, kCols / 2 - 1, kCols - 1}) {
            const double jc = col + 1.0 - centre_col;
            const double cx = m_row_forward_m[r];
            const double cy = m_row_lateral_m[r] * jc;
            for (int a = 0; a < s; ++a) {
                const size_t sr = static_cast<size_t>(row * s + a);
                for (int b = 0; b < s; ++b) {
                    const double j = m_sub_column[static_cast<size_t>(col * s + b)];
                    const double dx = m_sub_forward_m[sr] - cx;
                    const double dy = m_sub_lateral_m[sr] * j - cy;
                    radius = std::max(radius, std::sqrt(dx * dx + dy * dy));
                }
            }
        }
        m_row_radius_m[r] = radius * (1.0 + 1e-9) + 1e-12;  // rounding: stay conservative
    }
    // Each band's floor footprint: the trapezoid of its outer sample edges.
    m_row_band_corners.assign(static_cast<size_t>(kBands) * 8u, 0.0);
    for (int band = 0; band < kBands; ++band) {
        const double i_top = band * kBandRows + 0.5;
        const double i_bottom = (band + 1) * kBandRows + 0.5;
        const double corners[4][2] = {{i_top, 0.5}, {i_top, kCols + 0.5}, {i_bottom, 0.5}, {i_bottom, kCols + 0.5}};
        for (size_t k = 0; k < 4; ++k) {
            const app::vision::FloorPoint p = m_camera.pixel_to_floor(corners[k][0], corners[k][1]);
            m_row_band_corners[static_cast<size_t>(band) * 8u + k] = p.x_m;
            m_row_band_corners[static_cast<size_t>(band) * 8u + 4u + k] = p.y_m;
        }
    }

    // Shapes, in order of precedence: obstacles (glass is invisible to the
    // camera, CONTRACTS 4, so it is left out), then the tapes, the last one
    // laid first (on top).
    m_shapes.clear();
    m_shapes.reserve(world.movers.size() + world.boxes.size() + world.circles.size() + world.tapes.size());
    auto add_rectangle = [this](Material material, double cx, double cy, double yaw, double half_u, double half_v) {
        Shape shape{};
        shape.circle = false;
        shape.material = material;
        shape.cx = cx;
        shape.cy = cy;
        shape.ux = std::cos(yaw);
        shape.uy = std::sin(yaw);
        shape.half_u = half_u;
        shape.half_v = half_v;
        const double ex = std::fabs(shape.ux) * half_u + std::fabs(shape.uy) * half_v;
        const double ey = std::fabs(shape.uy) * half_u + std::fabs(shape.ux) * half_v;
        shape.xmin = cx - ex;
        shape.xmax = cx + ex;
        shape.ymin = cy - ey;
        shape.ymax = cy + ey;
        m_shapes.push_back(shape);
    };
    auto base_material = [](const Attributes& a) {
        return a.base == BaseColour::blue ? Material::blue_base : Material::plain_base;
    };
    auto add_circle = [this](Material material, double cx, double cy, double radius) {
        Shape shape{};
        shape.circle = true;
        shape.material = material;
        shape.cx = cx;
        shape.cy = cy;
        shape.radius = radius;
        shape.xmin = cx - radius;
        shape.xmax = cx + radius;
        shape.ymin = cy - radius;
        shape.ymax = cy + radius;
        m_shapes.push_back(shape);
    };
    // Movers first: a moving obstacle lies over whatever it passes.
    m_mover_shapes.clear();
    for (const Mover& mover : world.movers) {
        if (mover.attributes.surface == Surface::glass) {
            m_mover_shapes.push_back(kNotDrawn);
            continue;
        }
        m_mover_shapes.push_back(static_cast<uint32_t>(m_shapes.size()));
        const double x = mover.path.empty() ? 0.0 : mover.path[0].x_m;
        const double y = mover.path.empty() ? 0.0 : mover.path[0].y_m;
        if (mover.shape == MoverShape::box) {
            add_rectangle(base_material(mover.attributes), x, y, mover.yaw_rad, 0.5 * mover.sx_m, 0.5 * mover.sy_m);
        } else {
            add_circle(base_material(mover.attributes), x, y, mover.radius_m);
        }
    }
    for (const Box& box : world.boxes) {
        if (box.attributes.surface == Surface::glass) {
            continue;
        }
        add_rectangle(base_material(box.attributes), box.cx_m, box.cy_m, box.yaw_rad, 0.5 * box.sx_m, 0.5 * box.sy_m);
    }
    for (const Circle& circle : world.circles) {
        if (circle.attributes.surface == Surface::glass) {
            continue;
        }
        add_circle(base_material(circle.attributes), circle.cx_m, circle.cy_m, circle.radius_m);
    }
    for (size_t t = world.tapes.size(); t-- > 0;) {
        const Tape& tape = world.tapes[t];
        const double dx = tape.x2_m - tape.x1_m;
        const double dy = tape.y2_m - tape.y1_m;
        const double length = std::sqrt(dx * dx + dy * dy);
        // Half the length, plus half the width past each end (the corner
        // is covered, as laid tape covers it).
        add_rectangle(tape.colour == TapeColour::red ? Material::red_tape : Material::green_tape,
                      0.5 * (tape.x1_m + tape.x2_m), 0.5 * (tape.y1_m + tape.y2_m), std::atan2(dy, dx),
                      0.5 * length + 0.5 * tape.width_m, 0.5 * tape.width_m);
    }
    m_frame_shapes.assign(m_shapes.size(), 0u);
    m_scratch.size_for(m_shapes.size());

    // The floor's speckle: fixed to the floor, so it moves with the view.
    Rng speckle_rng(derive_seed(config.seed, kSpeckleStream));
    m_speckle.assign(static_cast<size_t>(kSpeckleSize * kSpeckleSize), 0);
    for (int8_t& v : m_speckle) {
        v = static_cast<int8_t>(static_cast<int>(speckle_rng.below(255u)) - 127);
    }
    // Allocated whole, written as the light needs (update_light_tables()).
    m_light_factor.reset(new float[static_cast<size_t>(kRows * kCols)]);
    m_floor_levels.assign(m_speckle.size(), app::vision::Rgb{});
    m_floor_words.assign(m_speckle.size(), 0u);
    reseed(config.seed);
    set_illumination(config.light);
    return true;
}

void CameraRenderer::set_mover_position(size_t k, double x_m, double y_m) {
    if (k >= m_mover_shapes.size() || m_mover_shapes[k] == kNotDrawn) {
        return;
    }
    quiesce_helper();
    Shape& shape = m_shapes[m_mover_shapes[k]];
    const double dx = x_m - shape.cx;
    const double dy = y_m - shape.cy;
    shape.cx = x_m;
    shape.cy = y_m;
    shape.xmin += dx;
    shape.xmax += dx;
    shape.ymin += dy;
    shape.ymax += dy;
}

void CameraRenderer::reseed(uint64_t seed) {
    m_seed = seed;
    m_noise.seed(derive_seed(seed, kNoiseStream));
}

void CameraRenderer::set_illumination(const Illumination& light) {
    quiesce_helper();
    m_light = light;
    update_light_tables();
}

void CameraRenderer::update_light_tables() {
    if (m_light_factor == nullptr) {
        return;  // before init: init() fills the table
    }
    // No gradient: every pixel's factor is the gain (1 + 0 x s is 1), and
    // one row serves every row (the rows of a stride of 0): a frame's
    // table, 19 pages, is not touched at the start for nothing.
    const bool one_row = m_light.gradient == 0.0;
    m_factor_row_stride = one_row ? 0 : kCols;
    const double cos_a = std::cos(m_light.gradient_angle_rad);
    const double sin_a = std::sin(m_light.gradient_angle_rad);
    const int rows = one_row ? 1 : kRows;
    for (int row = 0; row < rows; ++row) {
        for (int col = 0; col < kCols; ++col) {
            // s: -0.5 (left column, bottom row) .. +0.5 (right column, top
            // row), measured at the pixel centres over the image's extent.
            const double u = (col + 0.5) / kCols - 0.5;
            const double w = 0.5 - (row + 0.5) / kRows;
            const double s = cos_a * u + sin_a * w;
            m_light_factor[static_cast<size_t>(row * kCols + col)] =
                static_cast<float>(m_light.gain * (1.0 + m_light.gradient * s));
        }
    }
    // Uniform light and no noise: a region's pixel is a function of its
    // material (and the floor's of its speckle cell) alone; the tables hold
    // the bytes finish_pixel() would make, by the same arithmetic.
    const float factor = m_light_factor[0];
    const float* const factors = m_light_factor.get();
    m_flat_light = !(m_light.noise_sigma_levels > 0.0) &&
                   std::all_of(factors, factors + rows * kCols, [factor](float f) { return f == factor; });
    if (!m_flat_light) {
        return;
    }
    for (int m = 0; m < kMaterialCount; ++m) {
        const double rgb[3] = {m_colours[m].r, m_colours[m].g, m_colours[m].b};
        m_material_levels[m] = finish_pixel(rgb, factor, &m_noise);  // (flat light: no draw)
    }
    const SceneColour& floor = m_colours[static_cast<int>(Material::floor)];
    for (size_t index = 0; index < m_floor_levels.size(); ++index) {
        double rgb[3] = {floor.r, floor.g, floor.b};
        if (m_texture_levels > 0.0) {
            const double v = speckle_of_cell(index);
            rgb[0] += v;
            rgb[1] += v;
            rgb[2] += v;
        }
        m_floor_levels[index] = finish_pixel(rgb, factor, &m_noise);
        std::memcpy(&m_floor_words[index], &m_floor_levels[index], sizeof(app::vision::Rgb));
    }
}

inline double CameraRenderer::signed_extent(const Shape& s, double x, double y) {
    const double dx = x - s.cx;
    const double dy = y - s.cy;
    if (s.circle) {
        return std::sqrt(dx * dx + dy * dy) - s.radius;
    }
    const double a = dx * s.ux + dy * s.uy;
    const double b = dy * s.ux - dx * s.uy;
    return std::max(std::fabs(a) - s.half_u, std::fabs(b) - s.half_v);
}

inline Material CameraRenderer::classify(double x, double y, const uint32_t* shapes, size_t count, bool walls) const {
    if (walls && (x < m_bounds.xmin_m || x > m_bounds.xmax_m || y < m_bounds.ymin_m || y > m_bounds.ymax_m)) {
        return Material::wall;
    }
    for (size_t k = 0; k < count; ++k) {
        const Shape& s = m_shapes[shapes[k]];
        if (signed_extent(s, x, y) < 0.0) {
            return s.material;
        }
    }
    return Material::floor;
}

Material CameraRenderer::material_at(double x_m, double y_m) const {
    if (x_m < m_bounds.xmin_m || x_m > m_bounds.xmax_m || y_m < m_bounds.ymin_m || y_m > m_bounds.ymax_m) {
        return Material::wall;
    }
    for (const Shape& s : m_shapes) {
        if (signed_extent(s, x_m, y_m) < 0.0) {
            return s.material;
        }
    }
    return Material::floor;
}

size_t CameraRenderer::speckle_index(double x, double y) {
    // Truncation is floor() for positive numbers: shift by 2^20 cells
    // (21 km, beyond any room; a multiple of the table's period) first. The
    // shifted cell numbers stay under 2^21, so a 32-bit truncation gives the
    // 64-bit one's, and render()'s floor runs vectorize it.
    const int32_t cx = static_cast<int32_t>(x * (1.0 / kSpeckleCell_m) + kSpeckleShift);
    const int32_t cy = static_cast<int32_t>(y * (1.0 / kSpeckleCell_m) + kSpeckleShift);
    return static_cast<size_t>((cy & (kSpeckleSize - 1)) * kSpeckleSize + (cx & (kSpeckleSize - 1)));
}

double CameraRenderer::speckle_of_cell(size_t index) const {
    return m_texture_levels * kSpeckleScale * m_speckle[index];
}

double CameraRenderer::floor_speckle(double x, double y) const { return speckle_of_cell(speckle_index(x, y)); }

SceneColour CameraRenderer::scene_colour_at(double x_m, double y_m) const {
    const Material m = material_at(x_m, y_m);
    SceneColour c = m_colours[static_cast<int>(m)];
    if (m == Material::floor) {
        const double v = floor_speckle(x_m, y_m);
        c.r += v;
        c.g += v;
        c.b += v;
    }
    return c;
}

void CameraRenderer::pixel_to_world(double i, double j, double x_m, double y_m, double heading_rad, double* wx_m,
                                    double* wy_m) const {
    const app::vision::FloorPoint p = m_camera.pixel_to_floor(i, j);
    const double c = std::cos(heading_rad);
    const double s = std::sin(heading_rad);
    *wx_m = x_m + p.x_m * c - p.y_m * s;
    *wy_m = y_m + p.x_m * s + p.y_m * c;
}

bool CameraRenderer::world_to_pixel(double wx_m, double wy_m, double x_m, double y_m, double heading_rad, double* i,
                                    double* j) const {
    const double c = std::cos(heading_rad);
    const double s = std::sin(heading_rad);
    const double dx = wx_m - x_m;
    const double dy = wy_m - y_m;
    return m_camera.floor_to_pixel(app::vision::FloorPoint{dx * c + dy * s, -dx * s + dy * c}, i, j);
}

double CameraRenderer::RowLine::magnitude_m() const {
    return std::fabs(base_x) + std::fabs(base_y) + kCols * (std::fabs(step_x) + std::fabs(step_y));
}

CameraRenderer::ColumnSpan CameraRenderer::span_of_jc(double first_jc, double last_jc) {
    // Both are whole numbers within +-(kFarJc + 1): exact as ints.
    const int lo = std::max(0, static_cast<int>(first_jc - kFirstJc));
    const int hi = std::min(kCols, static_cast<int>(last_jc - kFirstJc) + 1);
    return hi > lo ? ColumnSpan{lo, hi} : ColumnSpan{0, 0};
}

CameraRenderer::ColumnSpan CameraRenderer::inner_span(double lo_jc, double hi_jc) {
    return span_of_jc(std::ceil(std::max(-kFarJc, std::min(kFarJc, lo_jc))) + kSpanPadColumns,
                      std::floor(std::max(-kFarJc, std::min(kFarJc, hi_jc))) - kSpanPadColumns);
}

CameraRenderer::ColumnSpan CameraRenderer::outer_span(double lo_jc, double hi_jc) {
    return span_of_jc(std::floor(std::max(-kFarJc, std::min(kFarJc, lo_jc))) - kSpanPadColumns,
                      std::ceil(std::max(-kFarJc, std::min(kFarJc, hi_jc))) + kSpanPadColumns);
}

void CameraRenderer::wall_spans(const RowLine& line, double radius, ColumnSpan* room, ColumnSpan* not_wall) const {
    // The per-pixel test's w = max(xmin - cx, cx - xmax, ymin - cy, cy - ymax)
    // is <= -t where |cx - mid_x| <= half_x - t and likewise in y.
    const double mid_x = 0.5 * (m_bounds.xmin_m + m_bounds.xmax_m);
    const double mid_y = 0.5 * (m_bounds.ymin_m + m_bounds.ymax_m);
    const double half_x = 0.5 * (m_bounds.xmax_m - m_bounds.xmin_m);
    const double half_y = 0.5 * (m_bounds.ymax_m - m_bounds.ymin_m);
    const double margin = kRoundingMargin * (line.magnitude_m() + std::fabs(m_bounds.xmin_m) +
                                             std::fabs(m_bounds.xmax_m) + std::fabs(m_bounds.ymin_m) +
                                             std::fabs(m_bounds.ymax_m) + radius);
    const double px = line.base_x - mid_x;
    const double py = line.base_y - mid_y;
    double lo_x = 0.0;
    double hi_x = 0.0;
    double lo_y = 0.0;
    double hi_y = 0.0;
    *room = ColumnSpan{0, 0};
    *not_wall = ColumnSpan{0, 0};
    // Certainly in the room: w <= -(radius + margin), so the per-pixel test
    // finds no edge and no wall, and no sample leaves the room.
    if (abs_linear_range(px, line.step_x, half_x - radius - margin, &lo_x, &hi_x) &&
        abs_linear_range(py, line.step_y, half_y - radius - margin, &lo_y, &hi_y)) {
        *room = inner_span(std::max(lo_x, lo_y), std::min(hi_x, hi_y));
    }
    // Outside this span, w >= radius + margin: certainly wall.
    if (abs_linear_range(px, line.step_x, half_x + radius + margin, &lo_x, &hi_x) &&
        abs_linear_range(py, line.step_y, half_y + radius + margin, &lo_y, &hi_y)) {
        *not_wall = outer_span(std::max(lo_x, lo_y), std::min(hi_x, hi_y));
    }
}

void CameraRenderer::shape_spans(const Shape& s, const RowLine& line, double radius, ColumnSpan* inside,
                                 ColumnSpan* near) {
    const double dx0 = line.base_x - s.cx;
    const double dy0 = line.base_y - s.cy;
    const double margin = kRoundingMargin * (line.magnitude_m() + std::fabs(s.cx) + std::fabs(s.cy) + s.half_u +
                                             s.half_v + s.radius + radius);
    *inside = ColumnSpan{0, 0};
    *near = ColumnSpan{0, 0};
    double lo = 0.0;
    double hi = 0.0;
    if (s.circle) {
        // The distance from the centre along the row: closest d at column t0.
        const double step2 = line.step_x * line.step_x + line.step_y * line.step_y;
        FW_ASSERT(step2 > 0.0);
        const double step_m = std::sqrt(step2);
        const double t0 = -(dx0 * line.step_x + dy0 * line.step_y) / step2;
        const double d = std::fabs(dx0 * line.step_y - dy0 * line.step_x) / step_m;
        if (circle_range(t0, d, step_m, s.radius + radius + margin, &lo, &hi)) {
            *near = outer_span(lo, hi);
        }
        if (circle_range(t0, d, step_m, s.radius - radius - margin, &lo, &hi)) {
            *inside = inner_span(lo, hi);
        }
        return;
    }
    // The rectangle's coordinates a (along u) and b (across) are linear in jc.
    const double a0 = dx0 * s.ux + dy0 * s.uy;
    const double qa = line.step_x * s.ux + line.step_y * s.uy;
    const double b0 = dy0 * s.ux - dx0 * s.uy;
    const double qb = line.step_y * s.ux - line.step_x * s.uy;
    double lo_b = 0.0;
    double hi_b = 0.0;
    if (abs_linear_range(a0, qa, s.half_u + radius + margin, &lo, &hi) &&
        abs_linear_range(b0, qb, s.half_v + radius + margin, &lo_b, &hi_b)) {
        *near = outer_span(std::max(lo, lo_b), std::min(hi, hi_b));
    }
    if (abs_linear_range(a0, qa, s.half_u - radius - margin, &lo, &hi) &&
        abs_linear_range(b0, qb, s.half_v - radius - margin, &lo_b, &hi_b)) {
        *inside = inner_span(std::max(lo, lo_b), std::min(hi, hi_b));
    }
}

size_t CameraRenderer::cull_frame(double x_m, double y_m, double cos_h, double sin_h, double (*band_box)[4],
                                  uint32_t* frame_shapes) const {
    // The bands' world bounding boxes, and the view's.
    double view_box[4] = {1e300, 1e300, -1e300, -1e300};
    for (int band = 0; band < kBands; ++band) {
        double* box = band_box[band];
        box[0] = box[1] = 1e300;
        box[2] = box[3] = -1e300;
        const double* corners = &m_row_band_corners[static_cast<size_t>(band) * 8u];
        for (int k = 0; k < 4; ++k) {
            const double fx = corners[k];
            const double fy = corners[4 + k];
            const double wx = x_m + fx * cos_h - fy * sin_h;
            const double wy = y_m + fx * sin_h + fy * cos_h;
            box[0] = std::min(box[0], wx);
            box[1] = std::min(box[1], wy);
            box[2] = std::max(box[2], wx);
            box[3] = std::max(box[3], wy);
        }
        view_box[0] = std::min(view_box[0], box[0]);
        view_box[1] = std::min(view_box[1], box[1]);
        view_box[2] = std::max(view_box[2], box[2]);
        view_box[3] = std::max(view_box[3], box[3]);
    }
    size_t frame_count = 0;
    for (size_t k = 0; k < m_shapes.size(); ++k) {
        const Shape& sh = m_shapes[k];
        if (sh.xmax >= view_box[0] && sh.xmin <= view_box[2] && sh.ymax >= view_box[1] && sh.ymin <= view_box[3]) {
            frame_shapes[frame_count++] = static_cast<uint32_t>(k);
        }
    }
    return frame_count;
}

// Walls matter only where a band's footprint may leave the room.
bool CameraRenderer::leaves_room(const double* box) const {
    return box[0] < m_bounds.xmin_m || box[2] > m_bounds.xmax_m || box[1] < m_bounds.ymin_m || box[3] > m_bounds.ymax_m;
}

size_t CameraRenderer::cull_band(const double* box, const uint32_t* frame_shapes, size_t frame_count,
                                 uint32_t* shapes) const {
    size_t count = 0;
    for (size_t k = 0; k < frame_count; ++k) {
        const Shape& sh = m_shapes[frame_shapes[k]];
        if (sh.xmax >= box[0] && sh.xmin <= box[2] && sh.ymax >= box[1] && sh.ymin <= box[3]) {
            shapes[count++] = frame_shapes[k];
        }
    }
    return count;
}

Material CameraRenderer::centre_material(double cx, double cy, double radius, const uint32_t* shapes, size_t count,
                                         bool walls, bool* edge) const {
    Material material = Material::floor;
    *edge = false;
    if (walls) {
        const double w = std::max(std::max(m_bounds.xmin_m - cx, cx - m_bounds.xmax_m),
                                  std::max(m_bounds.ymin_m - cy, cy - m_bounds.ymax_m));
        if (std::fabs(w) < radius) {
            *edge = true;
            return material;
        }
        if (w > 0.0) {
            return Material::wall;
        }
    }
    for (size_t k = 0; k < count; ++k) {
        const Shape& sh = m_shapes[shapes[k]];
        const double e = signed_extent(sh, cx, cy);
        if (e <= -radius) {
            return sh.material;  // wholly inside: what lies below is hidden
        }
        if (e < radius) {
            *edge = true;
            return material;
        }
    }
    return material;
}

inline void CameraRenderer::centre_colour(Material material, double cx, double cy, double* rgb) const {
    const SceneColour& c = m_colours[static_cast<int>(material)];
    rgb[0] = c.r;
    rgb[1] = c.g;
    rgb[2] = c.b;
    if (material == Material::floor && m_texture_levels > 0.0) {
        const double v = floor_speckle(cx, cy);
        rgb[0] += v;
        rgb[1] += v;
        rgb[2] += v;
    }
}

// (s is m_samples, the caller's copy: a member read here would be read again
// after each count the caller stores, which might alias it.)
inline CameraRenderer::SampleRow CameraRenderer::sample_row(const PixelContext& pixel, int row, int col, int a,
                                                            int s) const {
    const size_t sr = static_cast<size_t>(row * s + a);
    return SampleRow{pixel.x_m + m_sub_forward_m[sr] * pixel.cos_h, pixel.y_m + m_sub_forward_m[sr] * pixel.sin_h,
                     -m_sub_lateral_m[sr] * pixel.sin_h, m_sub_lateral_m[sr] * pixel.cos_h,
                     &m_sub_column[static_cast<size_t>(col * s)]};
}

inline int CameraRenderer::samples_inside_of_row(const Shape& shape, const SampleRow& samples, int first, int s) {
    int inside = 0;
    for (int b = first; b < s; ++b) {
        const double px = samples.base_x + samples.columns[b] * samples.step_x;
        const double py = samples.base_y + samples.columns[b] * samples.step_y;
        inside += signed_extent(shape, px, py) < 0.0 ? 1 : 0;
    }
    return inside;
}

void CameraRenderer::count_samples(const PixelContext& pixel, int row, int col, int* counts) const {
#if defined(__x86_64__)
    if (m_avx2) {
        count_samples_avx2(pixel, row, col, counts);
        return;
    }
#endif
    count_samples_scalar(pixel, row, col, counts);
}

void CameraRenderer::count_samples_scalar(const PixelContext& pixel, int row, int col, int* counts) const {
    const int s = m_samples;
    for (int a = 0; a < s; ++a) {
        const SampleRow samples = sample_row(pixel, row, col, a, s);
        for (int b = 0; b < s; ++b) {
            const double px = samples.base_x + samples.columns[b] * samples.step_x;
            const double py = samples.base_y + samples.columns[b] * samples.step_y;
            ++counts[static_cast<int>(classify(px, py, pixel.shapes, pixel.count, pixel.walls))];
        }
    }
}

#if defined(__x86_64__)
namespace {

// signed_extent() of four samples (px, py), one a lane: the same operations
// in the same order (IEEE arithmetic, no fused multiply-add: each lane is
// the scalar result to the bit; maxpd may differ from std::max only in the
// sign of a zero, which `< 0` ignores). shape: cx, cy, ux, uy, half_u,
// half_v, radius, each in all four lanes.
template <bool kCircle>
__attribute__((target("avx2"), always_inline)) inline __m256d extent_of_four(__m256d px, __m256d py,
                                                                           const __m256d* shape) {
    const __m256d dx = _mm256_sub_pd(px, shape[0]);
    const __m256d dy = _mm256_sub_pd(py, shape[1]);
    if (kCircle) {
        return _mm256_sub_pd(_mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy))), shape[6]);
    }
    const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFFll));
    const __m256d a = _mm256_add_pd(_mm256_mul_pd(dx, shape[2]), _mm256_mul_pd(dy, shape[3]));
    const __m256d b = _mm256_sub_pd(_mm256_mul_pd(dy, shape[2]), _mm256_mul_pd(dx, shape[3]));
    return _mm256_max_pd(_mm256_sub_pd(_mm256_and_pd(a, magnitude), shape[4]),
                         _mm256_sub_pd(_mm256_and_pd(b, magnitude), shape[5]));
}

constexpr int kBitsSet[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};  // of a 4-bit mask

// extent_of_four()'s shape: its parameters, each in all four lanes.
// (Templates: the renderer's Shape and SampleRow are its own.)
template <class Shape>
__attribute__((target("avx2"), always_inline)) inline void shape_lanes(const Shape& shape, __m256d* lanes) {
    lanes[0] = _mm256_set1_pd(shape.cx);
    lanes[1] = _mm256_set1_pd(shape.cy);
    lanes[2] = _mm256_set1_pd(shape.ux);
    lanes[3] = _mm256_set1_pd(shape.uy);
    lanes[4] = _mm256_set1_pd(shape.half_u);
    lanes[5] = _mm256_set1_pd(shape.half_v);
    lanes[6] = _mm256_set1_pd(shape.radius);
}

// Samples b..b+3 of a row of samples, one a lane: base + columns[b] * step,
// as the scalar code computes each.
template <class SampleRow>
__attribute__((target("avx2"), always_inline)) inline void samples_of_four(const SampleRow& samples, int b,
                                                                          __m256d* px, __m256d* py) {
    const __m256d column = _mm256_loadu_pd(samples.columns + b);
    *px = _mm256_add_pd(_mm256_set1_pd(samples.base_x), _mm256_mul_pd(column, _mm256_set1_pd(samples.step_x)));
    *py = _mm256_add_pd(_mm256_set1_pd(samples.base_y), _mm256_mul_pd(column, _mm256_set1_pd(samples.step_y)));
}

}  // namespace

template <bool kCircle>
__attribute__((target("avx2"))) int CameraRenderer::samples_inside_avx2(const Shape& shape, const PixelContext& pixel,
                                                                        int row, int col) const {
    const int s = m_samples;
    __m256d lanes[7];
    shape_lanes(shape, lanes);
    int inside = 0;
    for (int a = 0; a < s; ++a) {
        const SampleRow samples = sample_row(pixel, row, col, a, s);
        int b = 0;
        for (; b + 4 <= s; b += 4) {
            __m256d px, py;
            samples_of_four(samples, b, &px, &py);
            const __m256d below = _mm256_cmp_pd(extent_of_four<kCircle>(px, py, lanes), _mm256_setzero_pd(), _CMP_LT_OQ);
            inside += kBitsSet[_mm256_movemask_pd(below)];
        }
        inside += samples_inside_of_row(shape, samples, b, s);  // the lanes' tail
    }
    return inside;
}

// classify() of four samples at once: the walls' test, then the shapes' in
// their order, each lane taking the first that holds it (the same tests,
// bit for bit: extent_of_four()), the rest the floor. Where the walls or
// more than one shape are near (the walled lab's edge pixels mostly), the
// one-shape lanes above do not serve.
__attribute__((target("avx2"))) void CameraRenderer::count_samples_avx2(const PixelContext& pixel, int row, int col,
                                                                       int* counts) const {
    const int s = m_samples;
    const __m256d xmin = _mm256_set1_pd(m_bounds.xmin_m), xmax = _mm256_set1_pd(m_bounds.xmax_m);
    const __m256d ymin = _mm256_set1_pd(m_bounds.ymin_m), ymax = _mm256_set1_pd(m_bounds.ymax_m);
    for (int a = 0; a < s; ++a) {
        const SampleRow samples = sample_row(pixel, row, col, a, s);
        int b = 0;
        for (; b + 4 <= s; b += 4) {
            __m256d px, py;
            samples_of_four(samples, b, &px, &py);
            int open = 0xF;  // the lanes no wall or shape has taken yet
            if (pixel.walls) {
                const __m256d beyond = _mm256_or_pd(
                    _mm256_or_pd(_mm256_cmp_pd(px, xmin, _CMP_LT_OQ), _mm256_cmp_pd(px, xmax, _CMP_GT_OQ)),
                    _mm256_or_pd(_mm256_cmp_pd(py, ymin, _CMP_LT_OQ), _mm256_cmp_pd(py, ymax, _CMP_GT_OQ)));
                const int wall = _mm256_movemask_pd(beyond);
                counts[static_cast<int>(Material::wall)] += kBitsSet[wall];
                open &= ~wall;
            }
            for (size_t k = 0; k < pixel.count && open != 0; ++k) {
                const Shape& shape = m_shapes[pixel.shapes[k]];
                __m256d lanes[7];
                shape_lanes(shape, lanes);
                const __m256d extent =
                    shape.circle ? extent_of_four<true>(px, py, lanes) : extent_of_four<false>(px, py, lanes);
                const int inside = _mm256_movemask_pd(_mm256_cmp_pd(extent, _mm256_setzero_pd(), _CMP_LT_OQ)) & open;
                counts[static_cast<int>(shape.material)] += kBitsSet[inside];
                open &= ~inside;
            }
            counts[static_cast<int>(Material::floor)] += kBitsSet[open];
        }
        for (; b < s; ++b) {  // the lanes' tail
            const double px = samples.base_x + samples.columns[b] * samples.step_x;
            const double py = samples.base_y + samples.columns[b] * samples.step_y;
            ++counts[static_cast<int>(classify(px, py, pixel.shapes, pixel.count, pixel.walls))];
        }
    }
}
#else
void CameraRenderer::count_samples_avx2(const PixelContext& pixel, int row, int col, int* counts) const {
    count_samples_scalar(pixel, row, col, counts);
}
#endif

void CameraRenderer::count_samples_one_shape(const PixelContext& pixel, int row, int col, int* counts) const {
    // classify() with one shape and no walls: a sample is the shape's or the
    // floor. Counted without a branch per sample (half of them fall either
    // way, which no branch predictor guesses); the same decisions. With AVX2
    // (use_avx2()), a row of four samples at a time.
    FW_ASSERT(pixel.count == 1 && !pixel.walls);
    const Shape& shape = m_shapes[pixel.shapes[0]];
    const int s = m_samples;
#if defined(__x86_64__)
    if (m_avx2) {
        const int inside = shape.circle ? samples_inside_avx2<true>(shape, pixel, row, col)
                                        : samples_inside_avx2<false>(shape, pixel, row, col);
        counts[static_cast<int>(shape.material)] += inside;
        counts[static_cast<int>(Material::floor)] += s * s - inside;
        return;
    }
#endif
    int inside = 0;
    for (int a = 0; a < s; ++a) {
        inside += samples_inside_of_row(shape, sample_row(pixel, row, col, a, s), 0, s);
    }
    counts[static_cast<int>(shape.material)] += inside;
    counts[static_cast<int>(Material::floor)] += s * s - inside;
}

void CameraRenderer::mix_samples(const int* counts, double cx, double cy, double* rgb) const {
    const int s = m_samples;
    const double inv_samples = 1.0 / (s * s);
    double red = 0.0;
    double green = 0.0;
    double blue = 0.0;
    for (int m = 0; m < kMaterialCount; ++m) {
        if (counts[m] > 0) {
            const double weight = counts[m] * inv_samples;
            red += weight * m_colours[m].r;
            green += weight * m_colours[m].g;
            blue += weight * m_colours[m].b;
        }
    }
    const int floor_samples = counts[static_cast<int>(Material::floor)];
    if (floor_samples > 0 && m_texture_levels > 0.0) {
        const double v = floor_speckle(cx, cy) * floor_samples * inv_samples;
        red += v;
        green += v;
        blue += v;
    }
    rgb[0] = red;
    rgb[1] = green;
    rgb[2] = blue;
}

void CameraRenderer::edge_colour(const PixelContext& pixel, int row, int col, double cx, double cy,
                                 double* rgb) const {
    int counts[kMaterialCount] = {};
    count_samples_scalar(pixel, row, col, counts);
    mix_samples(counts, cx, cy, rgb);
}

inline app::vision::Rgb CameraRenderer::finish_pixel(const double* rgb, float factor_f, Rng* noise) const {
    return finish_levels(rgb, factor_f, m_light.offset_levels, m_light.noise_sigma_levels, noise);
}

void CameraRenderer::render_reference(double x_m, double y_m, double heading_rad, const app::vision::RgbView& out) {
    FW_ASSERT(out.width == kCols && out.height == kRows);
    const double cos_h = std::cos(heading_rad);
    const double sin_h = std::sin(heading_rad);
    double band_box[kBands][4];
    const size_t frame_count = cull_frame(x_m, y_m, cos_h, sin_h, band_box, m_frame_shapes.data());

    uint32_t edge_pixels = 0;
    for (int band = 0; band < kBands; ++band) {
        const double* box = band_box[band];
        const size_t count = cull_band(box, m_frame_shapes.data(), frame_count, m_scratch.band_shapes.data());
        const bool walls = leaves_room(box);
        const PixelContext pixel{x_m, y_m, cos_h, sin_h, m_scratch.band_shapes.data(), count, walls};
        for (int row = band * kBandRows; row < (band + 1) * kBandRows; ++row) {
            const size_t r = static_cast<size_t>(row);
            const double radius = m_row_radius_m[r];
            // Pixel centres: world = pose + forward x heading + (j - 80) x lateral step.
            const double base_x = x_m + m_row_forward_m[r] * cos_h;
            const double base_y = y_m + m_row_forward_m[r] * sin_h;
            const double step_x = -m_row_lateral_m[r] * sin_h;
            const double step_y = m_row_lateral_m[r] * cos_h;
            app::vision::Rgb* dst = out.row_pointer(row);
            const float* factor_row = &m_light_factor[static_cast<size_t>(row * m_factor_row_stride)];
            for (int col = 0; col < kCols; ++col) {
                const double jc = col + 1.0 - kCols / 2.0;
                const double cx = base_x + jc * step_x;
                const double cy = base_y + jc * step_y;
                bool edge = false;
                const Material material = centre_material(cx, cy, radius, pixel.shapes, count, walls, &edge);
                double rgb[3];
                if (!edge) {
                    centre_colour(material, cx, cy, rgb);
                } else {
                    ++edge_pixels;
                    edge_colour(pixel, row, col, cx, cy, rgb);
                }
                dst[col] = finish_levels<true>(rgb, factor_row[col], m_light.offset_levels, m_light.noise_sigma_levels,
                                               &m_noise);
            }
        }
    }
    m_edge_pixels = edge_pixels;
}

void CameraRenderer::classify_row(const RowLine& line, double radius, bool walls, size_t band_count,
                                  BandScratch* scratch, uint8_t* classes, RowShapes* row) const {
    // A column no region claims shows the floor: kUnresolved is the floor's
    // class, and no region resolves a column to the floor.
    row->walls = walls;
    row->room = ColumnSpan{0, kCols};
    if (!walls) {
        std::memset(classes, kUnresolved, kCols);
    } else {
        // Wall outside not_wall, the per-pixel test between it and the room
        // span, which lies within it (a nearer threshold, narrowed).
        ColumnSpan not_wall{};
        wall_spans(line, radius, &row->room, &not_wall);
        ColumnSpan& room = row->room;
        if (room.hi <= room.lo) {
            room = ColumnSpan{not_wall.lo, not_wall.lo};
        }
        FW_ASSERT(not_wall.lo <= room.lo && room.hi <= not_wall.hi);
        const auto fill = [classes](int lo, int hi, uint8_t value) {
            std::memset(classes + lo, value, static_cast<size_t>(hi - lo));
        };
        fill(0, not_wall.lo, static_cast<uint8_t>(Material::wall));
        fill(not_wall.lo, room.lo, kExactPixel);
        fill(room.lo, room.hi, kUnresolved);
        fill(room.hi, not_wall.hi, kExactPixel);
        fill(not_wall.hi, kCols, static_cast<uint8_t>(Material::wall));
    }
    size_t count = 0;
    for (size_t k = 0; k < band_count; ++k) {
        const uint32_t index = scratch->band_shapes[k];
        const Shape& sh = m_shapes[index];
        ColumnSpan inside{};
        ColumnSpan near{};
        shape_spans(sh, line, radius, &inside, &near);
        if (near.hi <= near.lo) {
            continue;  // every centre of the row far outside it: no pixel's test or sample can meet it
        }
        scratch->row_shapes[count] = index;
        scratch->row_near[count] = near;
        ++count;
        for (int col = near.lo; col < near.hi; ++col) {
            if (classes[col] == kUnresolved) {
                classes[col] = inside.contains(col) ? static_cast<uint8_t>(sh.material) : kExactPixel;
            }
        }
    }
    row->count = count;
}

void CameraRenderer::column_context(const RowShapes& row, int col, BandScratch* scratch, PixelContext* pixel) {
    // Outside a shape's near span the pixel and its samples lie wholly
    // outside the shape; inside the room span, wholly in the room: the
    // per-pixel test and the samples need neither, and their order is kept.
    size_t count = 0;
    for (size_t k = 0; k < row.count; ++k) {
        if (scratch->row_near[k].contains(col)) {
            scratch->pixel_shapes[count++] = scratch->row_shapes[k];
        }
    }
    pixel->shapes = scratch->pixel_shapes.data();
    pixel->count = count;
    pixel->walls = row.walls && !row.room.contains(col);
}

// A floor run's speckle cells: arithmetic alone, which the compiler turns
// into vector instructions, two lanes with SSE2 and four with AVX2 (the
// same operations on each lane, no fused multiply-add: the same cells).
inline __attribute__((always_inline)) void CameraRenderer::floor_cells_body(const RowLine& line, double jc, int n,
                                                                            uint16_t* cells) {
    for (int k = 0; k < n; ++k) {
        const double j = jc + k;
        cells[k] = static_cast<uint16_t>(speckle_index(line.base_x + j * line.step_x, line.base_y + j * line.step_y));
    }
}

void CameraRenderer::floor_cells(const RowLine& line, double jc, int n, uint16_t* cells) {
    floor_cells_body(line, jc, n, cells);
}

#if defined(__x86_64__)
__attribute__((target("avx2")))
#endif
void CameraRenderer::floor_cells_avx2(const RowLine& line, double jc, int n, uint16_t* cells) {
    floor_cells_body(line, jc, n, cells);
}

#if defined(__x86_64__)
namespace {

// speckle_index()'s cell numbers of four pixels j (one a lane) of a row,
// before the table's wrap: the same operations in the same order (no fused
// multiply-add; the truncation is cvttpd2dq's, as the 32-bit cast's).
__attribute__((target("avx2"), always_inline)) inline void cells_of_four(__m256d j, const __m256d* line,
                                                                        __m128i* cx, __m128i* cy) {
    const __m256d per_cell = _mm256_set1_pd(1.0 / kSpeckleCell_m);
    const __m256d shift = _mm256_set1_pd(kSpeckleShift);
    const __m256d x = _mm256_add_pd(line[0], _mm256_mul_pd(j, line[2]));
    const __m256d y = _mm256_add_pd(line[1], _mm256_mul_pd(j, line[3]));
    *cx = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(x, per_cell), shift));
    *cy = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(y, per_cell), shift));
}

}  // namespace

__attribute__((target("avx2"))) int CameraRenderer::floor_run_avx2(const RowLine& line, double jc, int n,
                                                                   const uint32_t* words, app::vision::Rgb* dst) {
    const __m256d lanes[4] = {_mm256_set1_pd(line.base_x), _mm256_set1_pd(line.base_y), _mm256_set1_pd(line.step_x),
                              _mm256_set1_pd(line.step_y)};
    const __m256i wrap = _mm256_set1_epi32(kSpeckleSize - 1);
    // Each 128-bit half: its four words' first three bytes, then four zeros.
    const __m256i rgb_bytes = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,  //
                                               0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    // The pixels' jc, whole numbers: adding 4 and 8 is exact.
    __m256d j = _mm256_add_pd(_mm256_set1_pd(jc), _mm256_setr_pd(0.0, 1.0, 2.0, 3.0));
    uint8_t* const bytes = reinterpret_cast<uint8_t*>(dst);
    int k = 0;
    // Eight pixels a step; each half's store writes four bytes past its
    // twelve, on pixels the next store (or the caller) writes after it: so
    // two pixels of the run are always left.
    for (; k + 10 <= n; k += 8) {
        __m128i cx_low, cy_low, cx_high, cy_high;
        cells_of_four(j, lanes, &cx_low, &cy_low);
        cells_of_four(_mm256_add_pd(j, _mm256_set1_pd(4.0)), lanes, &cx_high, &cy_high);
        const __m256i cx = _mm256_and_si256(_mm256_set_m128i(cx_high, cx_low), wrap);
        const __m256i cy = _mm256_and_si256(_mm256_set_m128i(cy_high, cy_low), wrap);
        const __m256i cells = _mm256_add_epi32(_mm256_slli_epi32(cy, 6), cx);  // cy * kSpeckleSize + cx
        const __m256i pixels =
            _mm256_shuffle_epi8(_mm256_i32gather_epi32(reinterpret_cast<const int*>(words), cells, 4), rgb_bytes);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(bytes + 3 * k), _mm256_castsi256_si128(pixels));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(bytes + 3 * k + 12), _mm256_extracti128_si256(pixels, 1));
        j = _mm256_add_pd(j, _mm256_set1_pd(8.0));
    }
    return k;
}
#else
int CameraRenderer::floor_run_avx2(const RowLine&, double, int, const uint32_t*, app::vision::Rgb*) { return 0; }
#endif

bool CameraRenderer::use_avx2(bool on) {
    quiesce_helper();
    m_avx2 = on && hal::cpu_has_avx2();
    return m_avx2;
}

uint32_t CameraRenderer::render_band(const FrameJob* job, int band, BandScratch* scratch, Rng* noise_stream) const {
    const double x_m = job->x_m;
    const double y_m = job->y_m;
    const double cos_h = job->cos_h;
    const double sin_h = job->sin_h;
    const app::vision::RgbView& out = job->out;
    uint32_t edge_pixels = 0;
    const double* box = job->band_box[band];
    const size_t count = cull_band(box, job->frame_shapes, job->frame_count, scratch->band_shapes.data());
    const bool walls = leaves_room(box);
    for (int row = band * kBandRows; row < (band + 1) * kBandRows; ++row) {
        const size_t r = static_cast<size_t>(row);
        const double radius = m_row_radius_m[r];
        // The same expressions as render_reference(): the same centres to the last bit.
        const RowLine line{x_m + m_row_forward_m[r] * cos_h, y_m + m_row_forward_m[r] * sin_h,
                           -m_row_lateral_m[r] * sin_h, m_row_lateral_m[r] * cos_h};
        uint8_t classes[kCols];
        RowShapes row_shapes{};
        classify_row(line, radius, walls, count, scratch, classes, &row_shapes);
        app::vision::Rgb* dst = out.row_pointer(row);
        const float* factor_row = &m_light_factor[static_cast<size_t>(row * m_factor_row_stride)];
        int col = 0;
        while (col < kCols) {
            const uint8_t c = classes[col];
            if (c != kExactPixel) {
                // A run of one region. jc counts in whole numbers: exactly
                // the reference's col + 1 - 80.
                const int end = run_end(classes, col);
                double jc = col + kFirstJc;
                if (!m_flat_light) {
                    // Locals, not members: the byte stores could alias them.
                    const Material material = static_cast<Material>(c);
                    const double offset = m_light.offset_levels;
                    const double sigma = m_light.noise_sigma_levels;
                    Rng noise = *noise_stream;
                    for (; col < end; ++col, jc += 1.0) {
                        double rgb[3];
                        centre_colour(material, line.base_x + jc * line.step_x, line.base_y + jc * line.step_y,
                                      rgb);
                        dst[col] = finish_levels(rgb, factor_row[col], offset, sigma, &noise);
                    }
                    *noise_stream = noise;
                } else if (c == static_cast<uint8_t>(Material::floor)) {
                    // Uniform light without noise: the level tables hold the bytes.
                    // The run's speckle cells first, in a loop of arithmetic
                    // alone that the compiler turns into two-lane vector
                    // instructions, then the table's bytes, stored a word a
                    // pixel: the lab's mission rendered in 190 M
                    // instructions instead of 218 M.
                    // With AVX2, the run's first pixels eight at a time in
                    // one loop (floor_run_avx2(): the cells, a gather of
                    // their words, the stores), the last 2-9 as below: the
                    // lab's mission 320.0 M -> 306.4 M instructions, but
                    // only about 1 % in time (the gather is slow).
                    uint16_t cells[kCols];
                    const uint32_t* const words = m_floor_words.data();
                    int n = end - col;
                    if (m_avx2) {
                        const int done = floor_run_avx2(line, jc, n, words, dst + col);
                        col += done;
                        jc += done;  // whole numbers: exact
                        n -= done;
                        floor_cells_avx2(line, jc, n, cells);
                    } else {
                        floor_cells(line, jc, n, cells);
                    }
                    // Four bytes a pixel, left to right: each store's
                    // fourth byte falls on the next pixel, which is written
                    // after it; the run's last pixel takes its three alone.
                    // (Unrolled: the loop's own count and test were a
                    // third of its instructions.)
                    uint8_t* const bytes = reinterpret_cast<uint8_t*>(dst + col);
#pragma GCC unroll 4
                    for (int k = 0; k + 1 < n; ++k) {
                        std::memcpy(bytes + 3 * k, &words[cells[k]], sizeof(uint32_t));
                    }
                    dst[end - 1] = m_floor_levels[cells[n - 1]];
                    col = end;
                } else {
                    const app::vision::Rgb level = m_material_levels[c];
                    for (; col < end; ++col) {
                        dst[col] = level;
                    }
                }
                continue;
            }
            const double jc = col + 1.0 - kCols / 2.0;
            const double cx = line.base_x + jc * line.step_x;
            const double cy = line.base_y + jc * line.step_y;
            // Near an edge: the per-pixel test, then the samples if it is one.
            bool edge = false;
            PixelContext pixel{x_m, y_m, cos_h, sin_h, nullptr, 0, false};
            column_context(row_shapes, col, scratch, &pixel);
            const Material material =
                centre_material(cx, cy, radius, pixel.shapes, pixel.count, pixel.walls, &edge);
            double rgb[3];
            if (!edge) {
                centre_colour(material, cx, cy, rgb);
            } else {
                ++edge_pixels;
                int counts[kMaterialCount] = {};
                if (pixel.count == 1 && !pixel.walls) {
                    count_samples_one_shape(pixel, row, col, counts);
                } else {
                    count_samples(pixel, row, col, counts);
                }
                mix_samples(counts, cx, cy, rgb);
            }
            dst[col] = finish_pixel(rgb, factor_row[col], noise_stream);
            ++col;
        }
    }
    return edge_pixels;
}

// The band helper: a second thread that draws bands of the frame render()
// is drawing, from the bottom band up while the caller goes from the top
// down, so that they meet in between.
// - The caller never waits long for the helper. The helper draws a band
//   into its own frame buffer and then marks it ready; the caller copies a
//   ready band into the frame, and a band the helper has claimed but not
//   finished it waits for about a band's time (kPausesForAHelperBand), then
//   takes back and draws itself (the helper's copy is then thrown away). So
//   a helper that is asleep, slow or off the CPU (another program's load)
//   costs the caller little more than the share it did not draw.
// - A band is a pure function of the frame's job (the pose, the bands'
//   boxes, the frame's shapes and the renderer's tables): the frame is the
//   same bytes whichever thread draws which band. Only frames without
//   noise are shared (with noise, each pixel's draw follows the one before).
// - The jobs live in kSlots slots, one per frame in turn, so the caller
//   fills the next frame's slot while the helper may still be drawing a
//   band (thrown away) of an older one. The caller waits only where the
//   helper is still inside the slot it wants to fill, kSlots frames later
//   (`m_writing` and `m_inside`: each thread stores its own, then loads the
//   other's, sequentially consistent, so at least one of them sees the
//   other), and before it moves a mover (the shapes are shared), until the
//   helper leaves the band it draws.
// - Between frames the helper polls (a load and a pause), because at the
//   simulator's 1000x a frame follows within about 0.1 ms and a sleeping
//   thread's wake-up takes 10-50 us on a virtual machine; and every
//   kPausesPerYield looks it yields the CPU. The yield matters on a busy
//   machine, where the helper can share the caller's CPU: with both CPUs
//   loaded by other programs, the lab's mission ran at 0.65x the one
//   thread's speed when the helper polled by pauses alone, 0.97x with a
//   yield every 1024. More yields cost on a quiet machine (polling by
//   yields alone: 1.04x against 1.10-1.14x).
//   After kSpinsBeforeSleep idle looks it sleeps on a condition variable,
//   which the caller signals when it opens a frame.
class CameraRenderer::BandHelper {
public:
    explicit BandHelper(const CameraRenderer& renderer) : m_renderer(renderer) {
        m_scratch.size_for(renderer.m_shapes.size());
        for (Slot& slot : m_slots) {
            slot.frame_shapes.assign(renderer.m_shapes.size(), 0u);
        }
        // Not written here: the helper's first bands write it (on its own
        // thread: the pages' first touches, some 8 us each on this virtual
        // machine, are not the caller's).
        m_pixels.reset(new app::vision::Rgb[static_cast<size_t>(kRows * kCols)]);
        const int caller_cpu = sched_getcpu();
        m_thread = std::thread([this] { run(); });
        m_native_thread = m_thread.native_handle();
        m_kept_off_cpu = place_apart(caller_cpu);
    }
    ~BandHelper() {
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            m_stop.store(true, std::memory_order_seq_cst);
        }
        m_wake.notify_one();
        m_thread.join();
    }
    BandHelper(const BandHelper&) = delete;
    BandHelper& operator=(const BandHelper&) = delete;

    // The caller's side, in two halves: open() hands the frame at (x, y,
    // heading) to the helper, which starts on it from the bottom band at
    // once; finish() draws what is left into `out` (the helper's bands are
    // copied there) and returns the frame's edge pixels. Between the two
    // the caller may do other work: the helper's head start.
    // A frame opened and not finished is left (abandon()) when the next is
    // opened or the renderer's shapes, light or instructions change.
    uint64_t open(double x_m, double y_m, double cos_h, double sin_h, const app::vision::RgbView& out) {
        abandon();
        const uint64_t serial = ++m_serial;
        Slot& slot = m_slots[serial % kSlots];
        m_writing.store(serial, std::memory_order_seq_cst);
        for (int spins = 0;; ++spins) {
            const uint64_t inside = m_inside.load(std::memory_order_seq_cst);
            if (inside == kOutside || inside % kSlots != serial % kSlots) {
                break;
            }
            pause_or_yield(spins);  // the helper is still in this slot's last frame (kSlots frames ago)
        }
        FrameJob& job = slot.job;
        m_renderer.fill_frame_job(x_m, y_m, cos_h, sin_h, out, slot.frame_shapes.data(), &job);
        for (std::atomic<uint8_t>& band : slot.band) {
            band.store(kFree, std::memory_order_relaxed);
        }
        m_open.store(serial, std::memory_order_seq_cst);  // (seq_cst: the sleeper check below)
        if (m_sleeping.load(std::memory_order_seq_cst)) {
            const std::lock_guard<std::mutex> lock(m_mutex);
            m_wake.notify_one();
        }
        m_opened = serial;
        m_opened_out = out;
        return serial;
    }
    // The frame open() opened last, if it is still open (0: none).
    uint64_t opened() const { return m_opened; }
    // The open frame's pixels go to `out` instead (nothing has been written
    // to the old one: the helper draws into its own buffer, and the caller
    // only in finish()).
    void redirect(const app::vision::RgbView& out) {
        FW_ASSERT(m_opened != 0);
        m_opened_out = out;
    }
    uint32_t finish(BandScratch* scratch, Rng* noise) {
        FW_ASSERT(m_opened != 0);
        Slot& slot = m_slots[m_opened % kSlots];
        m_opened = 0;
        // (A copy: the helper may be reading the slot's job as well.)
        FrameJob job = slot.job;
        job.out = m_opened_out;
        // The tests' slowed helper (delay_bands()): wait for its claim of the
        // bottom band, so that a band is taken back whatever the scheduler does.
        for (int spins = 0; m_band_delay_us > 0 && slot.band[kBands - 1].load(std::memory_order_acquire) == kFree;
             ++spins) {
            pause_or_yield(spins);
        }
        // From the top band down, claiming each free one; where the helper
        // holds one, the rest below are its own (it claims from the bottom up).
        uint32_t edge_pixels = 0;
        int band = 0;
        for (; band < kBands && !m_leave_bands && claim(&slot.band[band], kCaller); ++band) {  // (back door: none)
            edge_pixels += m_renderer.render_band(&job, band, scratch, noise);
        }
        // The helper's bands: each drawn again here if it is not finished
        // in time, then the finished ones copied, a run of them at a time.
        bool finished[kBands] = {};
        const int first_of_helper = band;
        for (; band < kBands; ++band) {
            edge_pixels += finish_helper_band(slot, job, band, scratch, noise, &finished[band]);
        }
        copy_finished_bands(job.out, first_of_helper, finished);
        return edge_pixels;
    }
    uint32_t render_frame(double x_m, double y_m, double cos_h, double sin_h, const app::vision::RgbView& out,
                          BandScratch* scratch, Rng* noise) {
        (void)open(x_m, y_m, cos_h, sin_h, out);
        return finish(scratch, noise);
    }
    // The open frame's free bands claimed for nobody: the helper stops at
    // its next claim, and nothing of the frame reaches its `out` (the
    // helper draws into its own buffer; only finish() copies).
    void abandon() {
        if (m_opened == 0) {
            return;
        }
        Slot& slot = m_slots[m_opened % kSlots];
        for (std::atomic<uint8_t>& band : slot.band) {
            (void)claim(&band, kCaller);
        }
        m_opened = 0;
    }

    // Before the shapes change (a mover): wait until the helper draws no
    // band. After a finished or abandoned frame it cannot start one: every
    // band is claimed.
    void quiesce() {
        abandon();
        for (int spins = 0; m_drawing.load(std::memory_order_seq_cst); ++spins) {
            pause_or_yield(spins);
        }
    }
    int kept_off_cpu() const { return m_kept_off_cpu; }
    bool may_run_on(int cpu) const {
        cpu_set_t allowed;
        CPU_ZERO(&allowed);
        return cpu >= 0 && pthread_getaffinity_np(m_native_thread, sizeof allowed, &allowed) == 0 &&
               CPU_ISSET(static_cast<size_t>(cpu), &allowed);
    }
    uint32_t bands_drawn() const { return m_bands_drawn; }
    uint32_t bands_taken_back() const { return m_bands_taken_back; }
    void leave_bands(bool on) { m_leave_bands = on; }
    void delay_bands(int us) {
        quiesce();
        m_band_delay_us = us;
    }

private:
    static constexpr int kSlots = 4;
    static constexpr uint64_t kOutside = 0;  // m_inside: in no frame
    static constexpr uint8_t kFree = 0, kCaller = 1, kHelper = 2, kReady = 3;  // a band's state
    static constexpr int kSpinsBeforeSleep = 8192;  // looks between frames before sleeping: 0.3-0.6 ms
    static constexpr int kPausesPerYield = 1024;    // 20-60 us of pauses, then a yield
    static constexpr int kPausesForAHelperBand = 128;  // 3-6 us: a band takes 2-3 us
    static constexpr int kSpinsBeforeYield = 1024;  // a wait: the helper may be off the CPU

    struct Slot {
        FrameJob job;
        std::vector<uint32_t> frame_shapes;
        std::atomic<uint8_t> band[kBands];
    };

    static bool claim(std::atomic<uint8_t>* band, uint8_t who) {
        uint8_t expected = kFree;
        return band->compare_exchange_strong(expected, who, std::memory_order_acq_rel);
    }
    // A band the caller did not claim at first, free or the helper's: if
    // the helper has finished it, *finished (copy_finished_bands() copies
    // it), else take it and draw it (the helper's copy is then thrown
    // away). Its edge pixels.
    uint32_t finish_helper_band(Slot& slot, const FrameJob& job, int band, BandScratch* scratch, Rng* noise,
                                bool* finished) {
        std::atomic<uint8_t>& state = slot.band[band];
        uint8_t seen = state.load(std::memory_order_acquire);
        for (int spins = 0; seen != kReady; ++spins) {
            // The helper's band is as often as not half drawn: wait about
            // a band's time for it before drawing it again (and always, by
            // the tests' back door).
            if (m_leave_bands || (seen == kHelper && spins < kPausesForAHelperBand)) {
                pause_or_yield(spins);
                seen = state.load(std::memory_order_acquire);
                continue;
            }
            if (state.compare_exchange_weak(seen, kCaller, std::memory_order_acq_rel)) {  // from free or kHelper
                if (seen == kHelper) {
                    ++m_bands_taken_back;
                }
                return m_renderer.render_band(&job, band, scratch, noise);
            }
            // (a failed exchange loads the state anew into `seen`)
        }
        *finished = true;
        ++m_bands_drawn;
        return m_edge_pixels[band];
    }
    // The bands from `first` on that the helper finished, from its buffer
    // into `out`: a run of neighbouring bands in one copy where `out`'s rows
    // follow each other as the helper's do (a frame's: 120 rows of 480
    // bytes, each a copy of its own, had cost 1.6 us a frame, where one copy
    // of the 57.6 KB takes 0.5 us), else a row at a time.
    void copy_finished_bands(const app::vision::RgbView& out, int first, const bool* finished) const {
        const bool rows_follow = out.stride == kCols;
        int band = first;
        while (band < kBands) {
            if (!finished[band]) {
                ++band;
                continue;
            }
            int end = band + 1;
            while (end < kBands && finished[end]) {
                ++end;
            }
            const size_t first_pixel = static_cast<size_t>(band * kBandRows * kCols);
            if (rows_follow) {
                std::memcpy(out.row_pointer(band * kBandRows), &m_pixels[first_pixel],
                            sizeof(app::vision::Rgb) * static_cast<size_t>((end - band) * kBandRows * kCols));
            } else {
                for (int row = band * kBandRows; row < end * kBandRows; ++row) {
                    std::memcpy(out.row_pointer(row), &m_pixels[static_cast<size_t>(row * kCols)],
                                sizeof(app::vision::Rgb) * kCols);
                }
            }
            band = end;
        }
    }

    // The helper may run on any of the process's CPUs but the one its
    // caller (the firmware's thread) was on when it started: left to the
    // scheduler, a new thread often starts on its creator's CPU, where the
    // two take turns until the load balancer moves one (measured: of the
    // lab mission's 289 frames, 20 runs, the helper missed 0 to 281, half
    // on average; kept apart, 11 to 42, in its first few milliseconds).
    // Nothing when the process has one CPU (taskset: the threads then take
    // turns, as the race check wants) or the caller's is unknown. The CPU
    // kept off, or -1.
    int place_apart(int caller_cpu) {
        cpu_set_t allowed;
        CPU_ZERO(&allowed);
        if (caller_cpu < 0 || sched_getaffinity(0, sizeof allowed, &allowed) != 0 || CPU_COUNT(&allowed) < 2 ||
            !CPU_ISSET(static_cast<size_t>(caller_cpu), &allowed)) {
            return -1;
        }
        CPU_CLR(static_cast<size_t>(caller_cpu), &allowed);
        return pthread_setaffinity_np(m_native_thread, sizeof allowed, &allowed) == 0 ? caller_cpu : -1;
    }

    static void pause_or_yield(int spins) {
        if (spins < kSpinsBeforeYield) {
            cpu_relax();
        } else {
            std::this_thread::yield();
        }
    }
    static void cpu_relax() {
#if defined(__x86_64__)
        _mm_pause();
#endif
    }

    // The helper's side: the bands of frame `serial` from the bottom up,
    // until the caller has the next one.
    void draw_frame(uint64_t serial) {
        m_inside.store(serial, std::memory_order_seq_cst);
        if (m_writing.load(std::memory_order_seq_cst) >= serial + kSlots) {
            m_inside.store(kOutside, std::memory_order_release);  // the caller refills its slot: long gone
            return;
        }
        Slot& slot = m_slots[serial % kSlots];
        FrameJob job = slot.job;  // its own copy, drawn into its own frame buffer
        job.out = app::vision::RgbView{m_pixels.get(), kCols, kRows, kCols};
        for (int band = kBands - 1; band >= 0; --band) {
            m_drawing.store(true, std::memory_order_seq_cst);
            if (!claim(&slot.band[band], kHelper)) {
                m_drawing.store(false, std::memory_order_release);
                break;  // the caller has come down to here
            }
            if (m_band_delay_us > 0) {
                // Tests: a slow helper, off the CPU between its claim and its
                // drawing, so that a band taken back holds an older frame's
                // rows in its buffer (copying one would show).
                std::this_thread::sleep_for(std::chrono::microseconds(m_band_delay_us));
            }
            Rng unused_noise;  // frames with noise are never shared
            m_edge_pixels[band] = m_renderer.render_band(&job, band, &m_scratch, &unused_noise);
            uint8_t expected = kHelper;
            const bool kept = slot.band[band].compare_exchange_strong(expected, kReady, std::memory_order_acq_rel);
            m_drawing.store(false, std::memory_order_release);
            if (!kept) {
                break;  // taken back: the caller has finished the frame
            }
        }
        m_inside.store(kOutside, std::memory_order_release);
    }

    void run() {
        uint64_t last = 0;
        int idle = 0;
        while (!m_stop.load(std::memory_order_relaxed)) {
            const uint64_t open = m_open.load(std::memory_order_seq_cst);
            if (open != last) {
                last = open;
                draw_frame(open);
                idle = 0;
                continue;
            }
            if (++idle < kSpinsBeforeSleep) {
                if (idle % kPausesPerYield == 0) {
                    std::this_thread::yield();
                } else {
                    cpu_relax();
                }
                continue;
            }
            std::unique_lock<std::mutex> lock(m_mutex);
            m_sleeping.store(true, std::memory_order_seq_cst);
            m_wake.wait(lock, [this, last] {
                return m_stop.load(std::memory_order_seq_cst) || m_open.load(std::memory_order_seq_cst) != last;
            });
            m_sleeping.store(false, std::memory_order_relaxed);
            idle = 0;
        }
    }

    // What each thread writes as it draws lies on cache lines of its own
    // (alignas(64): an x86 line), so that neither thread's reads wait for a
    // line the other has just written (measured: the caller's per-band read
    // of m_leave_bands and its count of copied bands, on the line of the
    // helper's m_edge_pixels, were a quarter of render()'s own time).
    const CameraRenderer& m_renderer;
    BandScratch m_scratch;                   // the helper's
    std::unique_ptr<app::vision::Rgb[]> m_pixels;  // the helper's frame buffer: its bands before they are copied
    Slot m_slots[kSlots];
    // The helper's.
    alignas(64) uint32_t m_edge_pixels[kBands] = {};  // its bands' edge pixels
    std::atomic<uint64_t> m_inside{kOutside};          // the frame whose slot the helper reads
    std::atomic<bool> m_drawing{false};                // the helper is in render_band()
    // The caller's (the counts only it writes and reads: plain integers).
    alignas(64) uint64_t m_serial = 0;   // the caller's frames
    uint64_t m_opened = 0;               // the frame opened and not yet finished or abandoned (0: none)
    app::vision::RgbView m_opened_out{};  // where its pixels go (open(), redirect())
    std::atomic<uint64_t> m_writing{0};  // the frame whose slot the caller fills
    uint32_t m_bands_drawn = 0;          // bands of the helper's that were copied
    uint32_t m_bands_taken_back = 0;     // claimed by the helper, drawn by the caller
    bool m_leave_bands = false;          // tests: the caller waits for each band the helper claims
    // The caller writes it once a frame, the helper polls it.
    alignas(64) std::atomic<uint64_t> m_open{0};  // the newest frame opened to the helper
    std::atomic<bool> m_stop{false};
    std::atomic<bool> m_sleeping{false};
    // Set once (at the start, or by the tests between frames), read by both.
    alignas(64) pthread_t m_native_thread{};  // m_thread's
    int m_kept_off_cpu = -1;                  // place_apart()'s
    int m_band_delay_us = 0;                  // tests: the helper sleeps before drawing each band it
                                              // claims, the caller waits for its first claim of each frame
    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::thread m_thread;
};

void CameraRenderer::fill_frame_job(double x_m, double y_m, double cos_h, double sin_h, const app::vision::RgbView& out,
                                    uint32_t* frame_shapes, FrameJob* job) const {
    job->x_m = x_m;
    job->y_m = y_m;
    job->cos_h = cos_h;
    job->sin_h = sin_h;
    job->out = out;
    job->frame_shapes = frame_shapes;
    job->frame_count = cull_frame(x_m, y_m, cos_h, sin_h, job->band_box, frame_shapes);
}

bool CameraRenderer::start_band_helper() {
    if (m_helper != nullptr) {
        return true;
    }
    if (m_row_forward_m.empty() || std::thread::hardware_concurrency() < 2) {
        return false;
    }
    m_helper = std::make_unique<BandHelper>(*this);
    return true;
}

void CameraRenderer::quiesce_helper() const {
    if (m_helper != nullptr) {
        m_helper->quiesce();  // it may still draw a band (taken back) of the last frame
    }
}

uint32_t CameraRenderer::helper_bands() const { return m_helper != nullptr ? m_helper->bands_drawn() : 0u; }

int CameraRenderer::helper_kept_off_cpu() const { return m_helper != nullptr ? m_helper->kept_off_cpu() : -1; }

bool CameraRenderer::helper_may_run_on(int cpu) const { return m_helper != nullptr && m_helper->may_run_on(cpu); }

uint32_t CameraRenderer::helper_bands_taken_back() const {
    return m_helper != nullptr ? m_helper->bands_taken_back() : 0u;
}

void CameraRenderer::leave_bands_to_helper(bool on) {
    if (m_helper != nullptr) {
        m_helper->leave_bands(on);
    }
}

void CameraRenderer::delay_helper_bands(int delay_us) {
    if (m_helper != nullptr) {
        m_helper->delay_bands(delay_us);
    }
}

uint64_t CameraRenderer::begin_frame(double x_m, double y_m, double heading_rad, const app::vision::RgbView& out) {
    FW_ASSERT(out.width == kCols && out.height == kRows);
    if (m_helper == nullptr || draws_noise()) {
        return 0;
    }
    return m_helper->open(x_m, y_m, std::cos(heading_rad), std::sin(heading_rad), out);
}

bool CameraRenderer::redirect_frame(uint64_t ticket, const app::vision::RgbView& out) {
    FW_ASSERT(out.width == kCols && out.height == kRows);
    if (ticket == 0 || m_helper == nullptr || m_helper->opened() != ticket) {
        return false;
    }
    m_helper->redirect(out);
    return true;
}

bool CameraRenderer::finish_frame(uint64_t ticket) {
    if (ticket == 0 || m_helper == nullptr || m_helper->opened() != ticket) {
        return false;
    }
    m_edge_pixels = m_helper->finish(&m_scratch, &m_noise);
    return true;
}

void CameraRenderer::render(double x_m, double y_m, double heading_rad, const app::vision::RgbView& out) {
    FW_ASSERT(out.width == kCols && out.height == kRows);
    const double cos_h = std::cos(heading_rad);
    const double sin_h = std::sin(heading_rad);
    if (m_helper != nullptr && !draws_noise()) {
        m_edge_pixels = m_helper->render_frame(x_m, y_m, cos_h, sin_h, out, &m_scratch, &m_noise);
    } else {
        FrameJob job;
        fill_frame_job(x_m, y_m, cos_h, sin_h, out, m_frame_shapes.data(), &job);
        uint32_t edge_pixels = 0;
        for (int band = 0; band < kBands; ++band) {
            edge_pixels += render_band(&job, band, &m_scratch, &m_noise);  // the noise stream runs band after band
        }
        m_edge_pixels = edge_pixels;
    }
}

}  // namespace sim
