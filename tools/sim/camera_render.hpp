//! \file camera_render.hpp
//! The simulated camera: the 160x120 colour frame the B21r's camera sees of
//! a World from a robot pose, rendered through the thesis' camera model
//! (app::vision::ThesisCamera, eqs. 3.18-3.20) so that the pipeline's top
//! view (the same model) maps every pixel back onto the floor point it shows.
//!
//! What is drawn: the floor plane only. Every pixel is a floor point (the
//! model's rows all lie on the floor, the horizon far above the image,
//! section 3.3); a floor point shows, in this order of precedence:
//! * outside the room's bounds: the wall colour (the walls are drawn where
//!   their floor would be, not as upright surfaces);
//! * inside an obstacle's footprint: base=blue obstacles in the base blue
//!   (eq. 5.12; the thesis paints the obstacles' bottom edges blue, Figure
//!   5.10), base=plain ones in a dark grey that none of the colour classes
//!   take; surface=glass obstacles are not drawn at all (the floor shows
//!   through, CONTRACTS 4);
//! * on a tape (a rectangle along its centre line, `width` wide, extended by
//!   half the width past both ends, the way tape is laid to cover a corner;
//!   where tapes overlap, the later one in the file lies on top): red or
//!   green (eqs. 4.1, 4.2);
//! * else the floor, a light grey with a slight speckle fixed to the floor.
//! Obstacles that move (world.hpp's movers) are drawn as the others are, at
//! the place set_mover_position() last gave them (their first waypoint
//! after init), above every other obstacle and tape.
//! Obstacle bodies are NOT drawn in 3-D. A real camera sees an obstacle's
//! sides rise above its footprint and hide the floor behind it; here the
//! floor behind an obstacle stays visible, and the obstacle shows only as a
//! flat patch of its base colour, as if it were a mat of its footprint. For
//! the thesis' pipeline that is the intended reading: it looks for the blue
//! of the base only and warns that blue on the body would be taken for an
//! obstacle farther away (section 5.3.3), so bodies carry no blue; what the
//! simulation cannot show is an obstacle body's occlusion of tapes and other
//! bases behind it, and a wall's upright face.
//!
//! Anti-aliasing: pixel (i, j) covers rows i - 0.5 .. i + 0.5 and columns
//! j - 0.5 .. j + 0.5; a pixel whose floor footprint crosses an edge (of a
//! tape, an obstacle, the walls) is the mean of samples_per_axis^2 sub-pixel
//! samples spread evenly over it; a pixel wholly inside one region takes that
//! region's colour at once (the footprint test is conservative: a pixel near
//! an edge is always supersampled).
//!
//! Imperfections (Illumination): a gain and an offset (the AGC's and the
//! lighting's error), a brightness gradient across the image (uneven light,
//! vignetting), and seeded sensor noise, then clamping to 0..255.
//!
//! Speed and memory: init() precomputes, from the camera model, every
//! sub-pixel sample's floor offset in the robot frame (the model is linear in
//! the column, eq. 3.20, so per sub-row a forward distance and a lateral step
//! per column, exact) and the obstacles' and tapes' shapes. render() draws by
//! spans: a row's pixel centres lie on a straight line in the world, along
//! which each shape's signed_extent (and the walls' test) is convex (a
//! rectangle's piecewise linear, a circle's a hyperbola's branch) in the
//! column, so per shape the columns whose pixel is wholly inside it and those
//! wholly outside it follow in closed form. The spans are computed with a
//! margin against rounding (a 1e-9 fraction of the coordinates, and a column
//! more at each end) and taken in the shapes' order of precedence; only the
//! columns left between them, near a boundary, get the per-pixel test, against
//! the shapes whose span reaches that column (the others lie wholly outside
//! the pixel and all its samples), and the supersampling when it finds an
//! edge. A run of columns of one region is drawn in one loop; under uniform
//! light without noise (the simulator's default) its bytes come from a table
//! per material and per floor speckle cell, filled by the same arithmetic.
//! Every byte, every noise draw (in the same order) and the edge count are
//! those of the per-pixel method, render_reference(), which the tests compare
//! render() with. init() allocates (std::vector); render() never does.
//! Threads: one, the caller's, unless start_band_helper() starts a second
//! that draws some of each frame's 15 bands of rows (frames without noise;
//! each band is a pure function of the pose and the tables, so the bytes are
//! the same); the renderer is otherwise used from one thread at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/sim_math.hpp"
#include "sim/world.hpp"
#include "vision/camera_model.hpp"
#include "vision/image.hpp"

