//! \file line_fit.hpp
//! Refining a Hough line beyond its bin (issue 5: "a least-squares fit of the
//! skeleton points near the line"), so the pose is not limited by the
//! accumulator's resolution.
//!
//! Total least squares: the line through the points' centroid along the
//! principal axis of their scatter (the eigenvector of the 2x2 covariance with
//! the larger eigenvalue); it minimises the perpendicular distances, unlike
//! y-on-x regression, so it works for lines of any direction.
#pragma once

#include <cstddef>

#include "localization/tape_pose.hpp"

namespace app {
namespace localization {

struct Point2 {
    double x_m;
    double y_m;
};

struct LineFit {
    Line line;           //!< normal form about the origin of the points' frame (C_P)
    size_t used_points;  //!< points within the band
    double rms_m;        //!< perpendicular RMS residual of the used points
    bool ok;             //!< at least min_points used and the scatter has a direction
};

//! Fits the points lying within `band_m` of `initial` (normal form about the
//! origin), keeping the normal on the same side as `initial` (rho >= 0).
LineFit refine_line(const Point2* points, size_t count, const Line& initial, double band_m, size_t min_points);

//! The same fit over points streamed one at a time (no buffer): the sums
//! of x, y, xx, yy, xy. For coordinates of a few metres the moments keep
//! their precision in doubles.
class LineFitAccumulator {
public:
    void add(double x_m, double y_m);
    size_t count() const { return m_count; }
    //! The fitted line (rho >= 0).
    LineFit fit(size_t min_points) const;

    //! The centroid and the scatter about it (sums of squared deviations).
    bool moments(double* mean_x, double* mean_y, double* sxx, double* syy, double* sxy) const;

private:
    size_t m_count = 0;
    double m_sx = 0.0, m_sy = 0.0, m_sxx = 0.0, m_syy = 0.0, m_sxy = 0.0;
};

//! Two lines known to be orthogonal, fitted together (beyond the thesis): the
//! green normal n and the red normal n turned by -90 degrees (tape_pose.hpp's
//! convention) minimise the sum of both point sets' squared perpendicular
//! distances. With C the scatter matrices, that sum is n' (C_green - C_red) n
//! + trace(C_red), so n is the eigenvector of the smaller eigenvalue of
//! C_green - C_red. Each set weighs by its own pixels, so a long tape carries
//! the direction of a short, clipped one. `green_guess` picks n's sign.
//! False if either set has fewer than min_points.
bool fit_orthogonal_pair(const LineFitAccumulator& green, const LineFitAccumulator& red, const Line& green_guess,
                         size_t min_points, Line* green_out, Line* red_out);

}  // namespace localization
}  // namespace app
