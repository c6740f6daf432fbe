// Obstacle geometry, broad phase and the exact cone tests: see geometry.hpp.
#include "geometry.hpp"

#include <algorithm>
#include <cmath>

#include "sim_math.hpp"

namespace sim {
namespace {

constexpr double kCell_m = 0.5;  // about two robot radii: a collision query touches 4 cells
// Keeps the grid's memory bounded for huge rooms (1M cells = 4 MB of
// offsets); the cells grow instead.
constexpr long kMaxCells = 1L << 20;

double hypot2(double x, double y) { return std::sqrt(x * x + y * y); }

// Distance from (px, py) to segment a-b; nearest point in (qx, qy).
double segment_distance(double px, double py, double ax, double ay, double bx, double by, double* qx, double* qy) {
    const double dx = bx - ax;
    const double dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
    t = std::min(1.0, std::max(0.0, t));
    *qx = ax + t * dx;
    *qy = ay + t * dy;
    return hypot2(px - *qx, py - *qy);
}

}  // namespace

void Geometry::add_primitive(const Primitive& p) { m_primitives.push_back(p); }

namespace {

Primitive box_primitive(double cx, double cy, double sx, double sy, double yaw, const Attributes& a) {
    Primitive p;
    p.kind = Primitive::Kind::polygon;
    p.closed = true;
    p.vertex_count = 4;
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    const double hx[4] = {-0.5, 0.5, 0.5, -0.5};  // counter-clockwise corners
    const double hy[4] = {-0.5, -0.5, 0.5, 0.5};
    for (int i = 0; i < 4; ++i) {
        const double lx = hx[i] * sx;
        const double ly = hy[i] * sy;
        p.vx[i] = cx + c * lx - s * ly;
        p.vy[i] = cy + s * lx + c * ly;
    }
    p.height_m = a.height_m;
    p.smooth = a.surface != Surface::matte;
    p.glass = a.surface == Surface::glass;
    return p;
}

Primitive circle_primitive(double cx, double cy, double r, const Attributes& a) {
    Primitive p;
    p.kind = Primitive::Kind::circle;
    p.cx = cx;
    p.cy = cy;
    p.radius = r;
    p.height_m = a.height_m;
    p.smooth = a.surface != Surface::matte;
    p.glass = a.surface == Surface::glass;
    return p;
}

// A polygon's bounding circle: about the mean of its vertices.
void bound_polygon(Primitive* p) {
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i < p->vertex_count; ++i) {
        sx += p->vx[i];
        sy += p->vy[i];
    }
    p->cx = sx / p->vertex_count;
    p->cy = sy / p->vertex_count;
    p->radius = 0.0;
    for (int i = 0; i < p->vertex_count; ++i) {
        p->radius = std::max(p->radius, hypot2(p->vx[i] - p->cx, p->vy[i] - p->cy));
    }
}

}  // namespace

void Geometry::set_mover_position(size_t k, double x_m, double y_m) {
    const Primitive& shape = m_mover_shapes[k];
    Primitive& p = m_primitives[m_first_mover + k];
    p.cx = shape.cx + x_m;
    p.cy = shape.cy + y_m;
    for (int i = 0; i < shape.vertex_count; ++i) {
        p.vx[i] = shape.vx[i] + x_m;
        p.vy[i] = shape.vy[i] + y_m;
    }
}

Clearance Geometry::mover_clearance(size_t k, double x_m, double y_m) const {
    const Primitive& p = m_primitives[m_first_mover + k];
    Clearance result{0.0, 0.0, 0.0, p.height_m, true};
    result.distance_m = primitive_distance(p, x_m, y_m, &result.point_x_m, &result.point_y_m);
    return result;
}