namespace sim {

//! The scene's colours under nominal light (gain 1, offset 0), 0..255. The
//! margins against the thesis' colour classes are in the .cpp and checked by
//! tests/unit/sim/camera_render_test.cpp.
struct SceneColour {
    double r;
    double g;
    double b;
};

enum class Material : uint8_t { floor, wall, red_tape, green_tape, blue_base, plain_base, };
constexpr int kMaterialCount = 6;

//! The nominal colour of a material (no texture, no light).
SceneColour material_colour(Material material);

//! How the light and the sensor distort the scene's colours. Level out =
//! clamp(round(gain x (1 + gradient x s) x level + offset + noise)), where s
//! runs from -0.5 to +0.5 across the image along gradient_angle_rad (0: from
//! the left column to the right one, pi/2: from the bottom row to the top
//! one) and the noise is drawn per pixel and channel.
struct Illumination {
    double gain = 1.0;                //!< 1 = nominal; the issue's range 0.6 .. 1.3
    double offset_levels = 0.0;       //!< added to every channel; the issue's range -20 .. +20
    double gradient = 0.0;            //!< brightness change across the image, as a fraction (0.2: +-10 %)
    double gradient_angle_rad = 0.0;  //!< the direction of increasing brightness in the image
    double noise_sigma_levels = 0.0;  //!< sensor noise, levels (approximately normal, bounded at +-3.46 sigma)
};

//! Nominal light (gain 1, offset 0, no gradient) with no noise.
inline Illumination nominal_illumination() { return Illumination{}; }

//! A random light within the ranges: gain 0.6..1.3, offset
//! -20..+20, a gradient of up to 30 % in any direction, noise 2..5 levels.
Illumination random_illumination(Rng* rng);

struct CameraRenderConfig {
    app::vision::ThesisCameraParams camera;  //!< the thesis' geometry by default
    int samples_per_axis = 4;                //!< 1..8: samples_per_axis^2 samples per edge pixel
    Illumination light = {};                 //!< nominal by default
    double floor_texture_levels = 4.0;       //!< the floor speckle's amplitude (+-), 0..20
    uint64_t seed = 1;                       //!< the noise stream and the floor speckle
};

class CameraRenderer {
public:
    //! The frame's bands of rows (120 rows in bands of 8), drawn one at a time.
    static constexpr int kBandCount = 15;
    CameraRenderer();
    ~CameraRenderer();  // stops the band helper (start_band_helper())
    CameraRenderer(const CameraRenderer&) = delete;
    CameraRenderer& operator=(const CameraRenderer&) = delete;

    //! Prepares the sample tables and the world's shapes. Allocates; false
    //! (with a message) for an invalid config.
    bool init(const World& world, const CameraRenderConfig& config, char* error, size_t error_capacity);

    //! Renders the frame seen with the robot centre at (x_m, y_m) and the
    //! enclosure (which carries the camera) heading heading_rad (CCW from
    //! +x). `out` must be 160x120 (any stride). Advances the noise stream.
    void render(double x_m, double y_m, double heading_rad, const app::vision::RgbView& out);
    //! render() in two halves, for a frame known before its pixels are
    //! wanted (a camera's capture, read later): begin_frame() hands the
    //! frame to the band helper, which starts drawing it at once, and
    //! finish_frame(ticket) draws the rest into `out` and copies the
    //! helper's bands there: the bytes render() draws. begin_frame()
    //! returns the ticket, or 0 with nothing begun (no helper, or noise on:
    //! then render()). `out` must stay valid until the frame is finished;
    //! nothing is written to it before. One frame is open at a time: the
    //! next begin_frame(), or a change of the movers, the light or the
    //! instructions, leaves it, and finish_frame() then returns false
    //! with nothing drawn (render() it).
    uint64_t begin_frame(double x_m, double y_m, double heading_rad, const app::vision::RgbView& out);
    bool finish_frame(uint64_t ticket);
    //! The open frame `ticket` is to be finished into `out` instead of the
    //! buffer begin_frame() was given (nothing has been written to either
    //! yet); false, and nothing changed, when that frame is not open.
    bool redirect_frame(uint64_t ticket, const app::vision::RgbView& out);
    //! The same frame, byte for byte, by the per-pixel method render() used
    //! before its spans (every pixel's centre tested against every shape of
    //! its band): the reference the tests hold render() to. Slower.
    void render_reference(double x_m, double y_m, double heading_rad, const app::vision::RgbView& out);

