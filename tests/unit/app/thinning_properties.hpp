// Test-side helpers for the thinning tests (unit and OpenCV differential):
// a small 0/1 image, shape drawing, and the topology properties a skeleton
// must keep. Host test code: std::vector is fine here.
#pragma once

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <vector>

#include "vision/image.hpp"

namespace thin_test {

struct Mask {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> pixels;

    Mask() = default;
    Mask(int w, int h) : width(w), height(h), pixels(static_cast<size_t>(w * h), 0) {}
    uint8_t& at(int row, int col) { return pixels[static_cast<size_t>(row * width + col)]; }
    uint8_t at(int row, int col) const { return pixels[static_cast<size_t>(row * width + col)]; }
    bool black(int row, int col) const {
        return row >= 0 && row < height && col >= 0 && col < width && at(row, col) != 0;
    }
    void set(int row, int col) {
        if (row >= 0 && row < height && col >= 0 && col < width) {
            at(row, col) = 1;
        }
    }
    app::vision::GrayView view() { return app::vision::GrayView{pixels.data(), width, height, width}; }
    int count() const {
        int n = 0;
        for (uint8_t p : pixels) {
            n += p != 0 ? 1 : 0;
        }
        return n;
    }
    bool operator==(const Mask& other) const {
        return width == other.width && height == other.height && pixels == other.pixels;
    }
};

// Rows of '#' (black) and '.' (white).
inline Mask from_rows(const std::vector<const char*>& rows) {
    const int h = static_cast<int>(rows.size());
    int w = 0;
    while (rows[0][w] != '\0') {
        ++w;
    }
    Mask m(w, h);
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            m.at(r, c) = rows[static_cast<size_t>(r)][c] == '#' ? 1 : 0;
        }
    }
    return m;
}

// A thick segment: every pixel whose centre is within half_width of the
// segment (x0, y0)-(x1, y1) (x = column, y = row).
inline void draw_thick_segment(Mask& m, double x0, double y0, double x1, double y1, double thickness) {
    const double half = thickness / 2.0;
    const double dx = x1 - x0;
    const double dy = y1 - y0;
    const double length2 = dx * dx + dy * dy;
    for (int r = 0; r < m.height; ++r) {
        for (int c = 0; c < m.width; ++c) {
            double t = length2 > 0.0 ? ((c - x0) * dx + (r - y0) * dy) / length2 : 0.0;
            t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
            const double ex = c - (x0 + t * dx);
            const double ey = r - (y0 + t * dy);
            if (ex * ex + ey * ey <= half * half) {
                m.at(r, c) = 1;
            }
        }
    }
}

// A band of `thickness` pixels (perpendicular count) through the centre at
// angle_deg, running across the whole image: pixels with |distance| < t/2.
inline void draw_band(Mask& m, double cx, double cy, double angle_deg, double thickness) {
    const double a = angle_deg * M_PI / 180.0;
    const double nx = -std::sin(a);
    const double ny = std::cos(a);
    for (int r = 0; r < m.height; ++r) {
        for (int c = 0; c < m.width; ++c) {
            const double d = (c - cx) * nx + (r - cy) * ny;
            if (d >= -thickness / 2.0 && d < thickness / 2.0) {
                m.at(r, c) = 1;
            }
        }
    }
}

inline void fill_rect(Mask& m, int row0, int col0, int rows, int cols) {
    for (int r = row0; r < row0 + rows; ++r) {
        for (int c = col0; c < col0 + cols; ++c) {
            m.set(r, c);
        }
    }
}

inline void clear_rect(Mask& m, int row0, int col0, int rows, int cols) {
    for (int r = row0; r < row0 + rows; ++r) {
        for (int c = col0; c < col0 + cols; ++c) {
            if (r >= 0 && r < m.height && c >= 0 && c < m.width) {
                m.at(r, c) = 0;
            }
        }
    }
}

inline void fill_disc(Mask& m, double cy, double cx, double radius, uint8_t value = 1) {
    for (int r = 0; r < m.height; ++r) {
        for (int c = 0; c < m.width; ++c) {
            if ((r - cy) * (r - cy) + (c - cx) * (c - cx) <= radius * radius) {
                m.at(r, c) = value;
            }
        }
    }
}

