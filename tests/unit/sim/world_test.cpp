// World files v1 (CONTRACTS.md section 4): every item, every attribute, the
// grid images, and every error "FILE:LINE: what is wrong".
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "sim/world.hpp"

namespace {

constexpr double kTol = 1e-9;
constexpr double kPi = 3.14159265358979323846;

// A valid prologue so an item under test is parsed in a complete file.
const std::string kHead = "world v1\nbounds 0 0 6 6\nstart 1 1 90\n";

bool parse(const std::string& text, sim::World* world, sim::WorldError* error, const char* base_dir = nullptr) {
    return sim::parse_world_text("t.world", text.c_str(), text.size(), base_dir, world, error);
}

struct TempDir {
    char path[64];
    TempDir() {
        std::snprintf(path, sizeof path, "/tmp/b21r_world_test_XXXXXX");
        if (mkdtemp(path) == nullptr) {
            path[0] = '\0';
        }
    }
    ~TempDir() {
        const std::string command = std::string("rm -rf '") + path + "'";
        if (std::system(command.c_str()) != 0) {
            std::fprintf(stderr, "could not remove %s\n", path);
        }
    }
    std::string write(const char* name, const std::string& bytes) const {
        const std::string file = std::string(path) + "/" + name;
        std::FILE* f = std::fopen(file.c_str(), "wb");
        if (f != nullptr) {
            std::fwrite(bytes.data(), 1, bytes.size(), f);
            std::fclose(f);
        }
        return file;
    }
};

}  // namespace

TEST_GROUP(WorldFile){};

TEST(WorldFile, ParsesAMinimalWorldWithBoundsStartAndGoal) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse("world v1\nbounds -1 -2 5 6\nstart 1 2 90\ngoal 3 4\n", &w, &e));
    DOUBLES_EQUAL(-1.0, w.bounds.xmin_m, kTol);
    DOUBLES_EQUAL(-2.0, w.bounds.ymin_m, kTol);
    DOUBLES_EQUAL(5.0, w.bounds.xmax_m, kTol);
    DOUBLES_EQUAL(6.0, w.bounds.ymax_m, kTol);
    DOUBLES_EQUAL(1.0, w.start.x_m, kTol);
    DOUBLES_EQUAL(2.0, w.start.y_m, kTol);
    DOUBLES_EQUAL(kPi / 2, w.start.theta_rad, kTol);  // the file's degrees become radians
    CHECK_TRUE(w.has_goal);
    DOUBLES_EQUAL(3.0, w.goal_x_m, kTol);
    DOUBLES_EQUAL(4.0, w.goal_y_m, kTol);
}

TEST(WorldFile, TreatsTheGoalAsOptional) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse(kHead, &w, &e));
    CHECK_FALSE(w.has_goal);
}

TEST(WorldFile, IgnoresCommentsBlankLinesAndCarriageReturns) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse("# a room\n\nworld v1   # header\r\n  bounds 0 0 6 6\r\n\t\nstart 1 1 0 # here\n", &w, &e));
    DOUBLES_EQUAL(6.0, w.bounds.xmax_m, kTol);
}

TEST(WorldFile, ReadsATapeWithTheDefaultWidth) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse(kHead + "tape red 1 1 4 1\n", &w, &e));
    LONGS_EQUAL(1, w.tapes.size());
    CHECK(w.tapes[0].colour == sim::TapeColour::red);
    DOUBLES_EQUAL(4.0, w.tapes[0].x2_m, kTol);
    DOUBLES_EQUAL(0.05, w.tapes[0].width_m, kTol);
}

TEST(WorldFile, ReadsAGreenTapeWithAnExplicitWidth) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse(kHead + "tape green 1 1 1 4 0.1\n", &w, &e));
    CHECK(w.tapes[0].colour == sim::TapeColour::green);
    DOUBLES_EQUAL(0.1, w.tapes[0].width_m, kTol);
}