    //! Puts mover k (the world's order) with its centre at (x, y); its
    //! shape, yaw and colour are the world's. A glass mover is not drawn.
    void set_mover_position(size_t k, double x_m, double y_m);
    size_t mover_count() const { return m_mover_shapes.size(); }

    void set_illumination(const Illumination& light);
    const Illumination& illumination() const { return m_light; }
    //! Whether render() draws from the noise stream (noise on): its frames
    //! then depend on how many were rendered before, not on the scene alone.
    bool draws_noise() const { return m_light.noise_sigma_levels > 0.0; }
    //! Restarts the noise stream: the same calls then give the same frames.
    void reseed(uint64_t seed);

    //! What the floor shows at world point (x, y) (tests and tools).
    Material material_at(double x_m, double y_m) const;
    //! The scene's colour at (x, y), the floor speckle included, before light.
    SceneColour scene_colour_at(double x_m, double y_m) const;

    const app::vision::ThesisCamera& camera() const { return m_camera; }
    int samples_per_axis() const { return m_samples; }
    //! Whether render() takes AVX2's four lanes (the default where the CPU
    //! has it) or SSE2's two for the floor runs' cells and a one-shape edge
    //! pixel's samples; the same bytes either way. Asks for `on`, and
    //! returns what it got (for the tests).
    bool use_avx2(bool on);
    bool avx2() const { return m_avx2; }
    //! Pixels of the last frame that were supersampled (edge pixels).
    uint32_t last_edge_pixels() const { return m_edge_pixels; }
    //! Starts a second thread that renders bands of rows of each frame
    //! render() draws without noise, beside the calling thread: the same
    //! bytes, in about half the time where a second CPU is free. Call after
    //! init() (it allocates the thread and its scratch); false, and no
    //! thread, when the process has a single CPU or init() has not run.
    //! Between frames the helper polls (pauses, and a yield every 1024: the
    //! next frame follows within ~0.1 ms at the simulator's speed), then
    //! after about half a millisecond sleeps until the next. The helper runs
    //! on the process's CPUs but the caller's (where it has two or more).
    bool start_band_helper();
    bool band_helper_running() const { return m_helper != nullptr; }
    //! Of the frames' bands since start_band_helper(), those the helper drew,
    //! and those it had claimed but the caller drew (taken back) (tests).
    uint32_t helper_bands() const;
    uint32_t helper_bands_taken_back() const;
    //! The CPU the helper was kept off (its caller's at the start), or -1;
    //! whether the helper may run on `cpu` now (tests).
    int helper_kept_off_cpu() const;
    bool helper_may_run_on(int cpu) const;
    //! Tests' back doors: the calling thread draws no band itself and waits
    //! for the helper's (so it draws every band of a frame without noise);
    //! the helper sleeps `delay_us` between claiming each band and drawing
    //! it (a helper off the CPU), and the caller waits for its claim of each
    //! frame's bottom band first (so that one is taken back every frame,
    //! however the threads run).
    void leave_bands_to_helper(bool on);
    void delay_helper_bands(int delay_us);

    //! The world point seen at the thesis' (fractional) row i and column j
    //! from a pose: the camera model, then the pose (tests and tools).
    void pixel_to_world(double i, double j, double x_m, double y_m, double heading_rad, double* wx_m,
                        double* wy_m) const;
    //! The inverse; false when the point is outside the image.
    bool world_to_pixel(double wx_m, double wy_m, double x_m, double y_m, double heading_rad, double* i,
                        double* j) const;

private:
    //! A tape or an obstacle footprint: an oriented rectangle (half sizes
    //! along its axis u and across it) or a circle, with its world-aligned
    //! bounding box for culling.
    struct Shape {
        bool circle;
        Material material;
        double cx, cy;
        double ux, uy;           //!< rectangle: unit axis (the across axis is (-uy, ux))
        double half_u, half_v;   //!< rectangle: half length along u, half width across
        double radius;           //!< circle
        double xmin, ymin, xmax, ymax;
    };
    //! The conservative edge test: < 0 inside, > 0 outside; for a rectangle
    //! max(|a| - half_u, |b| - half_v) (a lower bound of the distance
    //! outside, the exact distance inside), for a circle the exact signed
    //! distance.
    static double signed_extent(const Shape& s, double x, double y);
    Material classify(double x, double y, const uint32_t* shapes, size_t count, bool walls) const;
    static size_t speckle_index(double x, double y);
    double speckle_of_cell(size_t index) const;
    double floor_speckle(double x, double y) const;
    void update_light_tables();

