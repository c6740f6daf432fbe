// The localization pipeline: see tape_finder.hpp.
#include "localization/tape_finder.hpp"

#include <cmath>

#include "vision/morphology.hpp"

namespace app {
namespace localization {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCellToM = vision::kTopViewCell_cm / 100.0;

double radians(double degrees) { return degrees * kPi / 180.0; }

Line line_of(const vision::HoughPeak& peak) { return Line{peak.theta_rad, peak.rho * kCellToM}; }


// How many points of each colour lie within `band_m` of `line`.
void colours_on(const Line& line, const vision::HoughPoint* points, const uint8_t* classes, int count, double band_m,
                int* red, int* green) {
    const double c = std::cos(line.theta_rad);
    const double s = std::sin(line.theta_rad);
    *red = 0;
    *green = 0;
    for (int k = 0; k < count; ++k) {
        const double d = points[k].x * kCellToM * c + points[k].y * kCellToM * s - line.rho_m;
        if (std::fabs(d) <= band_m) {
            *red += (classes[k] & vision::kClassRed) != 0 ? 1 : 0;
            *green += (classes[k] & vision::kClassGreen) != 0 ? 1 : 0;
        }
    }
}

TapeFinderResult failed(const vision::ClassCounts& counts, int points, const char* reason) {
    TapeFinderResult result{};
    result.found = false;
    result.reason = reason;
    result.counts = counts;
    result.skeleton_points = points;
    return result;
}

}  // namespace

bool TapeFinder::configure(const TapeFinderConfig& config, TopView top_view) {
    m_config = config;
    m_configured = false;
    m_table_built = false;
    const vision::ThesisCamera camera(config.camera);
    if (config.camera.cols != vision::kFrameWidth || config.camera.rows != vision::kFrameHeight) {
        return false;
    }
    if (top_view == TopView::build) {
        (void)vision::build_topview_table(camera, &m_table);
        m_table_built = true;
    }
    vision::HoughConfig hough = vision::topview_hough_config();
    hough.rho_step = config.hough_rho_cells;
    m_configured = m_hough.configure(hough);
    m_point_count = 0;
    return m_configured;
}

vision::ClassCounts TapeFinder::stage_classify(vision::ConstRgbView frame) {
    FW_ASSERT(frame.same_size(vision::kFrameWidth, vision::kFrameHeight));
    vision::ClassifyOutputs outputs;
    outputs.tape_mask = m_tape_mask.view();
    outputs.class_image = m_classes.view();
    return vision::classify(frame, outputs);  // section 4.2: red and green pixels are black (1)
}

void TapeFinder::stage_dilate() { vision::dilate3x3(m_tape_mask.view(), m_work.view()); }  // section 4.3

vision::ThinStats TapeFinder::stage_thin() { return vision::xia_thin(m_work.view(), m_xia); }  // section 4.4

int TapeFinder::stage_project() {
    FW_ASSERT(m_table_built);
    // Section 4.5: each skeleton pixel to its top-view cell, with the colour
    // of the raw pixel under it (a skeleton pixel the dilation added has
    // none, and then names no line).
    m_point_count = vision::project_to_points(m_work.view(), vision::view_of(m_table), m_points, kMaxPoints,
                                              m_classes.view(), m_point_classes);
    return m_point_count;
}

vision::OrthogonalPair TapeFinder::stage_hough() {
    m_hough.clear();
    (void)m_hough.vote(m_points, m_point_count);
    vision::OrthogonalPair pair =
        vision::find_orthogonal_pair(m_hough, radians(m_config.pair_delta_deg), m_config.min_line_votes);
    return pair;
}

TapeFinderResult TapeFinder::stage_solve(const vision::ClassCounts& counts, const vision::OrthogonalPair& pair) {
    if (!pair.found) {
        return failed(counts, m_point_count, "no pair of orthogonal lines in the skeleton");
    }
    const double band_m = m_config.refine_band_cm / 100.0;
    vision::HoughPeak red_peak = pair.red;
    vision::HoughPeak green_peak = pair.green;
    if (m_config.colour_assignment) {
        // Name each line by the colours of the points on it; refuse a pair
        // whose colours do not separate.
        int a_red = 0;
        int a_green = 0;
        int b_red = 0;
        int b_green = 0;
        colours_on(line_of(pair.strongest), m_points, m_point_classes, m_point_count, band_m, &a_red, &a_green);
        colours_on(line_of(pair.second), m_points, m_point_classes, m_point_count, band_m, &b_red, &b_green);
        const bool strongest_is_red = a_red > a_green && b_green > b_red;
        const bool strongest_is_green = a_green > a_red && b_red > b_green;
        if (!strongest_is_red && !strongest_is_green) {
            return failed(counts, m_point_count, "the two lines' colours do not tell red from green");
        }
        red_peak = strongest_is_red ? pair.strongest : pair.second;
        green_peak = strongest_is_red ? pair.second : pair.strongest;
    }
    TapeFinderResult result{};
    result.counts = counts;
    result.skeleton_points = m_point_count;
    result.red_line_votes = red_peak.votes;
    result.green_line_votes = green_peak.votes;
    // Each line refined with its own colour's raw pixels near it (the other
    // tape's pixels near the corner would bias it).
    const Line red_guess = line_of(red_peak);
    const Line green_guess = line_of(green_peak);
    const double red_c = std::cos(red_guess.theta_rad);
    const double red_s = std::sin(red_guess.theta_rad);
    const double green_c = std::cos(green_guess.theta_rad);
    const double green_s = std::sin(green_guess.theta_rad);
    LineFitAccumulator red_sums;
    LineFitAccumulator green_sums;
    const vision::ConstGrayView classes = m_classes.view();
    for (int row = 0; row < classes.height; ++row) {
        const uint8_t* class_row = classes.row_pointer(row);
        const vision::HoughPoint* cell_row = m_table.cells + row * m_table.width;
        for (int col = 0; col < classes.width; ++col) {
            const uint8_t pixel_class = class_row[col];
            if ((pixel_class & (vision::kClassRed | vision::kClassGreen)) == 0 ||
                cell_row[col].x == vision::kTopViewOutside) {
                continue;
            }
            const double x = cell_row[col].x * kCellToM;
            const double y = cell_row[col].y * kCellToM;
            if ((pixel_class & vision::kClassRed) != 0) {
                if (std::fabs(x * red_c + y * red_s - red_guess.rho_m) <= band_m) {
                    red_sums.add(x, y);
                }
            } else if (std::fabs(x * green_c + y * green_s - green_guess.rho_m) <= band_m) {
                green_sums.add(x, y);
            }
        }
    }
    LineFit red_fit = red_sums.fit(static_cast<size_t>(m_config.min_fit_points));
    LineFit green_fit = green_sums.fit(static_cast<size_t>(m_config.min_fit_points));
    if (red_fit.ok && green_fit.ok && m_config.joint_fit) {
        // Each line's own fit is kept for its residual; the pose takes the
        // joint orthogonal fit, whose direction the longer tape dominates.
        Line green_joint{};
        Line red_joint{};
        if (fit_orthogonal_pair(green_sums, red_sums, green_guess, static_cast<size_t>(m_config.min_fit_points),
                                &green_joint, &red_joint)) {
            green_fit.line = green_joint;
            red_fit.line = red_joint;
        }
    }
    if (!red_fit.ok || !green_fit.ok) {
        return failed(counts, m_point_count, red_fit.ok ? "too few green pixels along the green line"
                                                        : "too few red pixels along the red line");
    }
    result.red = red_fit.line;
    result.green = green_fit.line;
    result.red_fit_rms_m = red_fit.rms_m;
    result.green_fit_rms_m = green_fit.rms_m;
    const TapePoseResult pose = pose_from_tapes(green_fit.line, red_fit.line, m_config.camera.mcp_cm / 100.0,
                                                radians(m_config.orthogonal_tolerance_deg));
    if (pose.error != TapePoseError::none) {
        result.found = false;
        result.reason = tape_pose_error_text(pose.error);
        return result;
    }
    result.found = true;
    result.reason = "-";
    result.pose = pose.pose;
    return result;
}

TapeFinderResult TapeFinder::find(vision::ConstRgbView frame) {
    FW_ASSERT(m_configured && m_table_built);
    const vision::ClassCounts counts = stage_classify(frame);
    const bool red_seen = counts.red >= m_config.min_tape_pixels;
    const bool green_seen = counts.green >= m_config.min_tape_pixels;
    if (!red_seen || !green_seen) {
        return failed(counts, 0,
                      red_seen ? "only the red tape in view"
                               : (green_seen ? "only the green tape in view" : "no tape in view"));
    }
    stage_dilate();
    (void)stage_thin();
    (void)stage_project();
    return stage_solve(counts, stage_hough());
}

}  // namespace localization
}  // namespace app
