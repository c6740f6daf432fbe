//! \file threshold.hpp
//! The threshold against the smoothed image, thesis eq. 2.13:
//! I_T = 1 where I_O <= I_S + offset, else 0, with I_S the mean-filtered
//! image (filters.hpp's mean3x3), so the threshold follows slow changes of
//! the illumination. Output is a 0/1 mask (image.hpp). No memory of its own.
#pragma once

#include "vision/image.hpp"

namespace app {
namespace vision {

//! Eq. 2.13 with the caller's smoothed image (same size as the original).
void threshold_smoothed(ConstGrayView original, ConstGrayView smoothed, int offset, GrayView out);
//! Eq. 2.13 with I_S = mean3x3(original), written to the caller's scratch.
void threshold_against_mean(ConstGrayView original, int offset, GrayView scratch, GrayView out);

}  // namespace vision
}  // namespace app
