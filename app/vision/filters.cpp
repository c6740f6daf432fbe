// Mean and median filters: see filters.hpp.
#include "vision/filters.hpp"

#include <cstdint>

namespace app {
namespace vision {
namespace {

inline int clamp_index(int v, int size) { return v < 0 ? 0 : (v >= size ? size - 1 : v); }

inline void sort2(int& a, int& b) {
    const int lo = a < b ? a : b;
    b = a < b ? b : a;
    a = lo;
}

// The median of nine: Paeth's network of 19 compare-exchanges.
int median9(int* p) {
    sort2(p[1], p[2]); sort2(p[4], p[5]); sort2(p[7], p[8]);
    sort2(p[0], p[1]); sort2(p[3], p[4]); sort2(p[6], p[7]);
    sort2(p[1], p[2]); sort2(p[4], p[5]); sort2(p[7], p[8]);
    sort2(p[0], p[3]); sort2(p[5], p[8]); sort2(p[4], p[7]);
    sort2(p[3], p[6]); sort2(p[1], p[4]); sort2(p[2], p[5]);
    sort2(p[4], p[7]); sort2(p[4], p[2]); sort2(p[6], p[4]);
    sort2(p[4], p[2]);
    return p[4];
}

// Applies `combine` to the replicated 3x3 window of channel `get` of every pixel.
template <typename T, typename Get, typename Set, typename Combine>
void filter3x3(ImageView<const T> src, ImageView<T> dst, Get get, Set set, Combine combine) {
    FW_ASSERT(dst.same_size(src.width, src.height));
    FW_ASSERT(static_cast<const void*>(src.pixels) != static_cast<const void*>(dst.pixels));
    for (int row = 0; row < src.height; ++row) {
        for (int col = 0; col < src.width; ++col) {
            int window[9];
            int k = 0;
            for (int dr = -1; dr <= 1; ++dr) {
                for (int dc = -1; dc <= 1; ++dc) {
                    window[k++] = get(src.at(clamp_index(row + dr, src.height), clamp_index(col + dc, src.width)));
                }
            }
            set(dst.at(row, col), combine(window));
        }
    }
}

int mean9(int* p) {
    int sum = 0;
    for (int k = 0; k < 9; ++k) {
        sum += p[k];
    }
    return (sum + 4) / 9;
}

template <typename Combine>
void gray_filter(ConstGrayView src, GrayView dst, Combine combine) {
    filter3x3<uint8_t>(
        src, dst, [](uint8_t v) { return static_cast<int>(v); },
        [](uint8_t& out, int v) { out = static_cast<uint8_t>(v); }, combine);
}

template <typename Combine>
void rgb_filter(ConstRgbView src, RgbView dst, Combine combine) {
    filter3x3<Rgb>(src, dst, [](const Rgb& p) { return static_cast<int>(p.r); },
                   [](Rgb& out, int v) { out.r = static_cast<uint8_t>(v); }, combine);
    filter3x3<Rgb>(src, dst, [](const Rgb& p) { return static_cast<int>(p.g); },
                   [](Rgb& out, int v) { out.g = static_cast<uint8_t>(v); }, combine);
    filter3x3<Rgb>(src, dst, [](const Rgb& p) { return static_cast<int>(p.b); },
                   [](Rgb& out, int v) { out.b = static_cast<uint8_t>(v); }, combine);
}

}  // namespace

void mean3x3(ConstGrayView src, GrayView dst) { gray_filter(src, dst, mean9); }
void median3x3(ConstGrayView src, GrayView dst) { gray_filter(src, dst, median9); }
void mean3x3(ConstRgbView src, RgbView dst) { rgb_filter(src, dst, mean9); }
void median3x3(ConstRgbView src, RgbView dst) { rgb_filter(src, dst, median9); }

}  // namespace vision
}  // namespace app
