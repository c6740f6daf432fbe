//! \file geometry.hpp
//! The world's obstacles as the simulator's sensors and collision test see
//! them: precomputed primitives (circles; boxes and walls as polygons) in a
//! uniform grid (the broad phase), with exact narrow-phase tests.
//!
//! Built once by init() (allocates); every query afterwards works in the
//! buffers sized then, with no heap.
//!
//! Sonar/IR cone model (issue 3; a 2-D top view):
//! * a sensor sits on its ring at radius R from the robot centre, points
//!   radially outward, and sees a cone (wedge) of half-angle alpha;
//! * the reading is the distance from the transducer to the nearest point of
//!   any obstacle inside the wedge, among obstacles at least as tall as the
//!   sensor's mounting height (a lower one passes under the beam);
//! * a smooth (or glass) surface whose normal at that point is more than
//!   `smooth_max_incidence_rad` from the ray returns no echo (specular
//!   reflection sends the sound away); it does not occlude either, so what
//!   lies behind it may answer instead: a real sonar "reads long" at a mirror;
//! * no occlusion is traced inside the cone: a wide beam's nearest strong
//!   reflector answers first, wherever it is in the beam.
//! Broad phase: the grid gathers the obstacles within the sensors' reach once
//! per firing (bounded by the grid cells in that square), each candidate gets
//! its angular interval as seen from the robot centre, and a sensor tests
//! only candidates whose interval overlaps its wedge (every point of a radial
//! sensor's wedge lies within alpha of its bearing as seen from the centre).
//!
//! Obstacles that move (world.hpp's movers) are primitives too, the last
//! ones, at their current place (set_mover_position()); they stay out of the
//! grid, which holds what never moves, and every query tests them one by
//! one (a scene has a handful).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "world.hpp"

namespace sim {

//! Walls of `bounds` are modelled this tall: "tall" per CONTRACTS 4, above
//! every sensor.
constexpr double kWallHeight_m = 3.0;

struct Primitive {
    enum class Kind : uint8_t { circle, polygon, };
    Kind kind = Kind::circle;
    bool closed = false;    //!< polygon: closed ring (a box) rather than an open chain (a wall)
    bool smooth = false;    //!< sonar-specular: surface smooth or glass
    bool glass = false;     //!< IR and camera see through it
    uint8_t vertex_count = 0;
    double vx[4] = {};      //!< polygon vertices, counter-clockwise for a box
    double vy[4] = {};
    double cx = 0.0, cy = 0.0, radius = 0.0;  //!< the circle itself, or a polygon's bounding circle
    double height_m = 1.0;
};

//! A sensor's mounting, fixed to the part of the robot that carries it.
struct SensorMount {
    double radius_m;       //!< from the robot centre
    double angle_rad;      //!< bearing relative to the carrying part's heading (CCW)
    double height_m;       //!< above the floor
};

struct ConeParams {
    double half_angle_rad;
    double min_range_m;    //!< nearer echoes read as this (the transducer's ring-down blanking)
    double max_range_m;    //!< nothing beyond: no echo
    double smooth_max_incidence_rad;  //!< steeper than this off a smooth surface: no echo
    bool see_through_glass;           //!< IR: glass is transparent
    bool specular_smooth;             //!< sonar: apply the smooth-surface rule
};

//! The trigonometry of a cone's fixed angles, for cast(): worked out once
//! a cone, not once a reading (four library calls of the same constants were
//! a quarter of a reading's work).
struct ConeTrig {
    double tan_half;
    double cos_half;
    double sin_half;
    double cos_incidence_min;  //!< of smooth_max_incidence_rad
};
ConeTrig cone_trig(const ConeParams& cone);

//! Result of a clearance query: the body's distance to the nearest obstacle.
struct Clearance {
    double distance_m;     //!< from the robot centre to the nearest obstacle point (negative inside a box)
    double point_x_m;      //!< that nearest point (valid when found)
    double point_y_m;
    double height_m;       //!< the touching obstacle's height
    bool found;            //!< false: nothing within the query's cap
};

class Geometry {
   public:
    //! Converts the world (walls, boxes, circles) into primitives and bins
    //! them. `reach_m` is the farthest any sensor can see from the robot
    //! centre (sizes the candidate buffers). Allocates.
    void init(const World& world);

    size_t primitive_count() const { return m_primitives.size(); }
    //! The movers, in the world's order: primitive(first_mover() + k) is mover k.
    size_t mover_count() const { return m_primitives.size() - m_first_mover; }
    size_t first_mover() const { return m_first_mover; }
    //! Puts mover k's centre at (x, y) (its shape and yaw as the world gives them).
    void set_mover_position(size_t k, double x_m, double y_m);
    //! The distance from (x, y) to mover k alone (negative inside it), with
    //! the nearest point of it.
    Clearance mover_clearance(size_t k, double x_m, double y_m) const;
    //! Whether mover k surely lies farther than bound_m from (x, y): beyond
    //! its bounding circle by more than a rounding error (its exact distance
    //! then need not be worked out).
    bool mover_surely_beyond(size_t k, double x_m, double y_m, double bound_m) const;
    const Primitive& primitive(size_t i) const { return m_primitives[i]; }

    //! Nearest obstacle to (x, y); exact when it is within `cap_m` of the
    //! point, else found = false.
    Clearance nearest(double x_m, double y_m, double cap_m) const;