TEST(WorldFile, ReadsABoxWithDefaultsForYawAndAttributes) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse(kHead + "box 3 3 0.5 1.0\n", &w, &e));
    LONGS_EQUAL(1, w.boxes.size());
    const sim::Box& b = w.boxes[0];
    DOUBLES_EQUAL(3.0, b.cx_m, kTol);
    DOUBLES_EQUAL(0.5, b.sx_m, kTol);
    DOUBLES_EQUAL(1.0, b.sy_m, kTol);
    DOUBLES_EQUAL(0.0, b.yaw_rad, kTol);
    DOUBLES_EQUAL(1.0, b.attributes.height_m, kTol);
    CHECK(b.attributes.base == sim::BaseColour::plain);
    CHECK(b.attributes.surface == sim::Surface::matte);
}

TEST(WorldFile, ReadsABoxYawInDegreesAndItsAttributes) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse(kHead + "box 3 3 0.5 1.0 45 height=0.2 base=blue surface=smooth\n", &w, &e));
    const sim::Box& b = w.boxes[0];
    DOUBLES_EQUAL(kPi / 4, b.yaw_rad, kTol);
    DOUBLES_EQUAL(0.2, b.attributes.height_m, kTol);
    CHECK(b.attributes.base == sim::BaseColour::blue);
    CHECK(b.attributes.surface == sim::Surface::smooth);
}

TEST(WorldFile, ReadsAttributesRightAfterTheSizeWithoutAYaw) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse(kHead + "box 3 3 0.5 1.0 surface=glass\n", &w, &e));
    DOUBLES_EQUAL(0.0, w.boxes[0].yaw_rad, kTol);
    CHECK(w.boxes[0].attributes.surface == sim::Surface::glass);
}

TEST(WorldFile, ReadsACircleWithAttributes) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse(kHead + "circle 2 3 0.25 height=0.5 base=plain surface=matte\n", &w, &e));
    LONGS_EQUAL(1, w.circles.size());
    DOUBLES_EQUAL(2.0, w.circles[0].cx_m, kTol);
    DOUBLES_EQUAL(0.25, w.circles[0].radius_m, kTol);
    DOUBLES_EQUAL(0.5, w.circles[0].attributes.height_m, kTol);
}

TEST(WorldFile, ReadsAMovingCircleWithItsPathSpeedAndDefaults) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE_TEXT(parse(kHead + "mover circle 0.3 path 1 2 4 2 speed=0.5\n", &w, &e), e.message);
    LONGS_EQUAL(1, w.movers.size());
    const sim::Mover& m = w.movers[0];
    CHECK(m.shape == sim::MoverShape::circle);
    DOUBLES_EQUAL(0.3, m.radius_m, kTol);
    LONGS_EQUAL(2, m.path.size());
    DOUBLES_EQUAL(1.0, m.path[0].x_m, kTol);
    DOUBLES_EQUAL(2.0, m.path[0].y_m, kTol);
    DOUBLES_EQUAL(4.0, m.path[1].x_m, kTol);
    DOUBLES_EQUAL(0.5, m.speed_mps, kTol);
    CHECK(m.mode == sim::MoverMode::bounce);
    DOUBLES_EQUAL(0.0, m.delay_s, kTol);
    DOUBLES_EQUAL(1.0, m.attributes.height_m, kTol);
    CHECK(m.attributes.base == sim::BaseColour::plain);
    LONGS_EQUAL(4, m.line);
    CHECK_TRUE(w.circles.empty());  // a mover is not a static circle
}

TEST(WorldFile, ReadsAMovingBoxWithYawModeDelayAndTheStaticItemsAttributes) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE_TEXT(parse(kHead + "mover box 0.4 0.6 30 path 1 1 5 1 5 5 speed=1.2 mode=loop delay=2.5 "
                                  "height=0.2 base=blue surface=smooth\n",
                          &w, &e),
                    e.message);
    const sim::Mover& m = w.movers[0];
    CHECK(m.shape == sim::MoverShape::box);
    DOUBLES_EQUAL(0.4, m.sx_m, kTol);
    DOUBLES_EQUAL(0.6, m.sy_m, kTol);
    DOUBLES_EQUAL(kPi / 6, m.yaw_rad, kTol);
    LONGS_EQUAL(3, m.path.size());
    DOUBLES_EQUAL(5.0, m.path[2].y_m, kTol);
    CHECK(m.mode == sim::MoverMode::loop);
    DOUBLES_EQUAL(2.5, m.delay_s, kTol);
    DOUBLES_EQUAL(0.2, m.attributes.height_m, kTol);
    CHECK(m.attributes.base == sim::BaseColour::blue);
    CHECK(m.attributes.surface == sim::Surface::smooth);
}

