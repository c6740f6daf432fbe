//! \file thinning.hpp
//! Xia's skeletonization (thesis section 3.2.1, used in section 4.4): the
//! fire-front thinning of the dilated tape mask before the top view and the
//! Hough transform.
//!
//! Calling rate: once per camera frame (the localization pipeline), on a
//! 0/1 mask (0 = white/background, 1 = black/object: Xia's convention,
//! image.hpp). The mask is thinned in place; the pixels left are the
//! skeleton.
//!
//! Memory: none of its own. The caller owns an XiaWorkspaceT (declare it
//! FW_STATIC in the firmware): a zero-framed copy of the image (so the
//! contour tracer never leaves the buffer), and the two statically allocated
//! linked lists of the thesis, BorderPoint (the contour pixels) and
//! ContoursStartPoints (the contours), as fixed node pools sized for the
//! worst case image of the workspace's capacity (between passes the contour
//! pool holds the next pass's trace starts instead). Sizes (x86-64, GCC 12):
//! XiaFrameWorkspace (160x120) 425,914 bytes, 23% of hal::kPoolBudget_bytes;
//! XiaWorkspace (640x480) 13,235,384 bytes, for host tools and benchmarks
//! only (its pools are far beyond the firmware's 1.78 MiB).
//!
//! Budget: the localization pipeline has 150 us per 160x120 frame; thinning
//! is its largest stage (tests/bench/bench_thinning.cpp measures it).
//!
//! The algorithm, per pass (thesis steps 2-5):
//!   2. find the white->black transitions not yet on a traced contour and
//!      trace each contour (8-connected object, counterclockwise, object on
//!      the left), incrementing every visited pixel;
//!   3. walk each contour: increment the associated points AP(P_i) of every
//!      border pixel (eq. 3.9), and give extremity pixels (Fig. 3.8) value 3;
//!   4. peel: border pixels whose value is 2 become white;
//!   5. repeat while some object is not thin (has an interior pixel).
//! The image is raster-scanned for transitions once, as it is copied in;
//! after that a pass finds them on the previous pass's contours (only
//! pixels on them are peeled, so every new transition is on them or next
//! to them), so a pass costs the length of the contours, not the image's
//! area, and the result is the scan's, bit for bit
//! (tests/unit/app/thinning_reference_test.cpp).
//! Extremity pixels stay skeleton in later passes; every other pixel is
//! judged afresh by each pass. Then, as an addition to the thesis (whose loop
//! stops at "thin", which allows two-pixel-wide lines), a finishing sweep
//! deletes simple pixels of 2x2 blocks so the skeleton is one pixel wide.
//! thinning.cpp documents every rule reconstructed from the missing figures.
//!
//! Step 1 of the thesis (threshold and dilate) is not done here: the
//! pipeline's morphology stage does it before calling xia_thin.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "vision/image.hpp"

