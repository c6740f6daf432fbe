//! \file world.hpp
//! World files, format v1 (CONTRACTS.md section 4): the room, its floor tapes
//! and obstacles, the robot's start pose and its goal; and the project's
//! addition (CONTRACTS.md section 6, README "World files"), obstacles that
//! move:
//!
//!     mover circle R path X1 Y1 X2 Y2 [X Y ...] speed=V [mode=bounce|loop|once] [delay=S] [ATTR...]
//!     mover box SX SY [YAW] path X1 Y1 X2 Y2 [X Y ...] speed=V [mode=bounce|loop|once] [delay=S] [ATTR...]
//!
//! The shape's centre starts on the first waypoint, waits there `delay`
//! seconds (default 0), then travels the waypoints' polyline at the constant
//! `speed` (0 < V <= 2 m/s): back and forth (`bounce`, the default), round
//! the closed polygon (`loop`), or once to the last waypoint, where it
//! stays (`once`). A box keeps its yaw (it translates). The
//! attributes are the static items' (height, base, surface), with their
//! meaning for the sonar and the camera. The motion itself is mover.hpp's.
//!
//! Parsed once at start-up, so the World may allocate (std::vector); nothing
//! of the simulation's hot path touches it afterwards (RobotSim copies what it
//! needs into its own precomputed geometry at init).
//!
//! Every malformed line is an error "FILE:LINE: what is wrong"; a missing
//! header, bounds or start names the last line of the file (or line 1 of an
//! empty file), where the reader would have expected it at the latest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sim {

enum class TapeColour : uint8_t { red, green, };
enum class BaseColour : uint8_t { plain, blue, };
//! What a surface does to the sensors (CONTRACTS 4): glass is invisible to
//! the camera; smooth (and glass, which is acoustically just as hard and
//! smooth) gives no sonar echo when met at a steep angle.
enum class Surface : uint8_t { matte, smooth, glass, };

struct Attributes {
    double height_m = 1.0;  //!< the obstacle's top above the floor; > 0
    BaseColour base = BaseColour::plain;
    Surface surface = Surface::matte;
};

struct Bounds {
    double xmin_m = 0.0;
    double ymin_m = 0.0;
    double xmax_m = 0.0;
    double ymax_m = 0.0;
};

struct Tape {
    TapeColour colour = TapeColour::red;
    double x1_m = 0.0, y1_m = 0.0, x2_m = 0.0, y2_m = 0.0;  //!< the centre line's ends
    double width_m = 0.05;
};

//! A rectangle; grid files become boxes too (merged runs of dark pixels).
struct Box {
    double cx_m = 0.0, cy_m = 0.0;  //!< centre
    double sx_m = 0.0, sy_m = 0.0;  //!< full size along its own x and y
    double yaw_rad = 0.0;           //!< CCW from the world's +x
    Attributes attributes;
};

struct Circle {
    double cx_m = 0.0, cy_m = 0.0;
    double radius_m = 0.0;
    Attributes attributes;
};

enum class MoverShape : uint8_t { circle, box, };
//! bounce: to the last waypoint and back the same way, over and over; loop:
//! from the last waypoint straight on to the first, round and round; once:
//! to the last waypoint, and it stays there (a door that opens, a cart
//! pushed out of the way).
enum class MoverMode : uint8_t { bounce, loop, once, };

struct Waypoint {
    double x_m = 0.0;
    double y_m = 0.0;
};

//! An obstacle that moves (the project's world item; see the file comment).
struct Mover {
    MoverShape shape = MoverShape::circle;
    double radius_m = 0.0;           //!< circle
    double sx_m = 0.0, sy_m = 0.0;   //!< box: full size along its own x and y
    double yaw_rad = 0.0;            //!< box: CCW from the world's +x, fixed while it moves
    std::vector<Waypoint> path;      //!< the centre's way: at least two points, no two consecutive alike
    double speed_mps = 0.0;          //!< along the path, constant; 0 < speed <= kMaxMoverSpeed_mps
    MoverMode mode = MoverMode::bounce;
    double delay_s = 0.0;            //!< waits on the first waypoint this long before it sets off
    Attributes attributes;
    int line = 0;                    //!< the file line it came from (messages)
};

//! Faster than a brisk walk is beyond what the scenarios need, and keeps a
//! mover's 1 ms step (2 mm) within the bump panels' 2 mm travel.
constexpr double kMaxMoverSpeed_mps = 2.0;

struct WorldPose {
    double x_m = 0.0;
    double y_m = 0.0;
    double theta_rad = 0.0;  //!< CCW from +x (files give degrees)
};

struct World {
    Bounds bounds;                //!< the room's walls: tall and matte
    std::vector<Tape> tapes;
    std::vector<Box> boxes;       //!< the file's boxes, then every grid's rectangles
    std::vector<Circle> circles;
    std::vector<Mover> movers;    //!< the project's moving obstacles, in file order
    WorldPose start;
    bool has_goal = false;
    double goal_x_m = 0.0;
    double goal_y_m = 0.0;
};

//! The first error found; `message` is "FILE:LINE: what is wrong".
struct WorldError {
    char message[512];
    int line;  //!< 1-based; 0 when the file could not be read at all
};

//! Parses a whole world file held in memory. `file_name` is used only in
//! error messages; `base_dir` is where `grid` image paths are resolved from
//! (the world file's directory; nullptr or "" means the current directory).
//! \return true and a complete *out, or false and *error filled in.
bool parse_world_text(const char* file_name, const char* text, size_t length, const char* base_dir, World* out,
                      WorldError* error);

//! Reads and parses a world file; grid images are resolved relative to its
//! directory.
bool load_world_file(const char* path, World* out, WorldError* error);

}  // namespace sim