TEST(WorldFile, ReadsAMovingBoxWithoutAYawAndAttributesInAnyOrder) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE_TEXT(parse(kHead + "mover box 0.4 0.6 path 1 1 2 2 base=blue speed=2 mode=bounce\n", &w, &e), e.message);
    DOUBLES_EQUAL(0.0, w.movers[0].yaw_rad, kTol);
    DOUBLES_EQUAL(2.0, w.movers[0].speed_mps, kTol);  // the limit itself is allowed
    CHECK(w.movers[0].mode == sim::MoverMode::bounce);
    CHECK_TRUE_TEXT(parse(kHead + "mover circle 0.2 path 1 1 2 2 speed=1 mode=once\n", &w, &e), e.message);
    CHECK(w.movers[0].mode == sim::MoverMode::once);
}

TEST(WorldFile, TheMoversOwnAttributesAreUnknownToTheStaticItems) {
    sim::World w;
    sim::WorldError e;
    CHECK_FALSE(parse(kHead + "circle 2 2 0.3 speed=1\n", &w, &e));
    STRCMP_CONTAINS("t.world:4: unknown attribute 'speed' (height, base or surface)", e.message);
    CHECK_FALSE(parse(kHead + "box 2 2 1 1 mode=loop\n", &w, &e));
    STRCMP_CONTAINS("unknown attribute 'mode'", e.message);
}

TEST(WorldFile, AcceptsItemsInAnyOrderAfterTheHeader) {
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE(parse("world v1\ngoal 5 5\nbox 2 2 1 1\nstart 1 1 0\nbounds 0 0 6 6\n", &w, &e));
    LONGS_EQUAL(1, w.boxes.size());
}

// ---- errors: one row per malformed line; each names the line ----------------------

