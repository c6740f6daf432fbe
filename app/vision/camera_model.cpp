// The thesis' camera model: see camera_model.hpp.
#include "vision/camera_model.hpp"

#include <cmath>

namespace app {
namespace vision {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCmPerM = 100.0;

double radians(double degrees) { return degrees * kPi / 180.0; }

}  // namespace

ThesisCamera::ThesisCamera(const ThesisCameraParams& params)
    : m_params(params),
      m_cos_theta(std::cos(radians(params.theta_deg))),
      m_sin_theta(std::sin(radians(params.theta_deg))),
      m_tan_phi(std::tan(radians(params.phi_deg))),
      m_of_cm(0.0),
      m_half_rows(params.rows / 2.0),
      m_half_cols(params.cols / 2.0) {
    // |OF| = |OC_P| - i_C at i = 120 (section 3.3): the bottom row lies |OF|
    // behind O, i.e. -row_offset_cm(120).
    m_of_cm = -row_offset_cm(params.rows);
}

double ThesisCamera::row_offset_cm(double i) const {
    // Eq. 3.18 (= 3.16): the row's signed height on the virtual image plane.
    const double op_cm = m_params.okv_cm * (m_half_rows - i) / m_half_rows;
    // Eq. 3.15: projected onto the floor through the focal point.
    return m_params.oc_cm * op_cm / (m_params.oc_cm * m_cos_theta - op_cm * m_sin_theta);
}

double ThesisCamera::row_distance_cm(double i) const { return row_offset_cm(i) + m_params.ocp_cm; }

double ThesisCamera::row_width_cm(double i) const {
    // Eq. 3.20: |H1 H2| = |G1 G2| + 2 |F P_Ri| tan(phi), |F P_Ri| = |OF| + OP_Ri.
    return m_params.g1g2_cm + 2.0 * (m_of_cm + row_offset_cm(i)) * m_tan_phi;
}

FloorPoint ThesisCamera::pixel_to_floor(double i, double j) const {
    const double i_c_cm = row_distance_cm(i);                              // eq. 3.19
    const double j_c_cm = row_width_cm(i) / m_params.cols * (j - m_half_cols);  // eq. 3.20
    return FloorPoint{(m_params.mcp_cm + i_c_cm) / kCmPerM, -j_c_cm / kCmPerM};
}

bool ThesisCamera::floor_to_pixel(const FloorPoint& p, double* i, double* j) const {
    // Inverting eq. 3.15: with D = OP_R, D (|OC| cos t - OP sin t) = |OC| OP,
    // so OP = D |OC| cos t / (|OC| + D sin t).
    const double d_cm = p.x_m * kCmPerM - m_params.mcp_cm - m_params.ocp_cm;
    const double denominator = m_params.oc_cm + d_cm * m_sin_theta;
    if (denominator <= 0.0) {
        return false;  // behind the camera's focal plane
    }
    const double op_cm = d_cm * m_params.oc_cm * m_cos_theta / denominator;
    const double row = m_half_rows - op_cm * m_half_rows / m_params.okv_cm;  // inverting eq. 3.18
    const double width_cm = m_params.g1g2_cm + 2.0 * (m_of_cm + d_cm) * m_tan_phi;
    if (width_cm <= 0.0) {
        return false;
    }
    const double col = m_half_cols + (-p.y_m * kCmPerM) * m_params.cols / width_cm;  // inverting eq. 3.20
    *i = row;
    *j = col;
    // Inside the image: pixel centres 1..rows, each half a pixel wide either side.
    return row >= 0.5 && row <= m_params.rows + 0.5 && col >= 0.5 && col <= m_params.cols + 0.5;
}

}  // namespace vision
}  // namespace app
