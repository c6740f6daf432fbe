//! \file sobel.hpp
//! The Sobel gradient of thesis eqs. 2.10-2.12.
//!
//! Eq. 2.10 writes G_x and G_y as convolutions (*) with the kernels
//! [1 0 -1; 2 0 -2; 1 0 -1] and [1 2 1; 0 0 0; -1 -2 -1]. A convolution flips
//! the kernel, so G_x = right column minus left column (weights 1 2 1) and
//! G_y = bottom row minus top row: positive for brightness growing to the
//! right and downwards, as cv::Sobel(dx = 1) and (dy = 1). Border: replicate
//! (cv::BORDER_REPLICATE). Eq. 2.11's magnitude is rounded to the nearest
//! integer (at most 1443 for 8-bit input); eq. 2.12's direction is the
//! single-quadrant arctan(G_y / G_x) in (-pi/2, pi/2], with pi/2 when G_x = 0
//! and G_y != 0 and 0 when both are 0. No memory of its own.
#pragma once

#include <cstdint>

#include "vision/image.hpp"

namespace app {
namespace vision {

//! Eq. 2.10 on every pixel.
void sobel3x3(ConstGrayView src, ImageView<int16_t> gx, ImageView<int16_t> gy);
//! Eq. 2.11.
void gradient_magnitude(ImageView<const int16_t> gx, ImageView<const int16_t> gy, ImageView<uint16_t> magnitude);
//! Eq. 2.12, radians.
void gradient_direction(ImageView<const int16_t> gx, ImageView<const int16_t> gy, ImageView<float> direction_rad);
//! Eq. 2.12 for one pixel.
float gradient_direction_rad(int gx, int gy);

}  // namespace vision
}  // namespace app