// Seeded blobs: a few discs and bars, some with holes punched in.
inline Mask random_blobs(unsigned seed, int w, int h) {
    unsigned state = seed * 2654435761u + 12345u;
    auto next = [&state](int n) {
        state = state * 1103515245u + 12345u;
        return static_cast<int>((state >> 8) % static_cast<unsigned>(n));
    };
    Mask m(w, h);
    const int shapes = 3 + next(5);
    for (int s = 0; s < shapes; ++s) {
        switch (next(3)) {
            case 0:
                fill_disc(m, next(h), next(w), 3 + next(12));
                break;
            case 1:
                draw_thick_segment(m, next(w), next(h), next(w), next(h), 1 + next(9));
                break;
            default:
                fill_rect(m, next(h), next(w), 2 + next(20), 2 + next(20));
                break;
        }
    }
    const int holes = next(4);
    for (int s = 0; s < holes; ++s) {
        fill_disc(m, next(h), next(w), 1 + next(4), 0);
    }
    return m;
}

// ---- properties ---------------------------------------------------------------------------

// Labels with a bounded explicit stack (no recursion).
inline int count_components(const Mask& m, bool foreground, bool eight_connected) {
    const int w = m.width + 2;
    const int h = m.height + 2;
    // A one-pixel white frame, so the outside background is one component.
    std::vector<uint8_t> is(static_cast<size_t>(w * h), foreground ? 0 : 1);
    for (int r = 0; r < m.height; ++r) {
        for (int c = 0; c < m.width; ++c) {
            is[static_cast<size_t>((r + 1) * w + c + 1)] = (m.at(r, c) != 0) == foreground ? 1 : 0;
        }
    }
    std::vector<int> stack;
    int components = 0;
    const int dr[8] = {0, -1, 0, 1, -1, -1, 1, 1};
    const int dc[8] = {1, 0, -1, 0, 1, -1, -1, 1};
    const int neighbours = eight_connected ? 8 : 4;
    for (int start = 0; start < w * h; ++start) {
        if (is[static_cast<size_t>(start)] == 0) {
            continue;
        }
        ++components;
        is[static_cast<size_t>(start)] = 0;
        stack.push_back(start);
        while (!stack.empty()) {
            const int p = stack.back();
            stack.pop_back();
            const int r = p / w;
            const int c = p % w;
            for (int k = 0; k < neighbours; ++k) {
                const int rr = r + dr[k];
                const int cc = c + dc[k];
                if (rr >= 0 && rr < h && cc >= 0 && cc < w && is[static_cast<size_t>(rr * w + cc)] != 0) {
                    is[static_cast<size_t>(rr * w + cc)] = 0;
                    stack.push_back(rr * w + cc);
                }
            }
        }
    }
    return components;
}

inline int objects(const Mask& m) { return count_components(m, true, true); }
// 4-connected background components other than the outside one.
inline int holes(const Mask& m) { return count_components(m, false, false) - 1; }

inline int count_2x2_blocks(const Mask& m) {
    int n = 0;
    for (int r = 0; r + 1 < m.height; ++r) {
        for (int c = 0; c + 1 < m.width; ++c) {
            n += m.black(r, c) && m.black(r, c + 1) && m.black(r + 1, c) && m.black(r + 1, c + 1) ? 1 : 0;
        }
    }
    return n;
}

// Yokoi's 8-connectivity number of a black pixel (1: removing it changes
// neither the objects nor the holes).
inline int connectivity_number(const Mask& m, int r, int c) {
    const int dr[8] = {0, -1, -1, -1, 0, 1, 1, 1};
    const int dc[8] = {1, 1, 0, -1, -1, -1, 0, 1};
    int x[8];
    for (int k = 0; k < 8; ++k) {
        x[k] = m.black(r + dr[k], c + dc[k]) ? 0 : 1;
    }
    int n = 0;
    for (int k = 0; k < 8; k += 2) {
        n += x[k] - x[k] * x[(k + 1) % 8] * x[(k + 2) % 8];
    }
    return n;
}