    //! Columns lo .. hi - 1 of a row (empty: lo == hi).
    struct ColumnSpan {
        int lo;
        int hi;
        bool contains(int col) const { return col >= lo && col < hi; }
    };
    //! A row's pixel centres: (base_x + jc step_x, base_y + jc step_y), jc = col + 1 - 80.
    struct RowLine {
        double base_x, base_y;
        double step_x, step_y;
        double magnitude_m() const;  //!< a bound on the coordinates along the row
    };
    static void floor_cells_body(const RowLine& line, double jc, int n, uint16_t* cells);
    static void floor_cells(const RowLine& line, double jc, int n, uint16_t* cells);
    static void floor_cells_avx2(const RowLine& line, double jc, int n, uint16_t* cells);
    //! A floor run's first pixels with AVX2 (all but the last 2-9): their
    //! cells' words from the table, stored; the pixels written.
    static int floor_run_avx2(const RowLine& line, double jc, int n, const uint32_t* words, app::vision::Rgb* dst);
    bool m_avx2 = false;  // floor_cells_avx2(), samples_inside_avx2(), count_samples_avx2() (use_avx2())
    //! What a pixel's tests need: the pose, and the shapes to test in order.
    struct PixelContext {
        double x_m, y_m, cos_h, sin_h;
        const uint32_t* shapes;
        size_t count;
        bool walls;
    };
    static ColumnSpan span_of_jc(double first_jc, double last_jc);
    static ColumnSpan inner_span(double lo_jc, double hi_jc);
    static ColumnSpan outer_span(double lo_jc, double hi_jc);
    //! room: columns whose pixel lies wholly in the room; outside not_wall,
    //! wholly beyond the walls (the margins in the .cpp).
    void wall_spans(const RowLine& line, double radius, ColumnSpan* room, ColumnSpan* not_wall) const;
    //! inside: columns whose pixel lies wholly inside s; outside near, wholly
    //! outside it, every sample included.
    static void shape_spans(const Shape& s, const RowLine& line, double radius, ColumnSpan* inside,
                            ColumnSpan* near);
    //! The bands' world boxes, and the shapes near the view into `frame_shapes` (their count).
    size_t cull_frame(double x_m, double y_m, double cos_h, double sin_h, double (*band_box)[4],
                      uint32_t* frame_shapes) const;
    bool leaves_room(const double* box) const;  // a band box (x0, y0, x1, y1) reaches past the bounds
    //! Those of the frame's shapes (cull_frame()) that may meet the band box, into `shapes`.
    size_t cull_band(const double* box, const uint32_t* frame_shapes, size_t frame_count, uint32_t* shapes) const;
    //! The per-pixel test at a pixel centre: the material of a pixel wholly
    //! in one region, or *edge when the pixel may cross an edge.
    Material centre_material(double cx, double cy, double radius, const uint32_t* shapes, size_t count, bool walls,
                             bool* edge) const;
    void centre_colour(Material material, double cx, double cy, double* rgb) const;
    //! A pixel near an edge: its samples counted per material, then mixed.
    void edge_colour(const PixelContext& pixel, int row, int col, double cx, double cy, double* rgb) const;
    //! Row a of a pixel's s x s samples: sample b lies at base + columns[b] * step.
    struct SampleRow {
        double base_x, base_y;
        double step_x, step_y;
        const double* columns;
    };
    SampleRow sample_row(const PixelContext& pixel, int row, int col, int a, int s) const;
    //! How many of a row's samples from `first` to s - 1 lie inside the shape.
    static int samples_inside_of_row(const Shape& shape, const SampleRow& samples, int first, int s);
    //! classify() of each sample, added up per material: with AVX2
    //! (use_avx2()) four samples a time, else count_samples_scalar(), the
    //! per-pixel reference's (render_reference()).
    void count_samples(const PixelContext& pixel, int row, int col, int* counts) const;
    void count_samples_scalar(const PixelContext& pixel, int row, int col, int* counts) const;
    void count_samples_avx2(const PixelContext& pixel, int row, int col, int* counts) const;
    void count_samples_one_shape(const PixelContext& pixel, int row, int col, int* counts) const;
    template <bool kCircle>
    int samples_inside_avx2(const Shape& shape, const PixelContext& pixel, int row, int col) const;  // of the s * s
    void mix_samples(const int* counts, double cx, double cy, double* rgb) const;
    //! Light, noise (advancing `noise` when on) and clamping.
    app::vision::Rgb finish_pixel(const double* rgb, float factor_f, Rng* noise) const;
    //! The per-band scratch: one for the calling thread, one for the band
    //! helper, so that two bands can be drawn at once.
    struct BandScratch {
        std::vector<uint32_t> band_shapes;  //!< those of the frame's shapes near the band of rows
        std::vector<uint32_t> row_shapes;   //!< those near the current row
        std::vector<ColumnSpan> row_near;   //!< their near spans
        std::vector<uint32_t> pixel_shapes; //!< those near the current pixel
        void size_for(size_t shape_count);
    };
    //! A row's shapes (row_shapes, row_near of the scratch: those not wholly
    //! outside every pixel of the row, in order), and where walls need no test.
    struct RowShapes {
        size_t count;
        bool walls;
        ColumnSpan room;
    };
    //! Per column of a row: a certain material, or kExactPixel.
    void classify_row(const RowLine& line, double radius, bool walls, size_t band_count, BandScratch* scratch,
                      uint8_t* classes, RowShapes* row) const;
    //! The shapes a pixel near an edge (and its samples) must be tested against.
    static void column_context(const RowShapes& row, int col, BandScratch* scratch, PixelContext* pixel);
    //! What render() draws a frame from: the pose, the bands' boxes and the
    //! frame's shapes (cull_frame()); read by both threads, written by the
    //! caller only before the frame is opened to the helper.
    struct FrameJob {
        double x_m, y_m, cos_h, sin_h;
        double band_box[kBandCount][4];
        const uint32_t* frame_shapes;
        size_t frame_count;
        app::vision::RgbView out;
    };
    //! A frame's job at a pose: cull_frame()'s boxes, and its shapes into `frame_shapes`.
    void fill_frame_job(double x_m, double y_m, double cos_h, double sin_h, const app::vision::RgbView& out,
                        uint32_t* frame_shapes, FrameJob* job) const;
    //! One band's rows of render(); const but for the band's scratch and noise.
    uint32_t render_band(const FrameJob* job, int band, BandScratch* scratch, Rng* noise) const;  // its edge pixels
    class BandHelper;  // the second thread (camera_render.cpp)
    //! Before the tables or shapes change: waits until the helper draws no band.
    void quiesce_helper() const;
    friend class BandHelper;

