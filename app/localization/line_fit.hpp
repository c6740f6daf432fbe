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
    //! The fitted line, with `reference` choosing the normal's side (rho >= 0).
    LineFit fit(size_t min_points) const;

private:
    size_t m_count = 0;
    double m_sx = 0.0, m_sy = 0.0, m_sxx = 0.0, m_syy = 0.0, m_sxy = 0.0;
};

}  // namespace localization
}  // namespace app
