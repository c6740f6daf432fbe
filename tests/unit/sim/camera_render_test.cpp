// The simulated camera's renderer (tools/sim/camera_render.hpp): it draws
// through the thesis' camera model, so a floor point renders where the model
// says; the tapes and blue bases fall in the thesis' colour classes (eqs. 4.1,
// 4.2, 5.12) at every light in the issue's ranges; glass is invisible, plain
// bases are not blue; the light's parameters act as specified; edges are
// anti-aliased; a seed fixes the frames.
#include <CppUTest/TestHarness.h>

#include <chrono>

#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include <sched.h>  // the process's CPUs (the band helper's placement)

#include "sim/camera_render.hpp"
#include "sim/sim_math.hpp"
#include "sim/world.hpp"
#include "vision/image.hpp"

namespace {

using app::vision::Rgb;

bool is_red(const Rgb& p) { return p.r > 1.8 * p.g && p.r > 1.7 * p.b; }                // eq. 4.1
bool is_green(const Rgb& p) { return p.g > 1.3 * p.r && p.g > 1.3 * p.b; }              // eq. 4.2
bool is_blue(const Rgb& p) { return p.b > 80 && p.b > 1.28 * p.r && p.b > 1.10 * p.g; }  // eq. 5.12

bool scene_red(const sim::SceneColour& c) { return c.r > 1.8 * c.g && c.r > 1.7 * c.b; }
bool scene_green(const sim::SceneColour& c) { return c.g > 1.3 * c.r && c.g > 1.3 * c.b; }
bool scene_blue(const sim::SceneColour& c) { return c.b > 80 && c.b > 1.28 * c.r && c.b > 1.10 * c.g; }

// A 10 x 6 m room with the lab's tape corner at (0.5, 0.5), a blue-based
// box, a plain box, a glass box over a tape and a blue circle.
sim::World lab_world() {
    sim::World w;
    w.bounds = sim::Bounds{0.0, 0.0, 10.0, 6.0};  // x > 6: bare floor
    sim::Tape green;
    green.colour = sim::TapeColour::green;
    green.x1_m = 0.5;
    green.y1_m = 0.5;
    green.x2_m = 3.5;
    green.y2_m = 0.5;
    sim::Tape red;
    red.colour = sim::TapeColour::red;
    red.x1_m = 0.5;
    red.y1_m = 0.5;
    red.x2_m = 0.5;
    red.y2_m = 3.5;
    w.tapes = {green, red};
    sim::Box blue_box;
    blue_box.cx_m = 3.0;
    blue_box.cy_m = 2.6;
    blue_box.sx_m = 1.2;
    blue_box.sy_m = 0.6;
    blue_box.yaw_rad = 20.0 * sim::kRadiansPerDegree;
    blue_box.attributes.base = sim::BaseColour::blue;
    sim::Box plain_box;
    plain_box.cx_m = 1.5;
    plain_box.cy_m = 5.0;
    plain_box.sx_m = 0.4;
    plain_box.sy_m = 0.4;
    sim::Box glass;
    glass.cx_m = 2.5;
    glass.cy_m = 0.5;  // lies over the green tape
    glass.sx_m = 0.6;
    glass.sy_m = 0.3;
    glass.attributes.base = sim::BaseColour::blue;
    glass.attributes.surface = sim::Surface::glass;
    w.boxes = {blue_box, plain_box, glass};
    sim::Circle bin;
    bin.cx_m = 4.0;
    bin.cy_m = 4.0;
    bin.radius_m = 0.2;
    bin.attributes.base = sim::BaseColour::blue;
    w.circles = {bin};
    w.start = sim::WorldPose{1.2, 1.2, 0.0};
    return w;
}

sim::CameraRenderConfig clean_config() {
    sim::CameraRenderConfig config;
    config.floor_texture_levels = 0.0;
    config.light = sim::nominal_illumination();
    return config;
}

struct Frame {
    app::vision::FrameImage image;
    const Rgb& at(int i, int j) const { return image.pixels[(i - 1) * app::vision::kFrameWidth + (j - 1)]; }
};

// The pixel nearest to where a world point appears, thesis-style (1-based).
bool pixel_of(const sim::CameraRenderer& r, double wx, double wy, double x, double y, double h, int* i, int* j) {
    double fi = 0.0;
    double fj = 0.0;
    if (!r.world_to_pixel(wx, wy, x, y, h, &fi, &fj)) {
        return false;
    }
    *i = static_cast<int>(std::lround(fi));
    *j = static_cast<int>(std::lround(fj));
    return *i >= 1 && *i <= 120 && *j >= 1 && *j <= 160;
}

}  // namespace

TEST_GROUP(CameraRender) {
    sim::World world = lab_world();
    sim::CameraRenderer renderer;
    Frame frame;
    char error[128] = {};

    void setup() override { CHECK_TRUE(renderer.init(world, clean_config(), error, sizeof error)); }
    void render(double x, double y, double heading_deg) {
        renderer.render(x, y, heading_deg * sim::kRadiansPerDegree, frame.image.view());
    }
};

TEST(CameraRender, RejectsAnInvalidConfig) {
    sim::CameraRenderer r;
    sim::CameraRenderConfig config;
    config.samples_per_axis = 0;
    CHECK_FALSE(r.init(world, config, error, sizeof error));
    STRCMP_CONTAINS("samples_per_axis", error);
    config = sim::CameraRenderConfig{};
    config.camera.rows = 240;
    CHECK_FALSE(r.init(world, config, error, sizeof error));
    config = sim::CameraRenderConfig{};
    config.floor_texture_levels = 50.0;
    CHECK_FALSE(r.init(world, config, error, sizeof error));
}