namespace app {
namespace vision {

//! What one xia_thin call did.
struct ThinStats {
    int passes = 0;           //!< Xia passes run (steps 2-4, each peeling)
    int peeled_pixels = 0;    //!< pixels removed by step 4, all passes
    int narrowed_pixels = 0;  //!< pixels removed by the one-pixel-width finish
    int pixels_removed = 0;   //!< peeled_pixels + narrowed_pixels
    bool converged = false;   //!< stopped because the objects were thin (or a pass changed nothing), not at the pass bound
};

struct XiaOptions {
    //! Run the finishing sweep that removes the second pixel of two-pixel-
    //! wide parts (the thesis stops at "thin", which allows them).
    bool one_pixel_wide = true;
    //! Pass bound; negative: the default max(width, height) / 2 + 1 (each
    //! pass peels one layer from every side, so no object needs more).
    int max_passes = -1;
};

namespace xia_detail {

//! The worst case number of contour pixels (with repeats) of one pass in a
//! w x h image: every visit of the tracer starts from a distinct black-white
//! 4-adjacent pixel pair (see thinning.cpp, trace_contour), and a w x h
//! image has (w + 1) h + w (h + 1) such pairs counting the zero frame. A
//! checkerboard reaches it.
constexpr size_t max_border_points(int width, int height) {
    return 2u * static_cast<size_t>(width) * static_cast<size_t>(height) + static_cast<size_t>(width) +
           static_cast<size_t>(height);
}
//! Every contour has at least four pixel pairs (a lone pixel or a one-pixel
//! hole), so there are at most a quarter as many contours as pairs.
constexpr size_t max_contours(int width, int height) { return max_border_points(width, height) / 4u + 1u; }

//! The thesis' BorderPoint (section 3.2.1): one contour pixel and its
//! neighbours on the contour. The pixel is held as its offset in the
//! zero-framed work image instead of (x, y) (the same information, one add
//! per neighbour instead of a multiply), and the links are pool indices
//! instead of pointers. The thesis' `value` is not copied here: it lives in
//! the image matrix, as the thesis' steps 2-4 describe ("the corresponding
//! cell ... is incremented"). `direction_to_next` is the chain code of the
//! step to the next pixel (n_0..n_7 of Figure 3.3), kept from the trace so
//! step 3 need not recompute it; kIsolated for a one-pixel object.
//! `associated_directions`: bit k set if step 3 incremented the 4-neighbour
//! n_{2k} (so the reset after peeling touches only those).
template <typename Index>
struct BorderPoint {
    Index offset;
    Index next_border_point;
    Index previous_border_point;
    uint8_t direction_to_next;
    uint8_t associated_directions;
};

//! The thesis' ContoursStartPoints: one contour, linked to its neighbours.
//! `thinned`: in the last pass no pixel of this contour had an interior
//! 4-neighbour on its side.
template <typename Index>
struct ContoursStartPoints {
    Index first_border_point;
    Index point_count;  // not in the thesis: the list is circular, this bounds the walk
    Index next_contour;
    Index previous_contour;
    bool thinned;
};

//! 16-bit links when every index fits (the 160x120 workspace), else 32-bit.
template <int MaxWidth, int MaxHeight>
using IndexFor = typename std::conditional<(max_border_points(MaxWidth, MaxHeight) < 0xFFFFu &&
                                            static_cast<size_t>(MaxWidth + 2) * static_cast<size_t>(MaxHeight + 2) <
                                                0xFFFFu),
                                           uint16_t, uint32_t>::type;

}  // namespace xia_detail

//! Everything xia_thin needs for images up to MaxWidth x MaxHeight. Declare
//! it FW_STATIC (or static in tools and tests): it is large.
template <int MaxWidth, int MaxHeight>
struct XiaWorkspaceT {
    using Index = xia_detail::IndexFor<MaxWidth, MaxHeight>;
    static constexpr int kMaxWidth = MaxWidth;
    static constexpr int kMaxHeight = MaxHeight;
    //! The work image has a one-pixel zero frame on every side.
    static constexpr size_t kImagePixels = static_cast<size_t>(MaxWidth + 2) * static_cast<size_t>(MaxHeight + 2);
    static constexpr size_t kMaxBorderPoints = xia_detail::max_border_points(MaxWidth, MaxHeight);
    static constexpr size_t kMaxContours = xia_detail::max_contours(MaxWidth, MaxHeight);

    uint8_t image[kImagePixels];
    xia_detail::BorderPoint<Index> border_points[kMaxBorderPoints];
    xia_detail::ContoursStartPoints<Index> contours[kMaxContours];
};

//! For 160x120 frames: the firmware's workspace.
using XiaFrameWorkspace = XiaWorkspaceT<kFrameWidth, kFrameHeight>;
//! For anything up to 640x480 (tools, the scaling benchmark).
using XiaWorkspace = XiaWorkspaceT<kMaxWidth, kMaxHeight>;

//! Thins `mask` in place with Xia's method. Input: any nonzero pixel is
//! black (object). Output: 0/1, the skeleton; it is a subset of the input,
//! has as many 8-connected objects and 4-connected holes, and keeps the end
//! pixels of thin curves. The mask must fit the workspace (FW_ASSERT).
ThinStats xia_thin(GrayView mask, XiaFrameWorkspace& workspace, const XiaOptions& options = XiaOptions{});
ThinStats xia_thin(GrayView mask, XiaWorkspace& workspace, const XiaOptions& options = XiaOptions{});

}  // namespace vision
}  // namespace app