namespace {
struct ErrorCase {
    const char* body;      // appended to kHead (line 4 on), or a whole file when whole is true
    int line;              // the line the error must name
    const char* fragment;  // a piece of the message that says what is wrong
    bool whole;
};

const ErrorCase kErrorCases[] = {
    {"frobnicate 1 2\n", 4, "unknown keyword 'frobnicate'", false},
    {"box 1 2 3\n", 4, "missing number", false},
    {"box 1 2 3 4 5 6\n", 4, "extra number '6'", false},
    {"box 1 2 x 4\n", 4, "bad number 'x'", false},
    {"box 1 2 0 4\n", 4, "box size", false},
    {"box 1 2 1 -4\n", 4, "box size", false},
    {"box 1 2 1 1 0 height=0\n", 4, "height=0 out of range", false},
    {"box 1 2 1 1 0 height=-1\n", 4, "height=-1 out of range", false},
    {"box 1 2 1 1 0 height=tall\n", 4, "height=tall: not a number", false},
    {"box 1 2 1 1 0 colour=red\n", 4, "unknown attribute 'colour'", false},
    {"box 1 2 1 1 0 base=red\n", 4, "base=red: unknown value", false},
    {"box 1 2 1 1 0 surface=shiny\n", 4, "surface=shiny: unknown value", false},
    {"box 1 2 1 1 0 height=1 height=2\n", 4, "given twice", false},
    {"box 1 2 1 1 height=1 7\n", 4, "number '7' after the attributes", false},
    {"box 1 2 1 1 0 wobbly\n", 4, "unexpected 'wobbly'", false},
    {"box 1 2 1 1 0x10\n", 4, "bad number '0x10'", false},
    {"box 1 2 1 1 nan\n", 4, "bad number 'nan'", false},
    {"box 1 2 1 inf\n", 4, "bad number 'inf'", false},
    {"circle 1 2\n", 4, "missing number", false},
    {"circle 1 2 3 4\n", 4, "extra number '4'", false},
    {"circle 1 2 0\n", 4, "circle radius", false},
    {"tape blue 1 1 2 2\n", 4, "unknown tape colour 'blue'", false},
    {"tape\n", 4, "missing colour", false},
    {"tape red 1 1 2\n", 4, "missing number", false},
    {"tape red 1 1 2 2 0.05 9\n", 4, "extra number '9'", false},
    {"tape red 1 1 2 2 0\n", 4, "tape width", false},
    {"tape red 1 1 1 1\n", 4, "zero length", false},
    {"tape red 1 1 2 2 height=1\n", 4, "unexpected 'height=1'", false},
    {"grid\n", 4, "missing image file", false},
    {"grid m.pgm 0.05 0\n", 4, "missing number", false},
    {"grid m.pgm 0 0 0\n", 4, "grid resolution", false},
    {"grid /nonexistent/m.pgm 0.05 0 0\n", 4, "cannot read", false},
    {"start 1 1 0\n", 4, "duplicate start (first on line 3)", false},
    {"bounds 0 0 1 1\n", 4, "duplicate bounds (first on line 2)", false},
    {"goal 2 2\ngoal 3 3\n", 5, "duplicate goal (first on line 4)", false},
    {"goal 2\n", 4, "missing number", false},
    {"goal 2 2 2\n", 4, "extra number", false},
    {"goal 9 9\n", 4, "goal (9, 9) is outside the bounds", false},
    {"world v1\n", 4, "duplicate header", false},
    {"bounds 0 0 6 6\nworld v1\nstart 1 1 0\n", 1, "missing header", true},
    {"world v2\nbounds 0 0 6 6\nstart 1 1 0\n", 1, "unsupported world format 'v2'", true},
    {"world\nbounds 0 0 6 6\nstart 1 1 0\n", 1, "the header is 'world v1'", true},
    {"world v1\nstart 1 1 0\n# no bounds\n", 3, "missing bounds", true},
    {"world v1\nbounds 0 0 6 6\n", 2, "missing start", true},
    {"# nothing\n", 1, "missing header", true},
    {"", 1, "missing header", true},
    {"world v1\nbounds 6 0 0 6\nstart 1 1 0\n", 2, "empty bounds", true},
    {"world v1\nbounds 0 0 6 6\nstart 7 1 0\n", 3, "start (7, 1) is outside the bounds", true},
    {"world v1\nbounds 0 0 6 6 7\nstart 1 1 0\n", 2, "extra number '7'", true},
    {"world v1\nbounds 0 0 6 6\nstart 1 1\n", 3, "missing number", true},
    {"world v1\nbounds 0 0 6 6\nstart 1 1 0 surface=glass\n", 3, "unexpected 'surface=glass'", true},
    // Movers (the project's addition).
    {"mover\n", 4, "missing shape", false},
    {"mover disc 0.3 path 1 1 2 2 speed=1\n", 4, "unknown mover shape 'disc'", false},
    {"mover circle 0.3 1 1 2 2 speed=1\n", 4, "missing 'path'", false},
    {"mover circle path 1 1 2 2 speed=1\n", 4, "missing number", false},
    {"mover circle 0.3 0.4 path 1 1 2 2 speed=1\n", 4, "extra number '0.4'", false},
    {"mover circle 0 path 1 1 2 2 speed=1\n", 4, "mover radius 0 out of range", false},
    {"mover circle r path 1 1 2 2 speed=1\n", 4, "bad number 'r'", false},
    {"mover box 0.4 path 1 1 2 2 speed=1\n", 4, "missing number", false},
    {"mover box 0.4 -1 path 1 1 2 2 speed=1\n", 4, "mover box size", false},
    {"mover box 0.4 0.4 0 9 path 1 1 2 2 speed=1\n", 4, "extra number '9'", false},
    {"mover circle 0.3 height=1 path 1 1 2 2 speed=1\n", 4, "unexpected 'height=1'", false},
    {"mover circle 0.3 path 1 1 speed=1\n", 4, "missing number: 2 given, 4 needed", false},
    {"mover circle 0.3 path 1 1 2 speed=1\n", 4, "missing number: 3 given", false},
    {"mover circle 0.3 path 1 1 2 2 3 speed=1\n", 4, "path: 5 numbers, not X Y pairs", false},
    {"mover circle 0.3 path 1 1 2 x speed=1\n", 4, "bad number 'x'", false},
    {"mover circle 0.3 path 1 1 2 2\n", 4, "missing speed=V", false},
    {"mover circle 0.3 path 1 1 2 2 height=1\n", 4, "missing speed=V", false},
    {"mover circle 0.3 path 1 1 2 2 speed=0\n", 4, "speed=0 out of range (0 < speed <= 2 m/s)", false},
    {"mover circle 0.3 path 1 1 2 2 speed=-1\n", 4, "speed=-1 out of range", false},
    {"mover circle 0.3 path 1 1 2 2 speed=2.5\n", 4, "speed=2.5 out of range", false},
    {"mover circle 0.3 path 1 1 2 2 speed=fast\n", 4, "speed=fast: not a number", false},
    {"mover circle 0.3 path 1 1 2 2 speed=1 speed=2\n", 4, "given twice", false},
    {"mover circle 0.3 path 1 1 2 2 speed=1 mode=pingpong\n", 4, "mode=pingpong: unknown value", false},
    {"mover circle 0.3 path 1 1 2 2 speed=1 delay=-1\n", 4, "delay=-1 out of range", false},
    {"mover circle 0.3 path 1 1 2 2 speed=1 delay=soon\n", 4, "delay=soon: not a number", false},
    {"mover circle 0.3 path 1 1 2 2 speed=1 colour=red\n", 4,
     "unknown attribute 'colour' (height, base, surface, speed, mode or delay)", false},
    {"mover circle 0.3 path 1 1 2 2 speed=1 height=0\n", 4, "height=0 out of range", false},
    {"mover circle 0.3 path 1 1 2 2 speed=1 4\n", 4, "number '4' after the attributes", false},
    {"mover circle 0.3 path 1 1 1 1 speed=1\n", 4, "waypoints 1 and 2 are the same point", false},
    {"mover circle 0.3 path 1 1 2 2 3 1 1 1 speed=1 mode=loop\n", 4, "the last waypoint repeats the first",
     false},
    {"mover circle 0.3 path 1 1 7 1 speed=1\n", 4, "mover waypoint (7, 1) is outside the bounds", false},
};
}  // namespace