TEST(CameraRender, NominalColoursFallInTheThesisClassesWithMargin) {
    const sim::SceneColour red = sim::material_colour(sim::Material::red_tape);
    const sim::SceneColour green = sim::material_colour(sim::Material::green_tape);
    const sim::SceneColour blue = sim::material_colour(sim::Material::blue_base);
    // Eq. 4.1 with a factor of 2 to spare, eq. 4.2 and 5.12 with 1.5.
    CHECK(red.r > 2.0 * 1.8 * red.g && red.r > 2.0 * 1.7 * red.b);
    CHECK(green.g > 1.5 * 1.3 * green.r && green.g > 1.5 * 1.3 * green.b);
    CHECK(blue.b > 2.0 * 80 && blue.b > 1.5 * 1.28 * blue.r && blue.b > 1.5 * 1.10 * blue.g);
    // And no colour falls in another's class.
    for (int m = 0; m < sim::kMaterialCount; ++m) {
        const sim::SceneColour c = sim::material_colour(static_cast<sim::Material>(m));
        CHECK_EQUAL(m == static_cast<int>(sim::Material::red_tape), scene_red(c));
        CHECK_EQUAL(m == static_cast<int>(sim::Material::green_tape), scene_green(c));
        CHECK_EQUAL(m == static_cast<int>(sim::Material::blue_base), scene_blue(c));
    }
}

TEST(CameraRender, RoundTripAFloorPointOnTheTapeRendersTapeColoured) {
    // Looking along -y at the green tape: robot at (2.0, 1.9) heading
    // -90 deg, so the tape (y = 0.5) is 1.4 m ahead, at the image centre
    // (row 60 is 1.13 m beyond C_P, which is 0.27 m ahead of the centre).
    const double x = 2.0, y = 1.9, h = -90.0;
    render(x, y, h);
    for (const double wx : {1.7, 2.0, 2.3}) {
        int i = 0;
        int j = 0;
        CHECK_TRUE(pixel_of(renderer, wx, 0.5, x, y, h * sim::kRadiansPerDegree, &i, &j));
        CHECK_TRUE(is_green(frame.at(i, j)));
        CHECK_FALSE(is_red(frame.at(i, j)));
        CHECK_FALSE(is_blue(frame.at(i, j)));
    }
    // And the red tape's centre line from a pose looking along -x at it.
    render(1.9, 2.0, 180.0);
    int i = 0;
    int j = 0;
    CHECK_TRUE(pixel_of(renderer, 0.5, 2.0, 1.9, 2.0, sim::kPi, &i, &j));
    CHECK_EQUAL(60, i);
    CHECK_EQUAL(80, j);
    CHECK_TRUE(is_red(frame.at(i, j)));
    CHECK_FALSE(is_green(frame.at(i, j)));
}

TEST(CameraRender, EveryPixelShowsWhatLiesAtItsFloorPoint) {
    // Pixels wholly inside one region render that region's colour exactly
    // (no texture, nominal light); the pixel centre's world point comes from
    // the camera model, independently of the renderer's tables.
    const double x = 1.2, y = 1.2, h = -135.0;  // facing the tape corner
    render(x, y, h);
    int checked = 0;
    for (int i = 1; i <= 120; ++i) {
        for (int j = 1; j <= 160; ++j) {
            double wx = 0.0;
            double wy = 0.0;
            renderer.pixel_to_world(i, j, x, y, h * sim::kRadiansPerDegree, &wx, &wy);
            const sim::Material m = renderer.material_at(wx, wy);
            // Is the whole footprint that material? Check its corners.
            bool uniform = true;
            for (const double di : {-0.5, 0.5}) {
                for (const double dj : {-0.5, 0.5}) {
                    double cx = 0.0;
                    double cy = 0.0;
                    renderer.pixel_to_world(i + di, j + dj, x, y, h * sim::kRadiansPerDegree, &cx, &cy);
                    uniform = uniform && renderer.material_at(cx, cy) == m;
                }
            }
            if (!uniform) {
                continue;
            }
            const sim::SceneColour c = sim::material_colour(m);
            const Rgb& p = frame.at(i, j);
            CHECK_EQUAL(static_cast<int>(std::lround(c.r)), p.r);
            CHECK_EQUAL(static_cast<int>(std::lround(c.g)), p.g);
            CHECK_EQUAL(static_cast<int>(std::lround(c.b)), p.b);
            ++checked;
        }
    }
    CHECK(checked > 15000);
}

TEST(CameraRender, PutsTheTapeCornerWhereTheCameraModelSays) {
    // Facing the corner at (0.5, 0.5) from (1.5, 1.5): heading -135 deg, the
    // corner 1.414 m ahead, i.e. near the image centre. The red tape (x =
    // 0.5, y > 0.5) runs to the image's right (the robot's right when facing
    // south-west is north-west), the green one to the left.
    const double x = 1.5, y = 1.5, h = -135.0;
    render(x, y, h);
    int ci = 0;
    int cj = 0;
    CHECK_TRUE(pixel_of(renderer, 0.5, 0.5, x, y, h * sim::kRadiansPerDegree, &ci, &cj));
    CHECK(std::abs(ci - 60) <= 3 && std::abs(cj - 80) <= 3);
    // The corner square is covered by both tapes; the red one is later in
    // the file, so it lies on top.
    CHECK_TRUE(is_red(frame.at(ci, cj)));
    // Along each tape, away from the corner: the colour the model predicts.
    int i = 0;
    int j = 0;
    CHECK_TRUE(pixel_of(renderer, 0.5, 1.0, x, y, h * sim::kRadiansPerDegree, &i, &j));
    CHECK(j > cj);
    CHECK_TRUE(is_red(frame.at(i, j)));
    CHECK_TRUE(pixel_of(renderer, 1.0, 0.5, x, y, h * sim::kRadiansPerDegree, &i, &j));
    CHECK(j < cj);
    CHECK_TRUE(is_green(frame.at(i, j)));
    // Outside the corner (beyond both tapes): floor, then wall beyond x < 0.
    CHECK_TRUE(pixel_of(renderer, 0.3, 0.3, x, y, h * sim::kRadiansPerDegree, &i, &j));
    CHECK_FALSE(is_red(frame.at(i, j)) || is_green(frame.at(i, j)) || is_blue(frame.at(i, j)));
    // The corner's pixel changes colour within a pixel of the model's
    // prediction: the green tape's outer edge (y = 0.475) along x = 1.0.
    double fi = 0.0;
    double fj = 0.0;
    CHECK_TRUE(renderer.world_to_pixel(1.0, 0.5 - 0.025 - 0.01, x, y, h * sim::kRadiansPerDegree, &fi, &fj));
    const Rgb outside = frame.at(static_cast<int>(std::lround(fi)), static_cast<int>(std::lround(fj)));
    CHECK_FALSE(is_green(outside));
}