void Geometry::init(const World& world) {
    m_primitives.clear();
    const Bounds& b = world.bounds;
    // The room's four walls: open segments, tall and matte.
    const double wx[5] = {b.xmin_m, b.xmax_m, b.xmax_m, b.xmin_m, b.xmin_m};
    const double wy[5] = {b.ymin_m, b.ymin_m, b.ymax_m, b.ymax_m, b.ymin_m};
    for (int i = 0; i < 4; ++i) {
        Primitive p;
        p.kind = Primitive::Kind::polygon;
        p.vertex_count = 2;
        p.vx[0] = wx[i];
        p.vy[0] = wy[i];
        p.vx[1] = wx[i + 1];
        p.vy[1] = wy[i + 1];
        p.height_m = kWallHeight_m;
        add_primitive(p);
    }
    for (const Box& box : world.boxes) {
        add_primitive(box_primitive(box.cx_m, box.cy_m, box.sx_m, box.sy_m, box.yaw_rad, box.attributes));
    }
    for (const Circle& circle : world.circles) {
        add_primitive(circle_primitive(circle.cx_m, circle.cy_m, circle.radius_m, circle.attributes));
    }
    // Bounding circles of the polygons, and the grid's extent.
    double x0 = b.xmin_m, y0 = b.ymin_m, x1 = b.xmax_m, y1 = b.ymax_m;
    for (Primitive& p : m_primitives) {
        if (p.kind == Primitive::Kind::polygon) {
            bound_polygon(&p);
        }
        x0 = std::min(x0, p.cx - p.radius);
        y0 = std::min(y0, p.cy - p.radius);
        x1 = std::max(x1, p.cx + p.radius);
        y1 = std::max(y1, p.cy + p.radius);
    }
    m_cell_m = kCell_m;
    for (;;) {
        m_nx = static_cast<int>(std::ceil((x1 - x0) / m_cell_m)) + 2;
        m_ny = static_cast<int>(std::ceil((y1 - y0) / m_cell_m)) + 2;
        if (static_cast<long>(m_nx) * m_ny <= kMaxCells) {
            break;
        }
        m_cell_m *= 2.0;
    }
    m_origin_x = x0 - m_cell_m;
    m_origin_y = y0 - m_cell_m;
    // Two passes over every primitive's covered cells: count, then fill.
    const size_t cells = static_cast<size_t>(m_nx) * static_cast<size_t>(m_ny);
    m_cell_start.assign(cells + 1, 0);
    auto cover = [&](const Primitive& p, int* i0, int* j0, int* i1, int* j1) {
        if (p.kind == Primitive::Kind::circle) {
            cell_range(p.cx - p.radius, p.cy - p.radius, p.cx + p.radius, p.cy + p.radius, i0, j0, i1, j1);
        } else {
            double bx0 = p.vx[0], by0 = p.vy[0], bx1 = p.vx[0], by1 = p.vy[0];
            for (int v = 1; v < p.vertex_count; ++v) {
                bx0 = std::min(bx0, p.vx[v]);
                by0 = std::min(by0, p.vy[v]);
                bx1 = std::max(bx1, p.vx[v]);
                by1 = std::max(by1, p.vy[v]);
            }
            cell_range(bx0, by0, bx1, by1, i0, j0, i1, j1);
        }
    };
    for (const Primitive& p : m_primitives) {
        int i0, j0, i1, j1;
        cover(p, &i0, &j0, &i1, &j1);
        for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
                ++m_cell_start[static_cast<size_t>(j * m_nx + i) + 1];
            }
        }
    }
    for (size_t c = 0; c < cells; ++c) {
        m_cell_start[c + 1] += m_cell_start[c];
    }
    m_items.assign(m_cell_start[cells], 0);
    std::vector<uint32_t> fill(m_cell_start.begin(), m_cell_start.end() - 1);
    for (size_t k = 0; k < m_primitives.size(); ++k) {
        int i0, j0, i1, j1;
        cover(m_primitives[k], &i0, &j0, &i1, &j1);
        for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
                m_items[fill[static_cast<size_t>(j * m_nx + i)]++] = static_cast<uint32_t>(k);
            }
        }
    }
    // The movers: after everything the grid holds, at their first waypoints.
    m_first_mover = m_primitives.size();
    m_mover_shapes.clear();
    for (const Mover& mover : world.movers) {
        Primitive shape = mover.shape == MoverShape::box
                              ? box_primitive(0.0, 0.0, mover.sx_m, mover.sy_m, mover.yaw_rad, mover.attributes)
                              : circle_primitive(0.0, 0.0, mover.radius_m, mover.attributes);
        if (shape.kind == Primitive::Kind::polygon) {
            bound_polygon(&shape);
        }
        m_mover_shapes.push_back(shape);
        add_primitive(shape);
        const double start_x = mover.path.empty() ? 0.0 : mover.path[0].x_m;
        const double start_y = mover.path.empty() ? 0.0 : mover.path[0].y_m;
        set_mover_position(m_mover_shapes.size() - 1, start_x, start_y);
    }
    m_stamp.assign(m_primitives.size(), 0);
    m_stamp_value = 0;
    m_candidates.assign(m_primitives.size(), Candidate{0, 0.0, 0.0});
    m_candidate_count = 0;
}

