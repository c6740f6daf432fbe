//! \file world.hpp
//! World files, format v1 (CONTRACTS.md section 4): the room, its floor tapes
//! and obstacles, the robot's start pose and its goal.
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