TEST(CameraRender, SeesBlueBasesBlueAndPlainBasesNotBlue) {
    // The blue box's centre, 1.4 m ahead.
    const double h = 0.0;
    render(3.0 - 1.4, 2.6, h);
    int i = 0;
    int j = 0;
    CHECK_TRUE(pixel_of(renderer, 3.0, 2.6, 3.0 - 1.4, 2.6, 0.0, &i, &j));
    CHECK_TRUE(is_blue(frame.at(i, j)));
    // The blue circle.
    render(4.0, 4.0 - 1.4, 90.0);
    CHECK_TRUE(pixel_of(renderer, 4.0, 4.0, 4.0, 4.0 - 1.4, sim::kPi / 2, &i, &j));
    CHECK_TRUE(is_blue(frame.at(i, j)));
    // The plain box: drawn, dark, not blue, not a tape.
    render(1.5, 5.0 - 1.4, 90.0);
    CHECK_TRUE(pixel_of(renderer, 1.5, 5.0, 1.5, 5.0 - 1.4, sim::kPi / 2, &i, &j));
    const Rgb plain = frame.at(i, j);
    CHECK_FALSE(is_blue(plain) || is_red(plain) || is_green(plain));
    CHECK(plain.r < 100 && plain.g < 100 && plain.b < 100);
    int blue_pixels = 0;
    for (const Rgb& p : frame.image.pixels) {
        blue_pixels += is_blue(p) ? 1 : 0;
    }
    CHECK_EQUAL(0, blue_pixels);
}

TEST(CameraRender, GlassIsInvisible) {
    // The glass box lies over the green tape at x = 2.2 .. 2.8: the tape
    // shows through, and nothing is blue although its base is.
    const double x = 2.5, y = 1.9, h = -90.0;
    render(x, y, h);
    int i = 0;
    int j = 0;
    CHECK_TRUE(pixel_of(renderer, 2.5, 0.5, x, y, h * sim::kRadiansPerDegree, &i, &j));
    CHECK_TRUE(is_green(frame.at(i, j)));
    CHECK_TRUE(pixel_of(renderer, 2.5, 0.6, x, y, h * sim::kRadiansPerDegree, &i, &j));
    const sim::SceneColour floor = sim::material_colour(sim::Material::floor);
    CHECK_EQUAL(static_cast<int>(floor.b), frame.at(i, j).b);
    int blue_pixels = 0;
    for (const Rgb& p : frame.image.pixels) {
        blue_pixels += is_blue(p) ? 1 : 0;
    }
    CHECK_EQUAL(0, blue_pixels);
    CHECK(sim::Material::floor == renderer.material_at(2.5, 0.6));
}

TEST(CameraRender, DrawsTheWallsBeyondTheBounds) {
    // Facing the wall x = 10 from 1 m away: the top of the image is wall.
    render(10.0 - 1.0, 3.0, 0.0);
    const sim::SceneColour wall = sim::material_colour(sim::Material::wall);
    CHECK_EQUAL(static_cast<int>(wall.r), frame.at(1, 80).r);
    CHECK_EQUAL(static_cast<int>(wall.b), frame.at(1, 80).b);
    const sim::SceneColour floor = sim::material_colour(sim::Material::floor);
    CHECK_EQUAL(static_cast<int>(floor.r), frame.at(120, 80).r);
}

TEST(CameraRender, AntiAliasesATapesEdge) {
    // Looking along +x at the green tape from above it: its edges run along
    // the image's columns; some pixels straddle them and take a colour
    // between the tape's and the floor's. From x = 0.3 the tape (to x = 3.5)
    // fills the view from the bottom row to the top one.
    const double x = 0.3, y = 0.503, h = 0.0;
    render(x, y, h);
    const sim::SceneColour floor = sim::material_colour(sim::Material::floor);
    const sim::SceneColour green = sim::material_colour(sim::Material::green_tape);
    int intermediate = 0;
    for (int i = 1; i <= 120; ++i) {
        for (int j = 1; j <= 160; ++j) {
            const Rgb& p = frame.at(i, j);
            if (p.r > green.r + 2 && p.r < floor.r - 2) {
                ++intermediate;
            }
        }
    }
    // 4 x 4 samples: an edge that passes between two sample columns (a
    // quarter of the time, for an edge along the columns) leaves both
    // pixels pure, so about 3/4 of the 240 row-edges show a mix.
    CHECK(intermediate >= 120);
    CHECK(renderer.last_edge_pixels() > 0);
    // With one sample a pixel there is nothing between the two colours.
    sim::CameraRenderConfig config = clean_config();
    config.samples_per_axis = 1;
    sim::CameraRenderer aliased;
    CHECK_TRUE(aliased.init(world, config, error, sizeof error));
    aliased.render(x, y, h, frame.image.view());
    for (const Rgb& p : frame.image.pixels) {
        const bool is_floor = p.r == static_cast<int>(floor.r) && p.g == static_cast<int>(floor.g);
        const bool is_tape = p.r == static_cast<int>(green.r) && p.g == static_cast<int>(green.g);
        const bool is_wall = p.r == static_cast<int>(sim::material_colour(sim::Material::wall).r);
        CHECK_TRUE(is_floor || is_tape || is_wall);
    }
}