void Geometry::cell_range(double x0, double y0, double x1, double y1, int* i0, int* j0, int* i1, int* j1) const {
    auto clamp_index = [](double v, int n) {
        if (!(v > 0.0)) {
            return 0;
        }
        if (v >= static_cast<double>(n - 1)) {
            return n - 1;
        }
        return static_cast<int>(v);
    };
    *i0 = clamp_index((x0 - m_origin_x) / m_cell_m, m_nx);
    *j0 = clamp_index((y0 - m_origin_y) / m_cell_m, m_ny);
    *i1 = clamp_index((x1 - m_origin_x) / m_cell_m, m_nx);
    *j1 = clamp_index((y1 - m_origin_y) / m_cell_m, m_ny);
}

double Geometry::primitive_distance(const Primitive& p, double x, double y, double* qx, double* qy) const {
    if (p.kind == Primitive::Kind::circle) {
        const double dx = x - p.cx;
        const double dy = y - p.cy;
        const double d = hypot2(dx, dy);
        if (d > 0.0) {
            *qx = p.cx + dx * p.radius / d;
            *qy = p.cy + dy * p.radius / d;
        } else {
            *qx = p.cx + p.radius;
            *qy = p.cy;
        }
        return d - p.radius;
    }
    double best = 1e300;
    const int edges = p.closed ? p.vertex_count : p.vertex_count - 1;
    bool inside = p.closed;
    for (int e = 0; e < edges; ++e) {
        const int f = (e + 1) % p.vertex_count;
        double ex, ey;
        const double d = segment_distance(x, y, p.vx[e], p.vy[e], p.vx[f], p.vy[f], &ex, &ey);
        if (d < best) {
            best = d;
            *qx = ex;
            *qy = ey;
        }
        // Counter-clockwise ring: inside is to the left of every edge.
        const double cross = (p.vx[f] - p.vx[e]) * (y - p.vy[e]) - (p.vy[f] - p.vy[e]) * (x - p.vx[e]);
        if (cross < 0.0) {
            inside = false;
        }
    }
    return inside ? -best : best;
}

namespace {

// Whether primitive p cannot lie nearer to (x, y) than `bound`: the point is
// farther than bound from its bounding circle (a circle's own, or the one
// round a polygon's vertices), so its distance exceeds bound (by more than a
// rounding error) and its exact test is skipped. When bound < 0 (the point
// inside a box) only a point outside the circle, outside p, is skipped.
// nearest() passes the smaller of the best distance so far and the cap: a
// primitive beyond the cap can never be the one found (its point and height
// are read only when found), and one beyond the best would not replace it,
// so the result is the exhaustive test's.
inline bool cannot_be_nearer(const Primitive& p, double x, double y, double bound) {
    const double reach = p.radius + std::max(bound, 0.0) + 1e-9;
    const double dx = x - p.cx, dy = y - p.cy;
    return dx * dx + dy * dy > reach * reach;
}

}  // namespace

