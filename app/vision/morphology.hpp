//! \file morphology.hpp
//! Erosion and dilation (thesis eqs. 2.6-2.7, section 4.3's 3x3 dilation).
//!
//! Eq. 2.7: the dilation of A by S is every pixel p where S, centred on p,
//! meets A; eq. 2.6: the erosion is every p where S, centred on p, lies
//! inside A. For grey images the same definitions read as the maximum and
//! the minimum over S (flat grey morphology), which is what cv::dilate and
//! cv::erode compute; on 0/1 masks both readings agree.
//!
//! Border: pixels outside the image never decide the result. Dilation treats
//! them as background, erosion as object, so a tape that leaves the frame is
//! not eaten at the border. This is OpenCV's default border for both
//! (morphologyDefaultBorderValue). The literal eq. 2.6 would count outside
//! pixels as background and erode the one-pixel frame; call erode() on an
//! image padded with zeros for that.
//!
//! The 3x3 square (the thesis' S) has a fast path for masks of 0/1: a
//! column OR/AND of three rows, then a row OR/AND of three neighbours, eight
//! pixels at a time in 64-bit words. Source and destination must not alias.
//! No memory of its own: one row of scratch on the stack (kMaxWidth bytes).
#pragma once

#include <cstdint>

#include "vision/image.hpp"

namespace app {
namespace vision {

//! Section 4.3's structuring element and its fast path: masks of 0 and 1 only.
void dilate3x3(ConstGrayView src, GrayView dst);
void erode3x3(ConstGrayView src, GrayView dst);

//! A structuring element up to kMaxSide x kMaxSide, odd sides, reference
//! point in the middle; cells != 0 belong to S.
struct StructuringElement {
    static constexpr int kMaxSide = 9;
    int width;
    int height;
    uint8_t cells[kMaxSide * kMaxSide];

    static StructuringElement box(int width, int height);
    //! The 4-neighbour cross (3x3 without its corners).
    static StructuringElement cross3x3();
    bool contains(int row, int col) const { return cells[row * kMaxSide + col] != 0; }
};

//! Eqs. 2.6-2.7 for any structuring element and any grey levels.
void dilate(ConstGrayView src, GrayView dst, const StructuringElement& element);
void erode(ConstGrayView src, GrayView dst, const StructuringElement& element);

}  // namespace vision
}  // namespace app