TEST(CameraRender, IlluminationShiftsTheLevelsAsSpecified) {
    render(1.0, 0.5, 0.0);
    static Frame nominal;
    nominal.image = frame.image;
    sim::Illumination light;
    light.gain = 0.8;
    light.offset_levels = 10.0;
    renderer.set_illumination(light);
    render(1.0, 0.5, 0.0);
    for (int k = 0; k < 120 * 160; ++k) {
        const Rgb& a = nominal.image.pixels[k];
        const Rgb& b = frame.image.pixels[k];
        // Nominal levels are themselves rounded: allow one level.
        CHECK(std::fabs(b.r - (0.8 * a.r + 10.0)) <= 1.0);
        CHECK(std::fabs(b.g - (0.8 * a.g + 10.0)) <= 1.0);
        CHECK(std::fabs(b.b - (0.8 * a.b + 10.0)) <= 1.0);
    }
    // A gradient to the right: the floor's left column darker, right brighter.
    light = sim::nominal_illumination();
    light.gradient = 0.2;
    light.gradient_angle_rad = 0.0;
    renderer.set_illumination(light);
    render(8.0, 2.0, 90.0);  // plain floor everywhere
    const sim::SceneColour floor = sim::material_colour(sim::Material::floor);
    DOUBLES_EQUAL(floor.r * (1.0 - 0.1 * 159.0 / 160.0), frame.at(60, 1).r, 1.0);
    DOUBLES_EQUAL(floor.r * (1.0 + 0.1 * 159.0 / 160.0), frame.at(60, 160).r, 1.0);
    DOUBLES_EQUAL(floor.r, 0.5 * (frame.at(60, 80).r + frame.at(60, 81).r), 1.0);
    // Upwards: the top row brighter.
    light.gradient_angle_rad = sim::kPi / 2;
    renderer.set_illumination(light);
    render(8.0, 2.0, 90.0);
    CHECK(frame.at(1, 80).r > frame.at(120, 80).r + 25);
    // Clamping: a strong gain saturates the wall-free floor at 255.
    light = sim::nominal_illumination();
    light.gain = 2.0;
    renderer.set_illumination(light);
    render(8.0, 2.0, 90.0);
    CHECK_EQUAL(255, frame.at(60, 80).r);
    light.gain = 0.1;
    light.offset_levels = -30.0;
    renderer.set_illumination(light);
    render(8.0, 2.0, 90.0);
    CHECK_EQUAL(0, frame.at(60, 80).r);
}

TEST(CameraRender, NoiseHasTheConfiguredSpread) {
    sim::Illumination light = sim::nominal_illumination();
    light.noise_sigma_levels = 4.0;
    renderer.set_illumination(light);
    render(8.0, 2.0, 90.0);  // plain floor: nominal 172
    const double floor_r = sim::material_colour(sim::Material::floor).r;
    double sum = 0.0;
    double sum2 = 0.0;
    for (const Rgb& p : frame.image.pixels) {
        const double d = p.r - floor_r;
        sum += d;
        sum2 += d * d;
    }
    const double n = 120.0 * 160.0;
    DOUBLES_EQUAL(0.0, sum / n, 0.2);
    DOUBLES_EQUAL(4.0, std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.2);
}

TEST(CameraRender, TapesAndBasesKeepTheirClassesAtTheExtremesOfLight) {
    // The issue's ranges: gain 0.6 .. 1.3, offset -20 .. +20; noise 3.
    const double gains[] = {0.6, 1.0, 1.3};
    const double offsets[] = {-20.0, 0.0, 20.0};
    for (const double gain : gains) {
        for (const double offset : offsets) {
            sim::Illumination light;
            light.gain = gain;
            light.offset_levels = offset;
            light.noise_sigma_levels = 3.0;
            renderer.set_illumination(light);
            // Green tape in the middle of the view, the blue box also.
            render(2.0, 1.9, -90.0);
            int i = 0;
            int j = 0;
            CHECK_TRUE(pixel_of(renderer, 2.0, 0.5, 2.0, 1.9, -sim::kPi / 2, &i, &j));
            CHECK_TRUE(is_green(frame.at(i, j)));
            render(1.9, 2.0, 180.0);
            CHECK_TRUE(pixel_of(renderer, 0.5, 2.0, 1.9, 2.0, sim::kPi, &i, &j));
            CHECK_TRUE(is_red(frame.at(i, j)));
            render(3.0 - 1.4, 2.6, 0.0);
            CHECK_TRUE(pixel_of(renderer, 3.0, 2.6, 3.0 - 1.4, 2.6, 0.0, &i, &j));
            CHECK_TRUE(is_blue(frame.at(i, j)));
            // And the floor falls in none of the classes anywhere.
            render(8.0, 2.0, 90.0);
            for (const Rgb& p : frame.image.pixels) {
                CHECK_FALSE(is_red(p) || is_green(p) || is_blue(p));
            }
        }
    }
}

TEST(CameraRender, IsDeterministicForASeed) {
    sim::CameraRenderConfig config;  // default: texture on
    config.light.noise_sigma_levels = 3.0;
    config.light.gradient = 0.1;
    config.seed = 77;
    sim::CameraRenderer a;
    sim::CameraRenderer b;
    CHECK_TRUE(a.init(world, config, error, sizeof error));
    CHECK_TRUE(b.init(world, config, error, sizeof error));
    static Frame fa;
    static Frame fb;
    for (int k = 0; k < 3; ++k) {
        a.render(1.2, 1.2, -2.0 + 0.1 * k, fa.image.view());
        b.render(1.2, 1.2, -2.0 + 0.1 * k, fb.image.view());
        MEMCMP_EQUAL(fa.image.pixels, fb.image.pixels, sizeof fa.image.pixels);
    }
    // The next frame's noise differs; reseeding restarts it.
    a.render(1.2, 1.2, -2.0, fa.image.view());
    static Frame first;
    a.reseed(77);
    a.render(1.2, 1.2, -2.0, first.image.view());
    b.reseed(77);
    b.render(1.2, 1.2, -2.0, fb.image.view());
    MEMCMP_EQUAL(first.image.pixels, fb.image.pixels, sizeof fb.image.pixels);
    CHECK(std::memcmp(fa.image.pixels, first.image.pixels, sizeof fa.image.pixels) != 0);
    // Another seed: another frame.
    config.seed = 78;
    CHECK_TRUE(b.init(world, config, error, sizeof error));
    b.render(1.2, 1.2, -2.0, fb.image.view());
    CHECK(std::memcmp(first.image.pixels, fb.image.pixels, sizeof fb.image.pixels) != 0);
}

TEST(CameraRender, TheFloorSpeckleIsSlightAndFixedToTheFloor) {
    sim::CameraRenderConfig config = clean_config();
    config.floor_texture_levels = 4.0;
    CHECK_TRUE(renderer.init(world, config, error, sizeof error));
    const double floor_r = sim::material_colour(sim::Material::floor).r;
    bool varied = false;
    for (double x = 7.0; x < 7.5; x += 0.013) {
        const sim::SceneColour c = renderer.scene_colour_at(x, 5.0);
        CHECK(std::fabs(c.r - floor_r) <= 4.0 + 1e-9);
        varied = varied || std::fabs(c.r - floor_r) > 0.5;
    }
    CHECK_TRUE(varied);
}

