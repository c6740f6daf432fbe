// Colour spaces: see color.hpp.
#include "vision/color.hpp"

namespace app {
namespace vision {
namespace {

// Q12: coefficient * 4096, rounded; each row's sum is kept exact (4096 for
// Y, 0 for U and V) so white is Y 255 and grey has U = V = 0.
constexpr int kShift = 12;
constexpr int kHalf = 1 << (kShift - 1);
constexpr int kYr = 1225, kYg = 2404, kYb = 467;     // 0.299 0.587 0.114
constexpr int kUr = -602, kUg = -1184, kUb = 1786;   // -0.147 -0.289 0.436
constexpr int kVr = 2519, kVg = -2109, kVb = -410;   // 0.615 -0.515 -0.100
static_assert(kYr + kYg + kYb == 4096 && kUr + kUg + kUb == 0 && kVr + kVg + kVb == 0, "row sums");
// Eq. 2.5: 1/(2 sqrt 3) = 0.288675 -> 1182; 1/sqrt 3 = 0.577350 -> 2365.
constexpr int kHalfInvSqrt3 = 1182;
constexpr int kInvSqrt3 = 2365;

// Rounds a Q12 value to the nearest integer, halves away from zero.
int16_t round_q12(int v) {
    return static_cast<int16_t>(v >= 0 ? (v + kHalf) >> kShift : -((-v + kHalf) >> kShift));
}

}  // namespace

Yuv rgb_to_yuv(Rgb p) {
    return Yuv{round_q12(kYr * p.r + kYg * p.g + kYb * p.b), round_q12(kUr * p.r + kUg * p.g + kUb * p.b),
               round_q12(kVr * p.r + kVg * p.g + kVb * p.b)};
}

Yuv rgb_to_normalized_yuv(Rgb p) {
    const int sum = p.r + p.g + p.b;
    const int y = (sum + 1) / 3;  // exact thirds, rounded
    const int u = -kHalfInvSqrt3 * (p.r + p.b);
    const int v = kInvSqrt3 * (p.r + p.g) - kHalfInvSqrt3 * p.b;
    return Yuv{static_cast<int16_t>(y), round_q12(u), round_q12(v)};
}

void rgb_to_yuv(ConstRgbView src, ImageView<Yuv> dst) {
    FW_ASSERT(dst.same_size(src.width, src.height));
    for (int row = 0; row < src.height; ++row) {
        for (int col = 0; col < src.width; ++col) {
            dst.at(row, col) = rgb_to_yuv(src.at(row, col));
        }
    }
}

void rgb_to_normalized_yuv(ConstRgbView src, ImageView<Yuv> dst) {
    FW_ASSERT(dst.same_size(src.width, src.height));
    for (int row = 0; row < src.height; ++row) {
        for (int col = 0; col < src.width; ++col) {
            dst.at(row, col) = rgb_to_normalized_yuv(src.at(row, col));
        }
    }
}

}  // namespace vision
}  // namespace app
