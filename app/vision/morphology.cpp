// Erosion and dilation: see morphology.hpp.
#include "vision/morphology.hpp"

#include <cstring>

namespace app {
namespace vision {
namespace {

// Scratch row: kMaxWidth pixels, one guard byte each side, and a word's
// worth of slack so the last 8-byte load stays inside.
constexpr int kScratchBytes = kMaxWidth + 2 + 8;

inline uint64_t load8(const uint8_t* p) {
    uint64_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
}
inline void store8(uint8_t* p, uint64_t w) { std::memcpy(p, &w, sizeof w); }

struct OrOp {
    static constexpr uint8_t kIdentity = 0;  // outside pixels: background
    static uint64_t apply(uint64_t a, uint64_t b) { return a | b; }
    static uint8_t apply(uint8_t a, uint8_t b) { return static_cast<uint8_t>(a | b); }
};
struct AndOp {
    static constexpr uint8_t kIdentity = 1;  // outside pixels: object
    static uint64_t apply(uint64_t a, uint64_t b) { return a & b; }
    static uint8_t apply(uint8_t a, uint8_t b) { return static_cast<uint8_t>(a & b); }
};

template <typename Op>
void morph3x3(ConstGrayView src, GrayView dst) {
    FW_ASSERT(src.width <= kMaxWidth && dst.same_size(src.width, src.height));
    FW_ASSERT(static_cast<const void*>(src.pixels) != static_cast<const void*>(dst.pixels));
    const int width = src.width;
    const int words = width / 8;
    uint8_t scratch[kScratchBytes];
    for (int row = 0; row < src.height; ++row) {
        // Column pass into scratch[1 .. width]: rows above and below, if any.
        const uint8_t* mid = src.row_pointer(row);
        const uint8_t* up = row > 0 ? src.row_pointer(row - 1) : mid;
        const uint8_t* down = row + 1 < src.height ? src.row_pointer(row + 1) : mid;
        uint8_t* column = scratch + 1;
        for (int w = 0; w < words; ++w) {
            const int col = 8 * w;
            store8(column + col, Op::apply(Op::apply(load8(up + col), load8(mid + col)), load8(down + col)));
        }
        for (int col = 8 * words; col < width; ++col) {
            column[col] = Op::apply(Op::apply(up[col], mid[col]), down[col]);
        }
        scratch[0] = Op::kIdentity;
        scratch[width + 1] = Op::kIdentity;
        // Row pass: out[c] = column[c - 1] op column[c] op column[c + 1].
        uint8_t* out = dst.row_pointer(row);
        for (int w = 0; w < words; ++w) {
            const int col = 8 * w;
            store8(out + col,
                   Op::apply(Op::apply(load8(scratch + col), load8(scratch + col + 1)), load8(scratch + col + 2)));
        }
        for (int col = 8 * words; col < width; ++col) {
            out[col] = Op::apply(Op::apply(scratch[col], scratch[col + 1]), scratch[col + 2]);
        }
    }
}

template <bool kDilate>
void morph_general(ConstGrayView src, GrayView dst, const StructuringElement& s) {
    FW_ASSERT(dst.same_size(src.width, src.height));
    FW_ASSERT(static_cast<const void*>(src.pixels) != static_cast<const void*>(dst.pixels));
    FW_ASSERT(s.width % 2 == 1 && s.height % 2 == 1 && s.width <= StructuringElement::kMaxSide &&
              s.height <= StructuringElement::kMaxSide);
    const int half_w = s.width / 2;
    const int half_h = s.height / 2;
    for (int row = 0; row < src.height; ++row) {
        for (int col = 0; col < src.width; ++col) {
            // Outside pixels are skipped: they never decide (see the header).
            int value = kDilate ? 0 : 255;
            for (int dr = 0; dr < s.height; ++dr) {
                const int r = row + dr - half_h;
                if (r < 0 || r >= src.height) {
                    continue;
                }
                for (int dc = 0; dc < s.width; ++dc) {
                    const int c = col + dc - half_w;
                    if (c < 0 || c >= src.width || !s.contains(dr, dc)) {
                        continue;
                    }
                    const int v = src.at(r, c);
                    value = kDilate ? (v > value ? v : value) : (v < value ? v : value);
                }
            }
            dst.at(row, col) = static_cast<uint8_t>(value);
        }
    }
}

}  // namespace

void dilate3x3(ConstGrayView src, GrayView dst) { morph3x3<OrOp>(src, dst); }
void erode3x3(ConstGrayView src, GrayView dst) { morph3x3<AndOp>(src, dst); }

StructuringElement StructuringElement::box(int width, int height) {
    FW_ASSERT(width % 2 == 1 && height % 2 == 1 && width <= kMaxSide && height <= kMaxSide && width > 0 && height > 0);
    StructuringElement s{width, height, {}};
    for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) {
            s.cells[r * kMaxSide + c] = 1;
        }
    }
    return s;
}

StructuringElement StructuringElement::cross3x3() {
    StructuringElement s = box(3, 3);
    s.cells[0] = 0;
    s.cells[2] = 0;
    s.cells[2 * kMaxSide] = 0;
    s.cells[2 * kMaxSide + 2] = 0;
    return s;
}

void dilate(ConstGrayView src, GrayView dst, const StructuringElement& element) {
    morph_general<true>(src, dst, element);
}
void erode(ConstGrayView src, GrayView dst, const StructuringElement& element) {
    morph_general<false>(src, dst, element);
}

}  // namespace vision
}  // namespace app