// 2x2 blocks with a pixel that could go without changing the topology: a
// skeleton that is one pixel wide has none. (A block whose four pixels are
// all cut points, e.g. where two diagonal lines cross, cannot be thinned.)
inline int count_reducible_2x2_blocks(const Mask& m) {
    int n = 0;
    for (int r = 0; r + 1 < m.height; ++r) {
        for (int c = 0; c + 1 < m.width; ++c) {
            if (!(m.black(r, c) && m.black(r, c + 1) && m.black(r + 1, c) && m.black(r + 1, c + 1))) {
                continue;
            }
            bool reducible = false;
            for (int k = 0; k < 4; ++k) {
                reducible = reducible || connectivity_number(m, r + k / 2, c + k % 2) == 1;
            }
            n += reducible ? 1 : 0;
        }
    }
    return n;
}

inline bool is_subset(const Mask& inner, const Mask& outer) {
    for (size_t i = 0; i < inner.pixels.size(); ++i) {
        if (inner.pixels[i] != 0 && outer.pixels[i] == 0) {
            return false;
        }
    }
    return true;
}

inline int neighbour_count(const Mask& m, int r, int c) {
    int n = 0;
    for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
            n += (dr != 0 || dc != 0) && m.black(r + dr, c + dc) ? 1 : 0;
        }
    }
    return n;
}

// Pixels with exactly one black 8-neighbour: the ends of a thin curve.
inline std::vector<int> end_pixels(const Mask& m) {
    std::vector<int> ends;
    for (int r = 0; r < m.height; ++r) {
        for (int c = 0; c < m.width; ++c) {
            if (m.black(r, c) && neighbour_count(m, r, c) == 1) {
                ends.push_back(r * m.width + c);
            }
        }
    }
    return ends;
}

// Symmetric Hausdorff distance between two masks' black pixels, Euclidean,
// in pixels (brute force: the skeletons are small). Empty against non-empty
// is a large number.
inline double hausdorff_px(const Mask& a, const Mask& b) {
    std::vector<int> pa;
    std::vector<int> pb;
    for (int i = 0; i < a.width * a.height; ++i) {
        if (a.pixels[static_cast<size_t>(i)] != 0) {
            pa.push_back(i);
        }
        if (b.pixels[static_cast<size_t>(i)] != 0) {
            pb.push_back(i);
        }
    }
    if (pa.empty() || pb.empty()) {
        return pa.empty() && pb.empty() ? 0.0 : 1e9;
    }
    auto directed = [&a](const std::vector<int>& from, const std::vector<int>& to) {
        double worst = 0.0;
        for (int p : from) {
            const int pr = p / a.width;
            const int pc = p % a.width;
            int best = 1 << 30;
            for (int q : to) {
                const int dr = q / a.width - pr;
                const int dc = q % a.width - pc;
                const int d2 = dr * dr + dc * dc;
                best = d2 < best ? d2 : best;
            }
            const double d = std::sqrt(static_cast<double>(best));
            worst = d > worst ? d : worst;
        }
        return worst;
    };
    const double ab = directed(pa, pb);
    const double ba = directed(pb, pa);
    return ab > ba ? ab : ba;
}

// Mean chamfer distance: the mean, over the black pixels of both masks, of
// the Euclidean distance to the nearest black pixel of the other mask.
inline double mean_chamfer_px(const Mask& a, const Mask& b) {
    std::vector<int> pa;
    std::vector<int> pb;
    for (int i = 0; i < a.width * a.height; ++i) {
        if (a.pixels[static_cast<size_t>(i)] != 0) {
            pa.push_back(i);
        }
        if (b.pixels[static_cast<size_t>(i)] != 0) {
            pb.push_back(i);
        }
    }
    if (pa.empty() || pb.empty()) {
        return pa.empty() && pb.empty() ? 0.0 : 1e9;
    }
    auto total = [&a](const std::vector<int>& from, const std::vector<int>& to) {
        double sum = 0.0;
        for (int p : from) {
            int best = 1 << 30;
            for (int q : to) {
                const int dr = q / a.width - p / a.width;
                const int dc = q % a.width - p % a.width;
                best = std::min(best, dr * dr + dc * dc);
            }
            sum += std::sqrt(static_cast<double>(best));
        }
        return sum;
    };
    return (total(pa, pb) + total(pb, pa)) / static_cast<double>(pa.size() + pb.size());
}

}  // namespace thin_test
