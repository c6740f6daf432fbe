// The top view: see topview.hpp.
#include "vision/topview.hpp"

#include <cmath>
#include <cstring>

namespace app {
namespace vision {
namespace {

constexpr double kCmPerM = 100.0;

bool inside_grid(int x, int y) {
    return x >= kTopViewXMin_cells && x <= kTopViewXMax_cells && y >= kTopViewYMin_cells && y <= kTopViewYMax_cells;
}

inline uint64_t load8(const uint8_t* p) {
    uint64_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
}

// Calls visit(col) for every nonzero pixel of a row, skipping eight zero
// pixels at a time (a skeleton row is almost all zeros).
template <typename Visit>
void for_each_set_pixel(const uint8_t* line, int width, Visit visit) {
    int col = 0;
    for (; col + 8 <= width; col += 8) {
        if (load8(line + col) == 0) {
            continue;
        }
        for (int k = col; k < col + 8; ++k) {
            if (line[k] != 0) {
                visit(k);
            }
        }
    }
    for (; col < width; ++col) {
        if (line[col] != 0) {
            visit(col);
        }
    }
}

}  // namespace

HoughConfig topview_hough_config() {
    HoughConfig config;
    config.x_min = kTopViewXMin_cells;
    config.x_max = kTopViewXMax_cells;
    config.y_min = kTopViewYMin_cells;
    config.y_max = kTopViewYMax_cells;
    return config;
}

HoughPoint floor_to_cell(const FloorPoint& point, const ThesisCameraParams& params) {
    const double x_cm = point.x_m * kCmPerM - params.mcp_cm;  // from C_P
    const double y_cm = point.y_m * kCmPerM;
    const long x = std::lround(x_cm / kTopViewCell_cm);
    const long y = std::lround(y_cm / kTopViewCell_cm);
    if (!inside_grid(static_cast<int>(x), static_cast<int>(y))) {
        return HoughPoint{kTopViewOutside, kTopViewOutside};
    }
    return HoughPoint{static_cast<int16_t>(x), static_cast<int16_t>(y)};
}

FloorPoint cell_to_floor(HoughPoint cell, const ThesisCameraParams& params) {
    return FloorPoint{(cell.x * kTopViewCell_cm + params.mcp_cm) / kCmPerM, cell.y * kTopViewCell_cm / kCmPerM};
}

void CellFloorTable::configure(const ThesisCameraParams& params) {
    for (int x = kTopViewXMin_cells; x <= kTopViewXMax_cells; ++x) {
        x_m_[x - kTopViewXMin_cells] = cell_to_floor(HoughPoint{static_cast<int16_t>(x), 0}, params).x_m;
    }
    for (int y = kTopViewYMin_cells; y <= kTopViewYMax_cells; ++y) {
        y_m_[y - kTopViewYMin_cells] = cell_to_floor(HoughPoint{0, static_cast<int16_t>(y)}, params).y_m;
    }
}

int build_topview_table(const ThesisCamera& camera, int width, int height, HoughPoint* cells) {
    FW_ASSERT(width == camera.params().cols && height == camera.params().rows);
    int outside = 0;
    for (int row = 0; row < height; ++row) {
        for (int col = 0; col < width; ++col) {
            // Thesis row i and column j are 1-based (image.hpp).
            const HoughPoint cell = floor_to_cell(camera.pixel_to_floor(row + 1, col + 1), camera.params());
            outside += cell.x == kTopViewOutside ? 1 : 0;
            cells[row * width + col] = cell;
        }
    }
    return outside;
}

int project_to_points(ConstGrayView mask, const TopViewTableView& table, HoughPoint* points, int max_points,
                      ConstGrayView class_image, uint8_t* classes) {
    FW_ASSERT(mask.same_size(table.width, table.height));
    const bool with_classes = class_image.pixels != nullptr && classes != nullptr;
    FW_ASSERT(!with_classes || class_image.same_size(mask.width, mask.height));
    int count = 0;
    for (int row = 0; row < mask.height && count < max_points; ++row) {
        const HoughPoint* row_cells = table.cells + row * table.width;
        const uint8_t* row_classes = with_classes ? class_image.row_pointer(row) : nullptr;
        for_each_set_pixel(mask.row_pointer(row), mask.width, [&](int col) {
            const HoughPoint cell = row_cells[col];
            if (cell.x == kTopViewOutside || count >= max_points) {
                return;
            }
            if (with_classes) {
                classes[count] = row_classes[col];
            }
            points[count++] = cell;
        });
    }
    return count;
}

void TopViewGrid::clear() { std::memset(m_words, 0, sizeof m_words); }

void TopViewGrid::mark(HoughPoint cell) {
    if (!inside_grid(cell.x, cell.y)) {
        return;
    }
    const int row = kTopViewXMax_cells - cell.x;
    const int col = kTopViewYMax_cells - cell.y;
    m_words[row * kWordsPerRow + col / 64] |= uint64_t{1} << (col % 64);
}

bool TopViewGrid::is_marked_at(int row, int col) const {
    FW_ASSERT(row >= 0 && row < kTopViewRows && col >= 0 && col < kTopViewCols);
    return ((m_words[row * kWordsPerRow + col / 64] >> (col % 64)) & 1u) != 0;
}

bool TopViewGrid::is_marked(HoughPoint cell) const {
    return inside_grid(cell.x, cell.y) && is_marked_at(kTopViewXMax_cells - cell.x, kTopViewYMax_cells - cell.y);
}

int TopViewGrid::count() const {
    int n = 0;
    for (uint64_t w : m_words) {
        n += __builtin_popcountll(w);
    }
    return n;
}

int TopViewGrid::to_points(HoughPoint* points, int max_points) const {
    int count = 0;
    for (int row = 0; row < kTopViewRows; ++row) {
        for (int w = 0; w < kWordsPerRow; ++w) {
            uint64_t bits = m_words[row * kWordsPerRow + w];
            while (bits != 0) {  // at most 64 iterations: one bit cleared each
                if (count >= max_points) {
                    return count;
                }
                const int col = 64 * w + __builtin_ctzll(bits);
                bits &= bits - 1;
                points[count++] = HoughPoint{static_cast<int16_t>(kTopViewXMax_cells - row),
                                             static_cast<int16_t>(kTopViewYMax_cells - col)};
            }
        }
    }
    return count;
}

int project_to_grid(ConstGrayView mask, const TopViewTableView& table, TopViewGrid* grid) {
    FW_ASSERT(mask.same_size(table.width, table.height));
    int count = 0;
    for (int row = 0; row < mask.height; ++row) {
        const HoughPoint* row_cells = table.cells + row * table.width;
        for_each_set_pixel(mask.row_pointer(row), mask.width, [&](int col) {
            const HoughPoint cell = row_cells[col];
            if (cell.x != kTopViewOutside) {
                grid->mark(cell);
                ++count;
            }
        });
    }
    return count;
}

}  // namespace vision
}  // namespace app