TEST(CameraRender, RandomIlluminationStaysInTheIssuesRanges) {
    sim::Rng rng(5);
    for (int k = 0; k < 1000; ++k) {
        const sim::Illumination l = sim::random_illumination(&rng);
        CHECK(l.gain >= 0.6 && l.gain <= 1.3);
        CHECK(l.offset_levels >= -20.0 && l.offset_levels <= 20.0);
        CHECK(l.gradient >= 0.0 && l.gradient <= 0.3);
    }
}

// ---- render() against render_reference() ---------------------------------
// render() classifies each row by spans (the columns certainly inside or
// outside each region) and tests only the columns near a boundary pixel by
// pixel; render_reference() tests every pixel. They must agree to the byte,
// and on which pixels were supersampled, for every world, pose and light.

namespace {

// A random room: its corner anywhere within +-50 m (the margins scale with
// the coordinates), boxes and circles of both bases and glass, tapes of both
// colours, and movers (box and circle, one of them glass). Some boxes and
// tapes lie along the axes, so that at headings of a multiple of 90 deg their
// edges run exactly along the pixel rows or columns.
sim::World random_world(sim::Rng* rng) {
    sim::World w;
    const double x0 = -50.0 + 100.0 * rng->uniform();
    const double y0 = -50.0 + 100.0 * rng->uniform();
    const double width = 3.0 + 9.0 * rng->uniform();
    const double depth = 3.0 + 9.0 * rng->uniform();
    w.bounds = sim::Bounds{x0, y0, x0 + width, y0 + depth};
    auto in_room_x = [&] { return x0 - 0.5 + (width + 1.0) * rng->uniform(); };
    auto in_room_y = [&] { return y0 - 0.5 + (depth + 1.0) * rng->uniform(); };
    auto yaw = [&] {
        return rng->chance(0.3) ? 0.5 * sim::kPi * static_cast<double>(rng->below(4)) : sim::kTwoPi * rng->uniform();
    };
    auto attributes = [&] {
        sim::Attributes a;
        a.base = rng->chance(0.5) ? sim::BaseColour::blue : sim::BaseColour::plain;
        a.surface = rng->chance(0.15) ? sim::Surface::glass : sim::Surface::matte;
        return a;
    };
    const int boxes = static_cast<int>(rng->below(12));
    for (int k = 0; k < boxes; ++k) {
        sim::Box b;
        b.cx_m = in_room_x();
        b.cy_m = in_room_y();
        b.sx_m = 0.05 + 1.5 * rng->uniform();
        b.sy_m = 0.05 + 1.5 * rng->uniform();
        b.yaw_rad = yaw();
        b.attributes = attributes();
        w.boxes.push_back(b);
    }
    const int circles = static_cast<int>(rng->below(8));
    for (int k = 0; k < circles; ++k) {
        sim::Circle c;
        c.cx_m = in_room_x();
        c.cy_m = in_room_y();
        c.radius_m = 0.02 + 0.6 * rng->uniform();
        c.attributes = attributes();
        w.circles.push_back(c);
    }
    const int tapes = static_cast<int>(rng->below(6));
    for (int k = 0; k < tapes; ++k) {
        sim::Tape t;
        t.colour = rng->chance(0.5) ? sim::TapeColour::red : sim::TapeColour::green;
        t.x1_m = in_room_x();
        t.y1_m = in_room_y();
        const double along = yaw();
        const double length = 0.3 + 4.0 * rng->uniform();
        t.x2_m = t.x1_m + length * std::cos(along);
        t.y2_m = t.y1_m + length * std::sin(along);
        t.width_m = 0.02 + 0.1 * rng->uniform();
        w.tapes.push_back(t);
    }
    const int movers = static_cast<int>(rng->below(3));
    for (int k = 0; k < movers; ++k) {
        sim::Mover m;
        m.shape = rng->chance(0.5) ? sim::MoverShape::box : sim::MoverShape::circle;
        m.radius_m = 0.1 + 0.4 * rng->uniform();
        m.sx_m = 0.1 + 0.8 * rng->uniform();
        m.sy_m = 0.1 + 0.8 * rng->uniform();
        m.yaw_rad = yaw();
        m.path = {sim::Waypoint{in_room_x(), in_room_y()}, sim::Waypoint{in_room_x(), in_room_y()}};
        m.speed_mps = 1.0;
        m.attributes = attributes();
        w.movers.push_back(m);
    }
    return w;
}

// The lights the comparison runs under: nominal (render()'s tables of
// levels), a uniform light other than nominal (the same tables, another
// factor), and random ones with gradient and noise (the arithmetic per
// pixel); with the speckle on or off and any number of samples.
sim::CameraRenderConfig comparison_config(int variant, sim::Rng* rng) {
    sim::CameraRenderConfig config;
    config.seed = 1000 + rng->below(1000);
    config.samples_per_axis = 1 + static_cast<int>(rng->below(8));
    config.floor_texture_levels = rng->chance(0.8) ? 20.0 * rng->uniform() : 0.0;
    switch (variant % 3) {
        case 0: config.light = sim::nominal_illumination(); break;
        case 1:
            config.light.gain = 0.6 + 0.7 * rng->uniform();
            config.light.offset_levels = -20.0 + 40.0 * rng->uniform();
            break;
        default: config.light = sim::random_illumination(rng); break;
    }
    return config;
}

// A pose in or near the room (up to 1 m beyond its walls), the heading a
// multiple of 45 deg a third of the time.
void random_pose(const sim::World& w, sim::Rng* rng, double* x, double* y, double* h) {
    *x = w.bounds.xmin_m - 1.0 + (w.bounds.xmax_m - w.bounds.xmin_m + 2.0) * rng->uniform();
    *y = w.bounds.ymin_m - 1.0 + (w.bounds.ymax_m - w.bounds.ymin_m + 2.0) * rng->uniform();
    *h = rng->chance(0.33) ? 0.25 * sim::kPi * static_cast<double>(rng->below(8)) - sim::kPi
                           : sim::kTwoPi * rng->uniform() - sim::kPi;
}

// Renders `poses` random poses with both methods from two renderers of the
// same config (so that their noise streams run alike); the movers go to
// random places along the way. Returns the number of edge pixels seen.
// `avx2`: render() with AVX2's four lanes where it has them (where the CPU
// has AVX2: the default) or the baseline's code. `bands`: who draws render()'s
// bands of rows: the calling thread alone, it and the band helper, or the
// helper alone (the tests' back door).
enum class Bands { caller, shared, helper };

bool two_cpus() { return std::thread::hardware_concurrency() >= 2; }

// The band helper's tests: on a single CPU start_band_helper() starts no
// thread (StartsTheBandHelperOnlyAfterInit... checks that), so they say so
// and pass.
bool second_cpu_or_say_so() {
    if (!two_cpus()) {
        UT_PRINT("a single CPU: start_band_helper() starts no thread, nothing to draw beside the caller");
    }
    return two_cpus();
}

// The repository's default lab (tools/worlds/lab.world), loaded.
sim::World lab_file_world() {
    sim::World lab_file;
    sim::WorldError world_error;
    CHECK_TRUE(sim::load_world_file("tools/worlds/lab.world", &lab_file, &world_error));
    return lab_file;
}

uint64_t expect_identical_frames(const sim::World& world, const sim::CameraRenderConfig& config, int poses,
                                 sim::Rng* rng, bool avx2 = true, Bands bands = Bands::caller) {
    char error[128] = {};
    sim::CameraRenderer fast;  // local: their tables are freed before the leak check
    sim::CameraRenderer reference;
    CHECK_TRUE(fast.init(world, config, error, sizeof error));
    CHECK_TRUE(reference.init(world, config, error, sizeof error));
    if (!avx2) {
        fast.use_avx2(false);
    }
    if (bands != Bands::caller) {
        CHECK_TRUE(fast.start_band_helper());
        fast.leave_bands_to_helper(bands == Bands::helper);
    }
    static Frame a;
    static Frame b;
    uint64_t edges = 0;
    for (int p = 0; p < poses; ++p) {
        for (size_t k = 0; k < fast.mover_count(); ++k) {
            const double mx = world.bounds.xmin_m + (world.bounds.xmax_m - world.bounds.xmin_m) * rng->uniform();
            const double my = world.bounds.ymin_m + (world.bounds.ymax_m - world.bounds.ymin_m) * rng->uniform();
            fast.set_mover_position(k, mx, my);
            reference.set_mover_position(k, mx, my);
        }
        double x = 0.0;
        double y = 0.0;
        double h = 0.0;
        random_pose(world, rng, &x, &y, &h);
        std::memset(a.image.pixels, 0, sizeof a.image.pixels);
        std::memset(b.image.pixels, 0xFF, sizeof b.image.pixels);
        fast.render(x, y, h, a.image.view());
        reference.render_reference(x, y, h, b.image.view());
        MEMCMP_EQUAL(b.image.pixels, a.image.pixels, sizeof a.image.pixels);
        CHECK_EQUAL(reference.last_edge_pixels(), fast.last_edge_pixels());
        edges += fast.last_edge_pixels();
    }
    if (bands == Bands::helper) {
        // Every band of every frame without noise was the helper's; frames
        // with noise are drawn by the calling thread alone.
        const uint32_t shared = config.light.noise_sigma_levels > 0.0 ? 0u : static_cast<uint32_t>(poses);
        CHECK_EQUAL(shared * sim::CameraRenderer::kBandCount, fast.helper_bands());
    }
    return edges;
}

}  // namespace