bool Geometry::mover_surely_beyond(size_t k, double x_m, double y_m, double bound_m) const {
    return cannot_be_nearer(m_primitives[m_first_mover + k], x_m, y_m, bound_m);
}

template <typename Consider, typename Bound>
void Geometry::search_rings(double x_m, double y_m, double cap_m, Consider consider, Bound bound,
                            bool with_movers) const {
    int ci, cj, unused_i, unused_j;
    cell_range(x_m, y_m, x_m, y_m, &ci, &cj, &unused_i, &unused_j);
    // If the point lies outside the grid, the ring bound must allow for it.
    const double gx0 = m_origin_x, gy0 = m_origin_y;
    const double gx1 = gx0 + m_nx * m_cell_m, gy1 = gy0 + m_ny * m_cell_m;
    const double outside_x = std::max(0.0, std::max(gx0 - x_m, x_m - gx1));
    const double outside_y = std::max(0.0, std::max(gy0 - y_m, y_m - gy1));
    const double outside = hypot2(outside_x, outside_y);
    for (size_t k = m_first_mover; with_movers && k < m_primitives.size(); ++k) {
        consider(k);
    }
    const int max_ring = std::max(m_nx, m_ny);
    for (int k = 0; k <= max_ring; ++k) {
        // Everything outside rings 0..k-1 is at least (k-1) cells away.
        const double unsearched_m = static_cast<double>(k - 1) * m_cell_m - outside;
        if (k > 0 && (bound() <= unsearched_m || unsearched_m > cap_m)) {
            break;
        }
        for (int j = cj - k; j <= cj + k; ++j) {
            if (j < 0 || j >= m_ny) {
                continue;
            }
            const bool edge_row = j == cj - k || j == cj + k;
            for (int i = ci - k; i <= ci + k; i += (edge_row || k == 0) ? 1 : 2 * k) {
                if (i < 0 || i >= m_nx) {
                    continue;
                }
                const size_t cell = static_cast<size_t>(j * m_nx + i);
                for (uint32_t n = m_cell_start[cell]; n < m_cell_start[cell + 1]; ++n) {
                    consider(m_items[n]);
                }
            }
        }
    }
}

Clearance Geometry::nearest(double x_m, double y_m, double cap_m) const {
    Clearance result{cap_m, 0.0, 0.0, 0.0, false};
    double best = 1e300;
    auto consider = [&](size_t index) {
        const Primitive& p = m_primitives[index];
        if (cannot_be_nearer(p, x_m, y_m, std::min(best, cap_m))) {
            return;
        }
        double qx = 0.0, qy = 0.0;
        const double d = primitive_distance(p, x_m, y_m, &qx, &qy);
        if (d < best) {
            best = d;
            result.point_x_m = qx;
            result.point_y_m = qy;
            result.height_m = p.height_m;
        }
    };
    search_rings(x_m, y_m, cap_m, consider, [&best]() { return best; });
    if (best <= cap_m) {
        result.distance_m = best;
        result.found = true;
    }
    return result;
}

void Geometry::gather(double x_m, double y_m, double reach_m) {
    m_gather_x = x_m;
    m_gather_y = y_m;
    m_candidate_count = 0;
    if (++m_stamp_value == 0) {  // wrapped: forget all stamps once every 4 billion gathers
        std::fill(m_stamp.begin(), m_stamp.end(), 0u);
        m_stamp_value = 1;
    }
    int i0, j0, i1, j1;
    cell_range(x_m - reach_m, y_m - reach_m, x_m + reach_m, y_m + reach_m, &i0, &j0, &i1, &j1);
    for (int j = j0; j <= j1; ++j) {
        const size_t row = static_cast<size_t>(j * m_nx);
        for (uint32_t n = m_cell_start[row + static_cast<size_t>(i0)];
             n < m_cell_start[row + static_cast<size_t>(i1) + 1]; ++n) {
            const uint32_t index = m_items[n];
            if (m_stamp[index] == m_stamp_value) {
                continue;
            }
            m_stamp[index] = m_stamp_value;
            add_candidate(index, x_m, y_m, reach_m);
        }
    }
    for (size_t k = m_first_mover; k < m_primitives.size(); ++k) {
        add_candidate(static_cast<uint32_t>(k), x_m, y_m, reach_m);
    }
}

