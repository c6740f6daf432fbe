//! \file homography_camera.hpp
//! A calibrated camera model for a real mount, beside the thesis' model
//! (camera_model.hpp): the plane-to-plane homography between the floor and
//! the image of a pinhole camera.
//!
//! Frames as ThesisCamera (CONTRACTS section 3): the thesis' row i and
//! column j, 1-based and fractional, image right is the robot's right; floor
//! points in the robot frame (x forward from M, y left, metres). H maps the
//! floor point (x_m, y_m, 1) to the homogeneous pixel (j, i, 1).
//!
//! Two ways to build it:
//!  - from_pinhole(): intrinsics (focal lengths and principal point in
//!    pixels) and the mount: the focal point's floor position and height,
//!    the tilt of the optical axis from the vertical (ThesisCamera's theta)
//!    and the pan from the heading (positive to the left);
//!  - estimate(): the normalised direct linear transform (Hartley) from
//!    n >= 4 floor/pixel correspondences, e.g. a board's corners on the floor.
//! Fixed-size Eigen only (EIGEN_RUNTIME_NO_MALLOC is armed in the firmware):
//! the DLT accumulates the 9x9 normal matrix A^T A point by point and takes
//! its eigenvector of least eigenvalue. No memory beyond the object (144 B).
//!
//! The thesis' model is not a pinhole (its rows are linear in i on the
//! virtual plane, eq. 3.16, while the columns spread along a trapezoid,
//! eq. 3.20), so a homography fitted to it is an approximation: see the test.
#pragma once

#include <Eigen/Dense>

#include "vision/camera_model.hpp"
#include "vision/image.hpp"

namespace app {
namespace vision {

struct PinholeMount {
    double fx_px = 200.0;       //!< focal length along the columns, pixels
    double fy_px = 200.0;       //!< along the rows
    double cj_px = 80.5;        //!< principal point, column j (1-based)
    double ci_px = 60.5;        //!< principal point, row i (1-based)
    double x_m = 0.27;          //!< focal point's floor position ahead of M (C_P)
    double y_m = 0.0;           //!< ... and to the left
    double height_m = 1.0;      //!< focal point above the floor
    double tilt_rad = 0.6981;   //!< optical axis from the vertical (40 degrees)
    double pan_rad = 0.0;       //!< optical axis from the heading, to the left
    int rows = kFrameHeight;
    int cols = kFrameWidth;
};

class HomographyCamera {
public:
    HomographyCamera();
    static HomographyCamera from_pinhole(const PinholeMount& mount);
    //! From `count` >= 4 correspondences floor[k] <-> (i[k], j[k]). False
    //! (and the camera unchanged) if they are degenerate (three collinear
    //! points, fewer than four).
    bool estimate(const FloorPoint* floor, const double* i, const double* j, int count, int rows = kFrameHeight,
                  int cols = kFrameWidth);
    static HomographyCamera from_matrix(const Eigen::Matrix3d& floor_to_image, int rows, int cols);

    //! The floor point seen at row i, column j; false when that pixel looks
    //! above the horizon.
    bool pixel_to_floor(double i, double j, FloorPoint* point) const;
    //! Where a floor point appears; false when behind the camera or outside
    //! the image (pixel centres 1..rows, 1..cols, half a pixel either side).
    bool floor_to_pixel(const FloorPoint& p, double* i, double* j) const;

    const Eigen::Matrix3d& floor_to_image() const { return m_floor_to_image; }

private:
    Eigen::Matrix3d m_floor_to_image;
    Eigen::Matrix3d m_image_to_floor;
    int m_rows;
    int m_cols;
};

}  // namespace vision
}  // namespace app
