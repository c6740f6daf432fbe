//! \file filters.hpp
//! The mean and median filters of thesis section 2.1.2, 3x3 window, on grey
//! images and per channel on RGB images (as the thesis describes them).
//!
//! Border: replicate (a pixel outside the image takes the value of the
//! nearest border pixel), cv::BORDER_REPLICATE; it is the only border
//! cv::medianBlur offers. (cv::blur's default is BORDER_REFLECT_101: pass
//! BORDER_REPLICATE to compare.) Mean: the sum of nine rounded to the nearest
//! level, (sum + 4) / 9; nine is odd, so there are no ties. Median: the
//! fifth of nine (a 19-exchange sorting network). Source and destination
//! must not alias. No memory of its own.
#pragma once

#include "vision/image.hpp"

namespace app {
namespace vision {

void mean3x3(ConstGrayView src, GrayView dst);
void median3x3(ConstGrayView src, GrayView dst);
void mean3x3(ConstRgbView src, RgbView dst);
void median3x3(ConstRgbView src, RgbView dst);

}  // namespace vision
}  // namespace app
