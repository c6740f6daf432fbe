//! \file image.hpp
//! Images as the vision code sees them: views over caller-owned pixels.
//!
//! Operators take views (pointer, size, stride) and never own or allocate:
//! the firmware's buffers are FW_STATIC images of the frame size, the tools'
//! and benchmarks' buffers may be larger (640x480 for the scaling benchmark).
//! Pixel (row, col) is 0-based from the top-left; the thesis' 1-based row i
//! and column j (../shared/CONTRACTS.md section 3) are row + 1 and col + 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hal/assert.hpp"

namespace app {
namespace vision {

//! The robot's frames: 160x120, RGB (thesis section 4.1.1).
constexpr int kFrameWidth = 160;
constexpr int kFrameHeight = 120;
//! The largest frame any operator is asked to handle (VGA, for the
//! scaling benchmark and grabbers that insist on it).
constexpr int kMaxWidth = 640;
constexpr int kMaxHeight = 480;

struct Rgb {
    uint8_t r;
    uint8_t g;
    uint8_t b;
};
static_assert(sizeof(Rgb) == 3, "Rgb must pack as three bytes (PPM and RGB24 layout)");

//! A view of width x height pixels of T; `stride` is in pixels (>= width).
template <typename T>
struct ImageView {
    T* pixels;
    int width;
    int height;
    int stride;

    T& at(int row, int col) const { return pixels[static_cast<ptrdiff_t>(row) * stride + col]; }
    T* row_pointer(int row) const { return pixels + static_cast<ptrdiff_t>(row) * stride; }
    bool contains(int row, int col) const { return row >= 0 && row < height && col >= 0 && col < width; }
    bool same_size(int other_width, int other_height) const { return width == other_width && height == other_height; }

    //! A view of T converts to a view of const T, as T* converts to const T*.
    template <typename U = T, typename = std::enable_if_t<!std::is_const<U>::value>>
    operator ImageView<const U>() const {
        return ImageView<const U>{pixels, width, height, stride};
    }
};

using RgbView = ImageView<Rgb>;
using ConstRgbView = ImageView<const Rgb>;
//! Grey levels, or masks: 0 = white/background, 1 = black/object (Xia's
//! convention, thesis section 3.2); thinning uses higher values as marks.
using GrayView = ImageView<uint8_t>;
using ConstGrayView = ImageView<const uint8_t>;

//! Fixed-capacity storage for one image; declare it FW_STATIC in the
//! firmware. Its size can be smaller than the capacity (set_size).
template <typename T, int MaxWidth, int MaxHeight>
struct StaticImage {
    static_assert(MaxWidth > 0 && MaxHeight > 0, "an image has pixels");
    T pixels[static_cast<size_t>(MaxWidth) * static_cast<size_t>(MaxHeight)];
    int width = MaxWidth;
    int height = MaxHeight;

    void set_size(int new_width, int new_height) {
        FW_ASSERT(new_width > 0 && new_width <= MaxWidth && new_height > 0 && new_height <= MaxHeight);
        width = new_width;
        height = new_height;
    }
    ImageView<T> view() { return ImageView<T>{pixels, width, height, width}; }
    ImageView<const T> view() const { return ImageView<const T>{pixels, width, height, width}; }
};

template <typename T>
ImageView<const T> as_const(const ImageView<T>& view) {
    return ImageView<const T>{view.pixels, view.width, view.height, view.stride};
}

using FrameImage = StaticImage<Rgb, kFrameWidth, kFrameHeight>;
using FrameMask = StaticImage<uint8_t, kFrameWidth, kFrameHeight>;

}  // namespace vision
}  // namespace app