void Geometry::add_candidate(uint32_t index, double x_m, double y_m, double reach_m) {
    const Primitive& p = m_primitives[index];
    const double dx = p.cx - x_m;
    const double dy = p.cy - y_m;
    const double d = hypot2(dx, dy);
    if (d - p.radius > reach_m) {
        return;
    }
    Candidate& c = m_candidates[m_candidate_count++];
    c.index = index;
    if (d <= p.radius * 1.0001) {
        c.bearing_rad = 0.0;
        c.half_width_rad = 4.0;  // all around: more than pi
    } else {
        c.bearing_rad = std::atan2(dy, dx);
        c.half_width_rad = std::asin(p.radius / d);
    }
}

ConeTrig cone_trig(const ConeParams& cone) {
    return ConeTrig{std::tan(cone.half_angle_rad), std::cos(cone.half_angle_rad), std::sin(cone.half_angle_rad),
                    std::cos(cone.smooth_max_incidence_rad)};
}

double Geometry::cast(const SensorMount& mount, double part_heading_rad, const ConeParams& cone) const {
    return cast(mount, part_heading_rad, cone, cone_trig(cone));
}

double Geometry::cast(const SensorMount& mount, double part_heading_rad, const ConeParams& cone,
                      const ConeTrig& trig) const {
    const double phi = part_heading_rad + mount.angle_rad;
    const double ux = std::cos(phi);
    const double uy = std::sin(phi);
    const double sx = m_gather_x + mount.radius_m * ux;
    const double sy = m_gather_y + mount.radius_m * uy;
    const double tan_a = trig.tan_half;
    const double cos_a = trig.cos_half;
    const double sin_a = trig.sin_half;
    const double cos_incidence_min = trig.cos_incidence_min;
    const double phi_wrapped = wrap_angle_rad(phi);
    double best = cone.max_range_m;
    bool hit = false;
    for (size_t k = 0; k < m_candidate_count; ++k) {
        const Candidate& c = m_candidates[k];
        if (c.half_width_rad < kPi) {
            double diff = c.bearing_rad - phi_wrapped;
            if (diff > kPi) {
                diff -= kTwoPi;
            } else if (diff < -kPi) {
                diff += kTwoPi;
            }
            if (std::fabs(diff) > c.half_width_rad + cone.half_angle_rad) {
                continue;
            }
        }
        const Primitive& p = m_primitives[c.index];
        if (p.height_m < mount.height_m || (cone.see_through_glass && p.glass)) {
            continue;
        }
        // Sensor frame: x along the beam, y to its left.
        const double lcx = (p.cx - sx) * ux + (p.cy - sy) * uy;
        const double lcy = -(p.cx - sx) * uy + (p.cy - sy) * ux;
        const double centre_d = hypot2(lcx, lcy);
        if (centre_d - p.radius >= best) {
            continue;  // cannot beat the nearest echo found so far
        }
        const bool specular = cone.specular_smooth && p.smooth;
        if (p.kind == Primitive::Kind::circle) {
            if (centre_d <= p.radius) {
                best = 0.0;
                hit = true;
                continue;
            }
            if (lcx > 0.0 && std::fabs(lcy) <= lcx * tan_a) {
                best = std::min(best, centre_d - p.radius);  // normal incidence: always an echo
                hit = true;
                continue;
            }
            for (int side = -1; side <= 1; side += 2) {
                const double ex = cos_a;
                const double ey = side * sin_a;
                const double t = lcx * ex + lcy * ey;
                const double perp2 = centre_d * centre_d - t * t;
                const double r2 = p.radius * p.radius;
                if (t <= 0.0 || perp2 > r2) {
                    continue;
                }
                const double th = t - std::sqrt(r2 - perp2);
                if (th >= best) {
                    continue;
                }
                if (specular) {
                    // cos(incidence) = |ray . normal|, normal = (P - C) / r.
                    const double px = th * ex, py = th * ey;
                    const double cos_inc = std::fabs((px - lcx) * ex + (py - lcy) * ey) / p.radius;
                    if (cos_inc < cos_incidence_min) {
                        continue;
                    }
                }
                best = th;
                hit = true;
            }
            continue;
        }
        const int edges = p.closed ? p.vertex_count : p.vertex_count - 1;
        for (int e = 0; e < edges; ++e) {
            const int f = (e + 1) % p.vertex_count;
            const double ax = (p.vx[e] - sx) * ux + (p.vy[e] - sy) * uy;
            const double ay = -(p.vx[e] - sx) * uy + (p.vy[e] - sy) * ux;
            const double bx = (p.vx[f] - sx) * ux + (p.vy[f] - sy) * uy;
            const double by = -(p.vx[f] - sx) * uy + (p.vy[f] - sy) * ux;
            const double dx = bx - ax;
            const double dy = by - ay;
            if (p.closed && (dy * ax - dx * ay) > 0.0) {
                // The outward normal of a counter-clockwise edge is (dy, -dx):
                // facing away from the sensor, the box itself hides this edge.
                continue;
            }
            // Clip the edge to the wedge: x tan(a) - y >= 0 and x tan(a) + y >= 0.
            double t0 = 0.0, t1 = 1.0;
            bool empty = false;
            for (int side = -1; side <= 1 && !empty; side += 2) {
                const double fa = ax * tan_a + side * ay;
                const double fb = bx * tan_a + side * by;
                if (fa < 0.0 && fb < 0.0) {
                    empty = true;
                } else if (fa < 0.0) {
                    t0 = std::max(t0, fa / (fa - fb));
                } else if (fb < 0.0) {
                    t1 = std::min(t1, fa / (fa - fb));
                }
            }
            if (empty || t0 > t1) {
                continue;
            }
            const double len2 = dx * dx + dy * dy;
            double t = len2 > 0.0 ? -(ax * dx + ay * dy) / len2 : t0;
            t = std::min(t1, std::max(t0, t));
            const double px = ax + t * dx;
            const double py = ay + t * dy;
            const double r = hypot2(px, py);
            if (r >= best) {
                continue;
            }
            if (specular && r > 0.0 && len2 > 0.0) {
                const double cos_inc = std::fabs(px * dy - py * dx) / (r * std::sqrt(len2));
                if (cos_inc < cos_incidence_min) {
                    continue;
                }
            }
            best = r;
            hit = true;
        }
    }
    if (!hit) {
        return -1.0;
    }
    return std::max(best, cone.min_range_m);
}