TEST(CameraRender, RendersTheLabFileByteForByteAsThePerPixelReference) {
    const sim::World lab_file = lab_file_world();
    sim::Rng rng(11);
    uint64_t edges = 0;
    for (int variant = 0; variant < 6; ++variant) {
        edges += expect_identical_frames(lab_file, comparison_config(variant, &rng), 30, &rng);
    }
    // And the test file's lab, with its plain box over a tape-free floor.
    for (int variant = 0; variant < 3; ++variant) {
        edges += expect_identical_frames(world, comparison_config(variant, &rng), 30, &rng);
    }
    CHECK(edges > 10000);  // the frames did cross edges: the spans' boundaries were exercised
}

TEST(CameraRender, RendersMovingObstaclesByteForByteAsThePerPixelReference) {
    for (const char* path : {"tools/worlds/scenarios/mover_crossing.world",
                             "tools/worlds/scenarios/mover_doorway.world",
                             "tools/worlds/scenarios/mixed_obstacles.world"}) {
        sim::World file_world;
        sim::WorldError world_error;
        CHECK_TRUE(sim::load_world_file(path, &file_world, &world_error));
        sim::Rng rng(12);
        for (int variant = 0; variant < 3; ++variant) {
            expect_identical_frames(file_world, comparison_config(variant, &rng), 15, &rng);
        }
    }
}

TEST(CameraRender, RendersRandomRoomsByteForByteAsThePerPixelReferenceWithoutAvx2) {
    // The path of a CPU without AVX2, on every CPU.
    sim::Rng rng(14);
    uint64_t edges = 0;
    for (int room = 0; room < 12; ++room) {
        const sim::World w = random_world(&rng);
        edges += expect_identical_frames(w, comparison_config(room, &rng), 12, &rng, false);
    }
    CHECK(edges > 5000);
}

TEST(CameraRender, TakesAvx2sFourLanesWhereTheCpuHasThem) {
#if defined(__x86_64__)
    const bool cpu_has_avx2 = __builtin_cpu_supports("avx2") != 0;
#else
    const bool cpu_has_avx2 = false;  // the lanes are x86-64's
#endif
    CHECK_EQUAL(cpu_has_avx2, renderer.avx2());  // init()'s choice
    CHECK_EQUAL(cpu_has_avx2, renderer.use_avx2(true));
    CHECK_FALSE(renderer.use_avx2(false));
}

TEST(CameraRender, RendersRandomRoomsByteForByteAsThePerPixelReference) {
    sim::Rng rng(13);
    uint64_t edges = 0;
    for (int room = 0; room < 24; ++room) {
        const sim::World w = random_world(&rng);
        edges += expect_identical_frames(w, comparison_config(room, &rng), 12, &rng);
    }
    CHECK(edges > 10000);
}

TEST(CameraRender, DrawsEveryBandAsThePerPixelReferenceWhenTheBandHelperDrawsThemAll) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    sim::Rng rng(15);
    uint64_t edges = 0;
    for (int room = 0; room < 12; ++room) {
        const sim::World w = random_world(&rng);
        edges += expect_identical_frames(w, comparison_config(room, &rng), 12, &rng, true, Bands::helper);
    }
    CHECK(edges > 5000);
}