    app::vision::ThesisCamera m_camera;
    int m_samples = 4;
    Bounds m_bounds;
    Illumination m_light;
    double m_texture_levels = 4.0;
    uint64_t m_seed = 1;
    Rng m_noise;
    uint32_t m_edge_pixels = 0;
    SceneColour m_colours[kMaterialCount] = {};

    // Sample tables (robot frame). Sub-row r = 0 .. rows x S - 1 at the
    // thesis' row i = 0.5 + (r + 0.5) / S: forward distance and lateral
    // offset per column unit; pixel-centre rows likewise. Sub-column c at
    // j - 80 = -79.5 + (c + 0.5) / S ... (the column's offset from the image
    // centre, eq. 3.20's j - 80).
    std::vector<double> m_sub_forward_m;
    std::vector<double> m_sub_lateral_m;
    std::vector<double> m_sub_column;
    std::vector<double> m_row_forward_m;
    std::vector<double> m_row_lateral_m;
    std::vector<double> m_row_radius_m;   //!< a pixel's sample spread around its centre, the row's largest
    std::vector<double> m_row_band_corners;  //!< per band: 4 corner points (robot frame), x then y
    std::unique_ptr<float[]> m_light_factor;  //!< per pixel: gain x (1 + gradient x s), its rows m_factor_row_stride apart
    int m_factor_row_stride = 0;              //!< kCols, or 0 without a gradient (one row for all)

    std::vector<Shape> m_shapes;             //!< movers, obstacles, then tapes, the later ones first
    //! Per mover: its index in m_shapes, or kNotDrawn (glass).
    std::vector<uint32_t> m_mover_shapes;
    static constexpr uint32_t kNotDrawn = 0xFFFFFFFFu;
    std::vector<uint32_t> m_frame_shapes;    //!< scratch: the shapes near the view this frame
    BandScratch m_scratch;                   //!< the calling thread's
    std::unique_ptr<BandHelper> m_helper;
    //! Uniform light, no noise (m_flat_light): the output bytes of a pixel
    //! wholly in one region, per material and per floor speckle cell.
    bool m_flat_light = false;
    app::vision::Rgb m_material_levels[kMaterialCount] = {};
    std::vector<app::vision::Rgb> m_floor_levels;
    //! The same bytes as m_floor_levels, each in a 32-bit word (R, G, B in its
    //! low three bytes, memory order), for one 4-byte store a pixel.
    std::vector<uint32_t> m_floor_words;
    std::vector<int8_t> m_speckle;           //!< the floor's speckle table
};

}  // namespace sim
