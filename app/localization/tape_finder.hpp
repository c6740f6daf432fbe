//! \file tape_finder.hpp
//! The localization pipeline on one frame (thesis sections 4.2-4.7): colour
//! classes (eqs. 4.1-4.2), 3x3 dilation, Xia's thinning, the top view
//! through the camera model (eqs. 3.18-3.20), the Hough transform, the
//! strongest line and its orthogonal partner within +/- Delta (section 4.6),
//! then the pose (eqs. 4.5-4.7, tape_pose.hpp).
//!
//! Beyond the thesis, where it is fragile:
//! - Colours: the thesis names the lines by their angles alone; here each
//!   line is named by the colours of the skeleton pixels on it, and a pair
//!   whose colours do not separate is refused rather than guessed.
//! - Precision: each line is refined past its Hough bin by a total least
//!   squares fit (line_fit.hpp) of every raw pixel of its own colour near it,
//!   projected to the floor: a tape's pixels lie symmetrically about its
//!   centre line, so their fit is the centre line, from hundreds of pixels
//!   rather than the skeleton's few dozen jagged ones. The Hough only has to
//!   find the lines (2 cm by 1 degree bins), not to measure them.
//! - The tapes are orthogonal, so they are fitted together: one direction
//!   for both, which a long tape carries for a short one the image's edge
//!   clips (a clipped patch's own axis is not the tape's direction).
//! Failure is an answer: `found` false with a fixed reason text.
//!
//! Memory: every buffer is inside the object (about 0.9 MB, dominated by
//! Xia's workspace and the Hough accumulator); declare it FW_STATIC.
//! configure() builds the tables once (the only place with trigonometry).
#pragma once

#include <cstdint>

#include "localization/line_fit.hpp"
#include "localization/tape_pose.hpp"
#include "vision/camera_model.hpp"
#include "vision/classify.hpp"
#include "vision/hough.hpp"
#include "vision/image.hpp"
#include "vision/thinning.hpp"
#include "vision/topview.hpp"

namespace app {
namespace localization {

struct TapeFinderConfig {
    vision::ThesisCameraParams camera;
    //! Pixels of each colour the raw frame must hold to try a fix: a tape
    //! cut to a sliver gives a line no fit can trust. (Conditions 4.3-4.4,
    //! with their 200 pixels, decide when the search stops; this is the
    //! floor below which a single frame is not worth the pipeline.)
    int min_tape_pixels = 60;
    //! Delta of section 4.6: the partner is sought 90 +/- 5 degrees away.
    double pair_delta_deg = 5.0;
    //! The Hough's rho bin, in top-view cells of 0.5 cm: 2 cm, about four
    //! times the skeleton's jitter on the floor, so a line's votes gather in
    //! one bin instead of spreading over several.
    double hough_rho_cells = 4.0;
    //! Skeleton points a Hough line needs: a skeleton pixel lands every 1-2 cm
    //! of tape on the floor, so 10 points are 10-20 cm of tape.
    int min_line_votes = 10;
    //! Pixels of the line's colour this close to its Hough line feed the fit:
    //! half the 5 cm tape width plus the Hough's own error (half a 2 cm bin
    //! and 1 degree over a metre). The other tape's pixels are excluded by
    //! colour, not by distance.
    double refine_band_cm = 4.5;
    int min_fit_points = 30;
    //! How far from exactly 90 degrees the refined normals may be.
    double orthogonal_tolerance_deg = 5.0;
    //! false: the thesis' assignment by angle alone (section 4.6's if statement).
    bool colour_assignment = true;
    //! Fit both tapes together as two orthogonal lines (line_fit.hpp); false:
    //! each on its own, then the orthogonality check below decides.
    bool joint_fit = true;
};

struct TapeFinderResult {
    bool found;
    const char* reason;          //!< "-" when found
    vision::ClassCounts counts;  //!< raw frame's red, green, blue pixels
    int skeleton_points;         //!< projected into the top view
    int red_line_votes;
    int green_line_votes;
    Line red;                    //!< refined, about C_P, metres
    Line green;
    double red_fit_rms_m;
    double green_fit_rms_m;
    Pose2 pose;                  //!< the robot centre in the tape frame
};

class TapeFinder {
public:
    //! Maximum skeleton points kept: a 160x120 skeleton of two tapes has a
    //! few hundred; 4096 leaves room for clutter without a big buffer.
    static constexpr int kMaxPoints = 4096;

    //! Whether configure() builds the top-view table: a firmware without a
    //! camera never looks at a frame, and the table (a camera model's
    //! inverse per pixel, 2.6 M instructions) was a fifth of b21r-sim's
    //! sonar-only start.
    enum class TopView {
        build,
        skip,
    };

    //! Builds the top-view table (unless `top_view` is skip) and the Hough
    //! tables. False if the camera geometry does not fit the top view or the
    //! accumulator. Without the table the finder must not be given a frame
    //! (find() and stage_project() assert it).
    bool configure(const TapeFinderConfig& config, TopView top_view = TopView::build);
    bool has_topview_table() const { return m_table_built; }

    //! The whole pipeline on a 160x120 frame.
    TapeFinderResult find(vision::ConstRgbView frame);

    // The stages one by one, in order, for b21r-vision's stage commands and
    // the per-stage benchmark. find() is exactly these.
    vision::ClassCounts stage_classify(vision::ConstRgbView frame);
    void stage_dilate();
    vision::ThinStats stage_thin();
    int stage_project();
    vision::OrthogonalPair stage_hough();
    TapeFinderResult stage_solve(const vision::ClassCounts& counts, const vision::OrthogonalPair& pair);

    vision::ConstGrayView tape_mask() const { return m_tape_mask.view(); }
    vision::ConstGrayView class_image() const { return m_classes.view(); }
    //! The dilated mask before stage_thin(), the skeleton after.
    vision::ConstGrayView skeleton() const { return m_work.view(); }
    const vision::HoughPoint* points() const { return m_points; }
    int point_count() const { return m_point_count; }
    const vision::HoughAccumulator& hough() const { return m_hough; }
    //! The camera model's per-pixel top-view cells (built by configure()),
    //! shared with the blue-obstacle pipeline.
    const vision::FrameTopViewTable& topview_table() const { return m_table; }
    const TapeFinderConfig& config() const { return m_config; }

private:
    TapeFinderConfig m_config;
    vision::FrameMask m_tape_mask;
    vision::FrameMask m_classes;
    vision::FrameMask m_work;
    vision::XiaFrameWorkspace m_xia;
    vision::FrameTopViewTable m_table;
    vision::HoughAccumulator m_hough;
    vision::HoughPoint m_points[kMaxPoints];
    uint8_t m_point_classes[kMaxPoints];
    int m_point_count;
    bool m_configured = false;
    bool m_table_built = false;
};

}  // namespace localization
}  // namespace app
