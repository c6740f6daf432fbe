//! \file camera_model.hpp
//! Where a pixel lies on the floor: the thesis' camera model (section 3.3,
//! eqs. 3.15-3.20) and its inverse, for the localization pipeline's top view
//! and for the simulated camera, which renders through the same model.
//!
//! The model: a camera tilted by theta from the vertical; the 120 rows of
//! the image map to lines across the floor, each a trapezoid row whose width
//! grows with the distance (the isosceles trapezoid G1 G2 G3 G4 of Figure
//! 3.12); the 160 columns split each such line evenly (eq. 3.17).
//!
//! Frames (../shared/CONTRACTS.md section 3): the thesis' row i = 1..120 from
//! the top and column j = 1..160 from the left; i and j may be fractional
//! (pixel (i, j) covers i - 0.5 .. i + 0.5 and j - 0.5 .. j + 0.5). Floor
//! points come in the robot frame: x forward from the robot centre M, y to
//! the left, metres. C_P, the floor point below the focal point and the
//! origin of eqs. 3.19-3.20, lies mc_p_cm ahead of M. Image right is the
//! robot's right, so eq. 3.20's j_C (positive for j > 80) is -y.
#pragma once

namespace app {
namespace vision {

//! The thesis' geometry, measured on its robot (section 3.3).
struct ThesisCameraParams {
    double oc_cm = 160.0;    //!< |OC|: focal point to the centre O of the virtual image plane
    double okv_cm = 64.0;    //!< |OK_v| = |OF_v|: half the virtual image plane's height
    double g1g2_cm = 124.0;  //!< |G1 G2|: width of the floor area seen by the bottom row
    double ocp_cm = 113.0;   //!< |OC_P|: C_P to O, where the image centre meets the floor
    double theta_deg = 40.0; //!< tilt of the optical axis from the floor's normal
    double phi_deg = 24.0;   //!< the trapezoid's side angle (Figure 3.16)
    double mcp_cm = 27.0;    //!< |MC_P|: robot centre to C_P along the heading (eqs. 4.6-4.7)
    int rows = 120;          //!< the thesis' image size: eqs. 3.16-3.17's 60 and 80 are half of these
    int cols = 160;
};

struct FloorPoint {
    double x_m;  //!< forward of the robot centre
    double y_m;  //!< to the robot's left
};

class ThesisCamera {
public:
    explicit ThesisCamera(const ThesisCameraParams& params = ThesisCameraParams{});

    //! Eq. 3.19 without the C_P offset: distance along the floor from O of
    //! row i's floor line (negative below the image centre), cm.
    double row_offset_cm(double i) const;
    //! Eq. 3.19: i_C, distance of row i's floor line ahead of C_P, cm.
    double row_distance_cm(double i) const;
    //! Eq. 3.20's bracket: width of row i's floor line, cm.
    double row_width_cm(double i) const;

    //! Eqs. 3.18-3.20: the floor point seen at row i, column j. Always
    //! defined for rows inside the image (the horizon lies far above it).
    FloorPoint pixel_to_floor(double i, double j) const;

    //! The inverse: the (fractional) row and column where floor point `p`
    //! appears. False when it is outside the image (or behind the camera).
    bool floor_to_pixel(const FloorPoint& p, double* i, double* j) const;

    //! |OF| (section 3.3): O to the bottom row's floor line, cm.
    double of_cm() const { return m_of_cm; }
    const ThesisCameraParams& params() const { return m_params; }

private:
    ThesisCameraParams m_params;
    double m_cos_theta;
    double m_sin_theta;
    double m_tan_phi;
    double m_of_cm;
    double m_half_rows;
    double m_half_cols;
};

}  // namespace vision
}  // namespace app