    //! nearest()'s search, for NearestMemo: the nearest primitive when it
    //! lies within cap_m (its index, and as nearest() finds it: the first of
    //! the least distance), and a lower bound on the distance of every other
    //! primitive (the second nearest's, or cap_m when that lies beyond).
    struct NearestTwo {
        Clearance nearest;   //!< found: within cap_m
        size_t index;        //!< the nearest primitive, when found
        double others_m;     //!< every other primitive is at least this far
    };
    //! `with_movers` false: the standing primitives alone (the movers left out).
    NearestTwo nearest_two(double x_m, double y_m, double cap_m, bool with_movers = true) const;
    //! Primitive i's distance from (x, y) (negative inside), its nearest point
    //! and height, as nearest() computes them.
    Clearance primitive_clearance(size_t i, double x_m, double y_m) const;

    //! Gathers the obstacles that may lie within `reach_m` of (x, y) for the
    //! following cast() calls (the per-firing broad phase).
    void gather(double x_m, double y_m, double reach_m);

    //! One reading: the sensor on a part whose heading is `part_heading_rad`,
    //! the robot centre at the last gather() point. Returns the range in
    //! metres, or a negative number for "no echo".
    double cast(const SensorMount& mount, double part_heading_rad, const ConeParams& cone) const;
    //! The same with the cone's trigonometry given (cone_trig(cone)).
    double cast(const SensorMount& mount, double part_heading_rad, const ConeParams& cone, const ConeTrig& trig) const;

    size_t candidate_count() const { return m_candidate_count; }

   private:
    struct Candidate {
        uint32_t index;
        double bearing_rad;     //!< of the bounding circle's centre, seen from the robot centre
        double half_width_rad;  //!< its angular half-width (>= pi: all around)
    };
    void add_primitive(const Primitive& p);
    void add_candidate(uint32_t index, double x_m, double y_m, double reach_m);
    void cell_range(double x0, double y0, double x1, double y1, int* i0, int* j0, int* i1, int* j1) const;
    double primitive_distance(const Primitive& p, double x, double y, double* qx, double* qy) const;
    //! The search of nearest() and nearest_two(): `consider(index)` for each
    //! mover, then for each primitive listed in the grid's rings of cells
    //! round (x, y), outward, until everything unsearched lies beyond
    //! `bound()` (the distance past which no primitive can change the answer)
    //! or beyond cap_m.
    template <typename Consider, typename Bound>
    void search_rings(double x_m, double y_m, double cap_m, Consider consider, Bound bound,
                      bool with_movers = true) const;

    std::vector<Primitive> m_primitives;
    size_t m_first_mover = 0;
    std::vector<Primitive> m_mover_shapes;  //!< each mover's primitive centred on (0, 0)
    // Uniform grid, compressed rows: cell c holds m_items[m_cell_start[c] .. m_cell_start[c+1]).
    double m_origin_x = 0.0, m_origin_y = 0.0, m_cell_m = 0.5;
    int m_nx = 1, m_ny = 1;
    std::vector<uint32_t> m_cell_start;
    std::vector<uint32_t> m_items;
    // Broad-phase scratch, sized at init.
    mutable std::vector<uint32_t> m_stamp;
    mutable uint32_t m_stamp_value = 0;
    std::vector<Candidate> m_candidates;
    size_t m_candidate_count = 0;
    double m_gather_x = 0.0, m_gather_y = 0.0;
};

//! Geometry::nearest() for a point that moves a little at a time through a
//! world that stands still (the robot's centre, every 1 ms step): the same
//! answer, with a search only now and then. Each search (nearest_two(),
//! kLookahead_m beyond the cap) leaves the nearest primitive, if any within
//! its reach, and a bound that every other primitive lies beyond. A later
//! point at distance delta from the searched one has every other primitive
//! at least that bound less delta away (the triangle inequality); when the
//! remembered primitive is nearer than that, it is the nearest, the only
//! one at its distance, and its distance, point and height are nearest()'s
//! answer (nothing found when it lies beyond the cap); with none remembered,
//! nothing lies within the cap while the bound less delta exceeds it. What a
//! search finds beyond the cap is reported as nothing found, as the search
//! within the cap reports it. At 1 m/s a step moves 1 mm, so one search
//! answers up to 250 of them far from everything, and near a wall as long
//! as the wall stays the nearest by a margin. forget() when the world
//! changes (a mover moves).
class NearestMemo {
   public:
    static constexpr double kLookahead_m = 0.25;
    void forget() { m_valid = false; }
    Clearance nearest(const Geometry& geometry, double x_m, double y_m, double cap_m);
    //! The same question of the standing primitives alone (the movers left
    //! out), which never move: no forget() for a mover's move.
    Clearance nearest_standing(const Geometry& geometry, double x_m, double y_m, double cap_m);
    size_t searches() const { return m_searches; }

   private:
    Clearance answer(const Geometry& geometry, double x_m, double y_m, double cap_m, bool with_movers);
    bool m_valid = false;
    double m_x_m = 0.0, m_y_m = 0.0;  //!< the last point searched
    bool m_has_nearest = false;       //!< a primitive within the search's reach
    size_t m_nearest = 0;             //!< ... its index
    double m_others_m = 0.0;          //!< every other primitive at least this far from the point
    size_t m_searches = 0;
};

//! Geometry::nearest() in a world with movers, with its standing primitives
//! through `standing` (a NearestMemo asked nearest_standing() alone): the
//! movers as nearest() takes them, first and in their order, so that the
//! first of the least distance wins a tie, then the standing nearest
//! within the cap. The same distance and found; the nearest point and
//! height when found (nearest() leaves them unspecified otherwise).
Clearance nearest_with_movers(const Geometry& geometry, NearestMemo* standing, double x_m, double y_m, double cap_m);

}  // namespace sim