TEST(WorldFile, RejectsEveryMalformedLineNamingTheFileTheLineAndTheFault) {
    for (const ErrorCase& c : kErrorCases) {
        sim::World w;
        sim::WorldError e;
        const std::string text = c.whole ? std::string(c.body) : kHead + c.body;
        const bool ok = parse(text, &w, &e);
        const std::string context = std::string("input: ") + c.body + " message: " + e.message;
        CHECK_FALSE_TEXT(ok, context.c_str());
        LONGS_EQUAL_TEXT(c.line, e.line, context.c_str());
        const std::string prefix = "t.world:" + std::to_string(c.line) + ": ";
        CHECK_TEXT(std::string(e.message).rfind(prefix, 0) == 0, context.c_str());
        CHECK_TEXT(std::string(e.message).find(c.fragment) != std::string::npos, context.c_str());
    }
}

TEST(WorldFile, RejectsABoxWithAMissingSizeNamingTheLine) {
    sim::World w;
    sim::WorldError e;
    CHECK_FALSE(parse(kHead + "# a comment\nbox 2 2 1\n", &w, &e));
    STRCMP_CONTAINS("t.world:5: missing number", e.message);
}

// ---- grid images ---------------------------------------------------------------

TEST(WorldFile, MergesAnAsciiPgmsDarkPixelsIntoRectanglesAtTheMapServerOrigin) {
    TempDir dir;
    // 4 x 3 image, top row first. Dark: a 2x2 block at the top right, one pixel
    // bottom left. With resolution 0.5 and origin (1, 2), the bottom-left
    // pixel covers x 1..1.5, y 2..2.5.
    dir.write("m.pgm", "P2\n# comment\n4 3\n255\n255 255 0 0\n255 255 0 10\n127 128 255 255\n");
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE_TEXT(parse(kHead + "grid m.pgm 0.5 1 2 height=0.3\n", &w, &e, dir.path), e.message);
    LONGS_EQUAL(2, w.boxes.size());
    // The 2x2 block: columns 2..3, rows 0..1 -> x 2..3, y 2.5..3.5.
    const sim::Box* block = w.boxes[0].sx_m > 0.6 ? &w.boxes[0] : &w.boxes[1];
    const sim::Box* pixel = block == &w.boxes[0] ? &w.boxes[1] : &w.boxes[0];
    DOUBLES_EQUAL(2.5, block->cx_m, kTol);
    DOUBLES_EQUAL(3.0, block->cy_m, kTol);
    DOUBLES_EQUAL(1.0, block->sx_m, kTol);
    DOUBLES_EQUAL(1.0, block->sy_m, kTol);
    DOUBLES_EQUAL(0.3, block->attributes.height_m, kTol);
    DOUBLES_EQUAL(1.25, pixel->cx_m, kTol);  // 127 is dark, 128 is not
    DOUBLES_EQUAL(2.25, pixel->cy_m, kTol);
    DOUBLES_EQUAL(0.5, pixel->sx_m, kTol);
}