TEST(CameraRender, RendersTheLabFileByteForByteAsThePerPixelReferenceWithTheBandHelper) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    const sim::World lab_file = lab_file_world();
    sim::Rng rng(16);
    uint64_t edges = 0;
    for (int variant = 0; variant < 6; ++variant) {
        edges += expect_identical_frames(lab_file, comparison_config(variant, &rng), 40, &rng, true, Bands::shared);
    }
    CHECK(edges > 10000);
}

namespace {

// `helped`, with the band helper, and `reference` ready on `w` (in nominal
// light, config's 0: no noise, so the frames are shared with the helper).
void start_helped_and_reference(const sim::World& w, const sim::CameraRenderConfig& config,
                                sim::CameraRenderer* helped, sim::CameraRenderer* reference) {
    char message[128] = {};
    CHECK_TRUE(helped->init(w, config, message, sizeof message));
    CHECK_TRUE(reference->init(w, config, message, sizeof message));
    CHECK_TRUE(helped->start_band_helper());
}

}  // namespace

TEST(CameraRender, CopiesTheHelpersBandsIntoADestinationWhoseRowsAreApartRowByRowAndLeavesTheGapsAlone) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    sim::Rng rng(18);
    const sim::World w = random_world(&rng);
    sim::CameraRenderer helped;
    sim::CameraRenderer reference;
    start_helped_and_reference(w, comparison_config(0, &rng), &helped, &reference);
    helped.leave_bands_to_helper(true);  // every band copied from the helper's buffer
    // Rows 7 pixels apart beyond the frame's width, the gaps marked.
    constexpr int kStride = app::vision::kFrameWidth + 7;
    static Rgb padded[app::vision::kFrameHeight * kStride];
    static Frame expected;
    for (int p = 0; p < 6; ++p) {
        double x = 0.0;
        double y = 0.0;
        double h = 0.0;
        random_pose(w, &rng, &x, &y, &h);
        std::memset(padded, 0x5A, sizeof padded);
        helped.render(x, y, h, app::vision::RgbView{padded, app::vision::kFrameWidth, app::vision::kFrameHeight, kStride});
        reference.render_reference(x, y, h, expected.image.view());
        for (int row = 0; row < app::vision::kFrameHeight; ++row) {
            MEMCMP_EQUAL(&expected.image.pixels[row * app::vision::kFrameWidth], &padded[row * kStride],
                         sizeof(Rgb) * app::vision::kFrameWidth);
            for (int col = app::vision::kFrameWidth; col < kStride; ++col) {
                const Rgb& gap = padded[row * kStride + col];
                CHECK(gap.r == 0x5A && gap.g == 0x5A && gap.b == 0x5A);
            }
        }
    }
    CHECK_EQUAL(6u * sim::CameraRenderer::kBandCount, helped.helper_bands());
}

TEST(CameraRender, DrawsTheBandsItTakesBackFromASlowBandHelperAsThePerPixelReference) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    sim::Rng rng(17);
    const sim::World w = random_world(&rng);
    sim::CameraRenderer slow;
    sim::CameraRenderer reference;
    start_helped_and_reference(w, comparison_config(0, &rng), &slow, &reference);
    // 2 ms between the helper's claim of a band and its drawing: the caller
    // is long done with the frame, and a band it takes back holds an older
    // frame's rows in the helper's buffer (a copy of it would show here).
    slow.delay_helper_bands(2000);
    static Frame a;
    static Frame b;
    for (int p = 0; p < 20; ++p) {
        double x = 0.0;
        double y = 0.0;
        double h = 0.0;
        random_pose(w, &rng, &x, &y, &h);
        slow.render(x, y, h, a.image.view());
        reference.render_reference(x, y, h, b.image.view());
        MEMCMP_EQUAL(b.image.pixels, a.image.pixels, sizeof a.image.pixels);
        CHECK_EQUAL(reference.last_edge_pixels(), slow.last_edge_pixels());
    }
    CHECK(slow.helper_bands_taken_back() > 0);  // the path under test was taken
}

namespace {

// The lab file's frames drawn by `early`, with the band helper, and by
// `reference`, in nominal light (no noise: the frames are shared).
void start_early_and_reference(const sim::World& lab_file, sim::Rng* rng, sim::CameraRenderer* early,
                               sim::CameraRenderer* reference) {
    const sim::CameraRenderConfig config = comparison_config(0, rng);
    char message[128] = {};
    CHECK_TRUE(early->init(lab_file, config, message, sizeof message));
    CHECK_TRUE(reference->init(lab_file, config, message, sizeof message));
    CHECK_TRUE(early->start_band_helper());
}

}  // namespace

TEST(CameraRender, AFrameBegunAndLaterFinishedIsThePerPixelReferencesBytes) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    const sim::World lab_file = lab_file_world();
    sim::Rng rng(19);
    sim::CameraRenderer early;
    sim::CameraRenderer reference;
    start_early_and_reference(lab_file, &rng, &early, &reference);
    static Frame a;
    static Frame b;
    for (int p = 0; p < 20; ++p) {
        double x = 0.0, y = 0.0, h = 0.0;
        random_pose(lab_file, &rng, &x, &y, &h);
        std::memset(a.image.pixels, 0, sizeof a.image.pixels);
        const uint64_t ticket = early.begin_frame(x, y, h, a.image.view());
        CHECK_TRUE(ticket != 0);
        // Half the frames after a pause that lets the helper draw them whole.
        if (p % 2 == 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        CHECK_TRUE(early.finish_frame(ticket));
        CHECK_FALSE(early.finish_frame(ticket));  // finished: no longer open
        reference.render_reference(x, y, h, b.image.view());
        MEMCMP_EQUAL(b.image.pixels, a.image.pixels, sizeof a.image.pixels);
        CHECK_EQUAL(reference.last_edge_pixels(), early.last_edge_pixels());
    }
    CHECK(early.helper_bands() > 0);
}