Geometry::NearestTwo Geometry::nearest_two(double x_m, double y_m, double cap_m, bool with_movers) const {
    // nearest()'s rings, pruned by the second distance instead of the best
    // (a primitive beyond it can be neither): every primitive nearest()
    // tests is tested here too, in the same order, so the first of the least
    // distance is the same one.
    NearestTwo result{Clearance{cap_m, 0.0, 0.0, 0.0, false}, 0, cap_m};
    double best = 1e300, second = 1e300;
    size_t best_index = 0;
    bool any = false;
    auto consider = [&](size_t index) {
        const Primitive& p = m_primitives[index];
        if (cannot_be_nearer(p, x_m, y_m, std::min(second, cap_m))) {
            return;
        }
        double qx = 0.0, qy = 0.0;
        const double d = primitive_distance(p, x_m, y_m, &qx, &qy);
        if (d < best) {
            if (!any || best_index != index) {
                second = best;
            }
            best = d;
            best_index = index;
            any = true;
            result.nearest.point_x_m = qx;
            result.nearest.point_y_m = qy;
            result.nearest.height_m = p.height_m;
        } else if (index != best_index && d < second) {
            second = d;
        }
    };
    search_rings(x_m, y_m, cap_m, consider, [&second]() { return second; }, with_movers);
    if (any && best <= cap_m) {
        result.nearest.distance_m = best;
        result.nearest.found = true;
        result.index = best_index;
        result.others_m = std::min(second, cap_m);
    } else {
        result.nearest = Clearance{cap_m, 0.0, 0.0, 0.0, false};
    }
    return result;
}