TEST(WorldFile, ReadsABinaryPgmAndMergesAFullDarkImageIntoOneRectangle) {
    TempDir dir;
    std::string pgm = "P5 10 20 255\n";
    pgm.append(200, '\0');
    dir.write("solid.pgm", pgm);
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE_TEXT(parse(kHead + "grid solid.pgm 0.1 0 0\n", &w, &e, dir.path), e.message);
    LONGS_EQUAL(1, w.boxes.size());
    DOUBLES_EQUAL(0.5, w.boxes[0].cx_m, kTol);
    DOUBLES_EQUAL(1.0, w.boxes[0].cy_m, kTol);
    DOUBLES_EQUAL(1.0, w.boxes[0].sx_m, kTol);
    DOUBLES_EQUAL(2.0, w.boxes[0].sy_m, kTol);
}

TEST(WorldFile, ScalesTheDarkThresholdToA16BitPgm) {
    TempDir dir;
    // maxval 65535: 0x7FFF is dark (below half), 0x8100 is not.
    std::string pgm = "P5 2 1 65535\n";
    pgm += std::string("\x7F\xFF\x81\x00", 4);
    dir.write("deep.pgm", pgm);
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE_TEXT(parse(kHead + "grid deep.pgm 1 0 0\n", &w, &e, dir.path), e.message);
    LONGS_EQUAL(1, w.boxes.size());
    DOUBLES_EQUAL(0.5, w.boxes[0].cx_m, kTol);
}

TEST(WorldFile, RejectsATruncatedPgmNamingTheGridLine) {
    TempDir dir;
    dir.write("short.pgm", "P5 10 10 255\nabc");
    sim::World w;
    sim::WorldError e;
    CHECK_FALSE(parse(kHead + "grid short.pgm 0.1 0 0\n", &w, &e, dir.path));
    STRCMP_CONTAINS("t.world:4: grid short.pgm: PGM raster is shorter", e.message);
}

TEST(WorldFile, RejectsAFileThatIsNotAPgm) {
    TempDir dir;
    dir.write("x.pgm", "P6 1 1 255\n\1\2\3");
    sim::World w;
    sim::WorldError e;
    CHECK_FALSE(parse(kHead + "grid x.pgm 0.1 0 0\n", &w, &e, dir.path));
    STRCMP_CONTAINS("t.world:4: grid x.pgm: not a PGM image", e.message);
}

TEST(WorldFile, LoadsAFileAndResolvesItsGridRelativeToItsDirectory) {
    TempDir dir;
    dir.write("m.pgm", "P2 1 1 255 0\n");
    const std::string path = dir.write("room.world", kHead + "grid m.pgm 1 2 2\n");
    sim::World w;
    sim::WorldError e;
    CHECK_TRUE_TEXT(sim::load_world_file(path.c_str(), &w, &e), e.message);
    LONGS_EQUAL(1, w.boxes.size());
    DOUBLES_EQUAL(2.5, w.boxes[0].cx_m, kTol);
}

TEST(WorldFile, NamesTheFileItCannotRead) {
    sim::World w;
    sim::WorldError e;
    CHECK_FALSE(sim::load_world_file("/nonexistent/room.world", &w, &e));
    STRCMP_CONTAINS("/nonexistent/room.world: cannot read", e.message);
}

TEST(WorldFile, LoadsTheExampleWorldsShippedWithTheProject) {
    const char* files[] = {"tools/worlds/empty.world", "tools/worlds/lab.world"};
    for (const char* f : files) {
        sim::World w;
        sim::WorldError e;
        CHECK_TRUE_TEXT(sim::load_world_file(f, &w, &e), e.message);
        CHECK_TRUE(w.has_goal);
    }
}