TEST(CameraRender, AFrameBegunIsLeftUnwrittenWhenTheNextIsBegun) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    const sim::World lab_file = lab_file_world();
    sim::Rng rng(20);
    sim::CameraRenderer early;
    sim::CameraRenderer reference;
    start_early_and_reference(lab_file, &rng, &early, &reference);
    static Frame left;
    static Frame next;
    static Frame b;
    std::memset(left.image.pixels, 0xA5, sizeof left.image.pixels);
    const uint64_t first = early.begin_frame(2.0, 2.0, 0.3, left.image.view());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the helper has drawn it, into its own buffer
    const uint64_t second = early.begin_frame(3.0, 2.5, 1.1, next.image.view());
    CHECK_FALSE(early.finish_frame(first));
    CHECK_TRUE(early.finish_frame(second));
    for (const Rgb& pixel : left.image.pixels) {
        if (pixel.r != 0xA5 || pixel.g != 0xA5 || pixel.b != 0xA5) {
            FAIL("a pixel of the frame left was written");
        }
    }
    reference.render_reference(3.0, 2.5, 1.1, b.image.view());
    MEMCMP_EQUAL(b.image.pixels, next.image.pixels, sizeof next.image.pixels);
}

TEST(CameraRender, AFrameBegunAndRedirectedIsFinishedIntoTheNewBufferAndLeavesTheOldUnwritten) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    const sim::World lab_file = lab_file_world();
    sim::Rng rng(23);
    sim::CameraRenderer early;
    sim::CameraRenderer reference;
    start_early_and_reference(lab_file, &rng, &early, &reference);
    static Frame first_buffer;
    static Frame second_buffer;
    static Frame b;
    std::memset(first_buffer.image.pixels, 0xA5, sizeof first_buffer.image.pixels);
    std::memset(second_buffer.image.pixels, 0xA5, sizeof second_buffer.image.pixels);
    const uint64_t ticket = early.begin_frame(2.5, 1.5, -0.4, first_buffer.image.view());
    CHECK_TRUE(ticket != 0);
    CHECK_FALSE(early.redirect_frame(ticket + 1, second_buffer.image.view()));  // not the open frame
    CHECK_TRUE(early.redirect_frame(ticket, second_buffer.image.view()));
    CHECK_TRUE(early.finish_frame(ticket));
    CHECK_FALSE(early.redirect_frame(ticket, first_buffer.image.view()));  // finished: no longer open
    for (const Rgb& pixel : first_buffer.image.pixels) {
        if (pixel.r != 0xA5 || pixel.g != 0xA5 || pixel.b != 0xA5) {
            FAIL("a pixel of the buffer redirected from was written");
        }
    }
    reference.render_reference(2.5, 1.5, -0.4, b.image.view());
    MEMCMP_EQUAL(b.image.pixels, second_buffer.image.pixels, sizeof second_buffer.image.pixels);
}

TEST(CameraRender, AFrameBegunIsLeftWhenAMoverMoves) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    sim::World file_world;
    sim::WorldError world_error;
    CHECK_TRUE(sim::load_world_file("tools/worlds/scenarios/mover_crossing.world", &file_world, &world_error));
    sim::Rng rng(21);
    const sim::CameraRenderConfig config = comparison_config(0, &rng);
    char message[128] = {};
    sim::CameraRenderer early;
    CHECK_TRUE(early.init(file_world, config, message, sizeof message));
    CHECK_TRUE(early.start_band_helper());
    CHECK(early.mover_count() > 0);
    static Frame a;
    const uint64_t ticket = early.begin_frame(1.0, 1.5, 0.2, a.image.view());
    CHECK_TRUE(ticket != 0);
    early.set_mover_position(0, 2.0, 2.0);  // a frame begun before would show the mover where it was
    CHECK_FALSE(early.finish_frame(ticket));
}

TEST(CameraRender, BeginsNoFrameWithoutTheBandHelperOrWithNoise) {
    static Frame a;
    sim::Rng rng(22);
    sim::CameraRenderConfig config = comparison_config(0, &rng);
    char message[128] = {};
    sim::CameraRenderer alone;
    CHECK_TRUE(alone.init(world, config, message, sizeof message));
    LONGS_EQUAL(0, alone.begin_frame(1.0, 1.0, 0.0, a.image.view()));
    CHECK_FALSE(alone.finish_frame(0));
    if (!second_cpu_or_say_so()) {
        return;
    }
    config.light.noise_sigma_levels = 3.0;
    sim::CameraRenderer noisy;
    CHECK_TRUE(noisy.init(world, config, message, sizeof message));
    CHECK_TRUE(noisy.start_band_helper());
    LONGS_EQUAL(0, noisy.begin_frame(1.0, 1.0, 0.0, a.image.view()));
}

TEST(CameraRender, StartsTheBandHelperOnlyAfterInitAndWhereThereIsASecondCpu) {
    sim::CameraRenderer fresh;
    CHECK_FALSE(fresh.start_band_helper());  // no tables yet
    CHECK_FALSE(fresh.band_helper_running());
    CHECK_EQUAL(two_cpus(), renderer.start_band_helper());
    CHECK_EQUAL(two_cpus(), renderer.band_helper_running());
}

TEST(CameraRender, RunsTheBandHelperOnTheProcessesCpusButTheCallersWhereItHasTwoOrMore) {
    if (!second_cpu_or_say_so()) {
        return;
    }
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    CHECK_EQUAL(0, sched_getaffinity(0, sizeof allowed, &allowed));
    CHECK_TRUE(renderer.start_band_helper());
    const int kept_off = renderer.helper_kept_off_cpu();
    int others = 0;
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
        if (CPU_ISSET(cpu, &allowed) && cpu != kept_off) {
            CHECK_TRUE(renderer.helper_may_run_on(cpu));
            ++others;
        }
    }
    if (CPU_COUNT(&allowed) < 2) {
        // (taskset to one CPU: the two threads take turns on it)
        CHECK_EQUAL(-1, kept_off);
        CHECK_EQUAL(1, others);
        return;
    }
    CHECK_TRUE(CPU_ISSET(kept_off, &allowed));
    CHECK_FALSE(renderer.helper_may_run_on(kept_off));
    CHECK_EQUAL(CPU_COUNT(&allowed) - 1, others);
}

TEST(CameraRender, InitAgainStopsTheBandHelper) {
    if (!two_cpus()) {
        UT_PRINT("a single CPU: no band helper to stop");
        return;
    }
    CHECK_TRUE(renderer.start_band_helper());
    CHECK_TRUE(renderer.init(world, sim::CameraRenderConfig{}, error, sizeof error));
    CHECK_FALSE(renderer.band_helper_running());  // its scratch was sized for the last world's shapes
    CHECK_EQUAL(0u, renderer.helper_bands());
}
