//! \file color.hpp
//! Colour spaces of thesis section 2.1.1: RGB to YUV (eq. 2.1) and the
//! normalised variant (eq. 2.5), in integer arithmetic (Q12 coefficients,
//! rounded to the nearest level).
//!
//! Eq. 2.1's V row is printed 0.615, -0.514, 0.101; it does not sum to zero,
//! so V would change when a constant is added to R, G and B, which the
//! thesis' own eq. 2.4 denies. The row used here is the standard one of its
//! source (0.615, -0.515, -0.100), for which eqs. 2.2-2.4 hold; U is as
//! printed (-0.147, -0.289, 0.436). Ranges: Y 0..255, U -111..111, V -157..157.
//!
//! Eq. 2.5 is implemented as printed: Y' = (R + G + B) / 3,
//! U' = -(R + B) / (2 sqrt 3), V' = (R + G) / sqrt 3 - B / (2 sqrt 3). Its U'
//! and V' rows do not sum to zero either (a brightness offset moves them), a
//! likely transcription error; it is kept as written until the source is
//! checked. No memory of its own.
#pragma once

#include <cstdint>

#include "vision/image.hpp"

namespace app {
namespace vision {

struct Yuv {
    int16_t y;
    int16_t u;
    int16_t v;
};

//! Eq. 2.1.
Yuv rgb_to_yuv(Rgb p);
//! Eq. 2.5, as printed.
Yuv rgb_to_normalized_yuv(Rgb p);

//! Whole images (same size).
void rgb_to_yuv(ConstRgbView src, ImageView<Yuv> dst);
void rgb_to_normalized_yuv(ConstRgbView src, ImageView<Yuv> dst);

}  // namespace vision
}  // namespace app
