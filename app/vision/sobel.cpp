// The Sobel gradient: see sobel.hpp.
#include "vision/sobel.hpp"

#include <cmath>

namespace app {
namespace vision {
namespace {

inline int clamp_index(int v, int size) { return v < 0 ? 0 : (v >= size ? size - 1 : v); }
constexpr float kHalfPi = 1.57079632679489662f;

}  // namespace

void sobel3x3(ConstGrayView src, ImageView<int16_t> gx, ImageView<int16_t> gy) {
    FW_ASSERT(gx.same_size(src.width, src.height) && gy.same_size(src.width, src.height));
    for (int row = 0; row < src.height; ++row) {
        const uint8_t* up = src.row_pointer(clamp_index(row - 1, src.height));
        const uint8_t* mid = src.row_pointer(row);
        const uint8_t* down = src.row_pointer(clamp_index(row + 1, src.height));
        for (int col = 0; col < src.width; ++col) {
            const int l = clamp_index(col - 1, src.width);
            const int r = clamp_index(col + 1, src.width);
            const int x = (up[r] + 2 * mid[r] + down[r]) - (up[l] + 2 * mid[l] + down[l]);
            const int y = (down[l] + 2 * down[col] + down[r]) - (up[l] + 2 * up[col] + up[r]);
            gx.at(row, col) = static_cast<int16_t>(x);
            gy.at(row, col) = static_cast<int16_t>(y);
        }
    }
}

void gradient_magnitude(ImageView<const int16_t> gx, ImageView<const int16_t> gy, ImageView<uint16_t> magnitude) {
    FW_ASSERT(gy.same_size(gx.width, gx.height) && magnitude.same_size(gx.width, gx.height));
    for (int row = 0; row < gx.height; ++row) {
        for (int col = 0; col < gx.width; ++col) {
            const int x = gx.at(row, col);
            const int y = gy.at(row, col);
            const float m = std::sqrt(static_cast<float>(x * x + y * y));  // eq. 2.11
            magnitude.at(row, col) = static_cast<uint16_t>(m + 0.5f);
        }
    }
}

float gradient_direction_rad(int gx, int gy) {
    if (gx == 0) {
        return gy == 0 ? 0.0f : kHalfPi;
    }
    return std::atan(static_cast<float>(gy) / static_cast<float>(gx));  // eq. 2.12
}

void gradient_direction(ImageView<const int16_t> gx, ImageView<const int16_t> gy, ImageView<float> direction_rad) {
    FW_ASSERT(gy.same_size(gx.width, gx.height) && direction_rad.same_size(gx.width, gx.height));
    for (int row = 0; row < gx.height; ++row) {
        for (int col = 0; col < gx.width; ++col) {
            direction_rad.at(row, col) = gradient_direction_rad(gx.at(row, col), gy.at(row, col));
        }
    }
}

}  // namespace vision
}  // namespace app