Clearance Geometry::primitive_clearance(size_t i, double x_m, double y_m) const {
    const Primitive& p = m_primitives[i];
    Clearance result{0.0, 0.0, 0.0, p.height_m, true};
    result.distance_m = primitive_distance(p, x_m, y_m, &result.point_x_m, &result.point_y_m);
    return result;
}

Clearance NearestMemo::nearest(const Geometry& geometry, double x_m, double y_m, double cap_m) {
    return answer(geometry, x_m, y_m, cap_m, true);
}

Clearance NearestMemo::nearest_standing(const Geometry& geometry, double x_m, double y_m, double cap_m) {
    return answer(geometry, x_m, y_m, cap_m, false);
}

Clearance NearestMemo::answer(const Geometry& geometry, double x_m, double y_m, double cap_m, bool with_movers) {
    // Far above the distances' rounding, far below any clearance that matters.
    constexpr double kRounding_m = 1e-9;
    if (m_valid) {
        // (How far the robot moved since the search bounds the others' change:
        // the square root's last-bit rounding, some 1e-16 m, is far inside
        // kRounding_m, so hypot()'s care against overflow, some 20 ns at
        // every 1 ms step, buys nothing here; and memo or search, the answer
        // is the same.)
        const double others_m = m_others_m - hypot2(x_m - m_x_m, y_m - m_y_m);
        if (m_has_nearest) {
            const Clearance c = geometry.primitive_clearance(m_nearest, x_m, y_m);
            if (c.distance_m < others_m - kRounding_m) {
                return c.distance_m <= cap_m ? c : Clearance{cap_m, 0.0, 0.0, 0.0, false};
            }
        } else if (others_m > cap_m + kRounding_m) {
            return Clearance{cap_m, 0.0, 0.0, 0.0, false};
        }
    }
    ++m_searches;
    const double search_cap_m = cap_m + kLookahead_m;
    const Geometry::NearestTwo found = geometry.nearest_two(x_m, y_m, search_cap_m, with_movers);
    m_valid = true;
    m_x_m = x_m;
    m_y_m = y_m;
    m_has_nearest = found.nearest.found;
    m_nearest = found.index;
    m_others_m = found.others_m;
    if (!found.nearest.found || found.nearest.distance_m > cap_m) {
        return Clearance{cap_m, 0.0, 0.0, 0.0, false};
    }
    return found.nearest;
}

Clearance nearest_with_movers(const Geometry& geometry, NearestMemo* standing, double x_m, double y_m, double cap_m) {
    // nearest() tests the movers first, each kept only when strictly nearer
    // than the best so far; a standing primitive then wins only when
    // strictly nearer than the best mover, and nothing is found beyond the cap.
    Clearance best{cap_m, 0.0, 0.0, 0.0, false};
    double best_m = 1e300;
    for (size_t k = 0; k < geometry.mover_count(); ++k) {
        // A mover beyond the cap is never the one returned: not measured
        // (whether one within the cap is, or a standing primitive, it
        // decides nothing).
        if (geometry.mover_surely_beyond(k, x_m, y_m, cap_m)) {
            continue;
        }
        const Clearance c = geometry.mover_clearance(k, x_m, y_m);
        if (c.distance_m < best_m) {
            best_m = c.distance_m;
            best = c;
        }
    }
    const Clearance standing_nearest = standing->nearest_standing(geometry, x_m, y_m, cap_m);
    if (best_m <= cap_m && !(standing_nearest.found && standing_nearest.distance_m < best_m)) {
        return best;  // (mover_clearance() says found)
    }
    return standing_nearest;
}

}  // namespace sim
