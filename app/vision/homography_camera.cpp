// The homography camera: see homography_camera.hpp.
#include "vision/homography_camera.hpp"

#include <cmath>

namespace app {
namespace vision {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

// Hartley's normalisation: translate the centroid to the origin and scale
// the mean distance to sqrt 2. Returns T with normalised = T * point.
Eigen::Matrix3d normaliser(const double* xs, const double* ys, int count) {
    double mx = 0.0;
    double my = 0.0;
    for (int k = 0; k < count; ++k) {
        mx += xs[k];
        my += ys[k];
    }
    mx /= count;
    my /= count;
    double mean_distance = 0.0;
    for (int k = 0; k < count; ++k) {
        mean_distance += std::hypot(xs[k] - mx, ys[k] - my);
    }
    mean_distance /= count;
    const double s = mean_distance > 0.0 ? std::sqrt(2.0) / mean_distance : 1.0;
    Eigen::Matrix3d t;
    t << s, 0.0, -s * mx, 0.0, s, -s * my, 0.0, 0.0, 1.0;
    return t;
}

// The floor points' x and y into fixed buffers, in batches, so the
// normaliser can read them as arrays: correspondences are few (a board).
constexpr int kMaxCorrespondences = 256;

}  // namespace

HomographyCamera::HomographyCamera()
    : m_floor_to_image(Eigen::Matrix3d::Identity()), m_image_to_floor(Eigen::Matrix3d::Identity()),
      m_rows(kFrameHeight), m_cols(kFrameWidth) {}

HomographyCamera HomographyCamera::from_matrix(const Eigen::Matrix3d& floor_to_image, int rows, int cols) {
    HomographyCamera camera;
    camera.m_floor_to_image = floor_to_image;
    camera.m_image_to_floor = floor_to_image.inverse();
    camera.m_rows = rows;
    camera.m_cols = cols;
    return camera;
}

HomographyCamera HomographyCamera::from_pinhole(const PinholeMount& m) {
    // Camera axes in the robot frame (x forward, y left, z up): the optical
    // axis z_c tilted from straight down towards the pan direction; image
    // columns grow along x_c (the robot's right when pan = 0); rows along
    // y_c = z_c x x_c (down the image).
    const double ct = std::cos(m.tilt_rad);
    const double st = std::sin(m.tilt_rad);
    const double cp = std::cos(m.pan_rad);
    const double sp = std::sin(m.pan_rad);
    const Eigen::Vector3d z_c(st * cp, st * sp, -ct);
    const Eigen::Vector3d x_c(sp, -cp, 0.0);
    const Eigen::Vector3d y_c = z_c.cross(x_c);
    Eigen::Matrix3d r;  // robot frame -> camera frame
    r.row(0) = x_c.transpose();
    r.row(1) = y_c.transpose();
    r.row(2) = z_c.transpose();
    const Eigen::Vector3d centre(m.x_m, m.y_m, m.height_m);
    Eigen::Matrix3d k;
    k << m.fx_px, 0.0, m.cj_px, 0.0, m.fy_px, m.ci_px, 0.0, 0.0, 1.0;
    // A floor point (X, Y, 0): p_c = R (P - C) = X r_1 + Y r_2 - R C.
    Eigen::Matrix3d extrinsic;
    extrinsic.col(0) = r.col(0);
    extrinsic.col(1) = r.col(1);
    extrinsic.col(2) = -(r * centre);
    return from_matrix(k * extrinsic, m.rows, m.cols);
}

bool HomographyCamera::estimate(const FloorPoint* floor, const double* i, const double* j, int count, int rows,
                                int cols) {
    if (count < 4 || count > kMaxCorrespondences) {
        return false;
    }
    double fx[kMaxCorrespondences];
    double fy[kMaxCorrespondences];
    for (int k = 0; k < count; ++k) {
        fx[k] = floor[k].x_m;
        fy[k] = floor[k].y_m;
    }
    const Eigen::Matrix3d t_floor = normaliser(fx, fy, count);
    const Eigen::Matrix3d t_image = normaliser(j, i, count);
    // The DLT: each correspondence gives two rows of A h = 0; accumulate A^T A.
    Matrix9d ata = Matrix9d::Zero();
    for (int k = 0; k < count; ++k) {
        const Eigen::Vector3d p = t_floor * Eigen::Vector3d(fx[k], fy[k], 1.0);
        const Eigen::Vector3d q = t_image * Eigen::Vector3d(j[k], i[k], 1.0);
        Vector9d a0;
        Vector9d a1;
        a0 << p.x(), p.y(), p.z(), 0.0, 0.0, 0.0, -q.x() * p.x(), -q.x() * p.y(), -q.x() * p.z();
        a1 << 0.0, 0.0, 0.0, p.x(), p.y(), p.z(), -q.y() * p.x(), -q.y() * p.y(), -q.y() * p.z();
        ata.noalias() += a0 * a0.transpose();
        ata.noalias() += a1 * a1.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Matrix9d> solver(ata);
    if (solver.info() != Eigen::Success) {
        return false;
    }
    // Degenerate input leaves more than one null direction.
    const Vector9d eigenvalues = solver.eigenvalues();
    if (eigenvalues(1) <= 1e-12 * eigenvalues(8)) {
        return false;
    }
    const Vector9d h = solver.eigenvectors().col(0);
    Eigen::Matrix3d hn;
    hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
    Eigen::Matrix3d full = t_image.inverse() * hn * t_floor;
    full /= full(2, 2);
    *this = from_matrix(full, rows, cols);
    return true;
}

bool HomographyCamera::pixel_to_floor(double i, double j, FloorPoint* point) const {
    const Eigen::Vector3d f = m_image_to_floor * Eigen::Vector3d(j, i, 1.0);
    // The pixel's ray must meet the floor in front of the camera: the
    // forward map of the floor point must give a positive w.
    if (std::fabs(f.z()) < 1e-15) {
        return false;
    }
    const FloorPoint p{f.x() / f.z(), f.y() / f.z()};
    const Eigen::Vector3d back = m_floor_to_image * Eigen::Vector3d(p.x_m, p.y_m, 1.0);
    if (back.z() <= 0.0) {
        return false;
    }
    *point = p;
    return true;
}

bool HomographyCamera::floor_to_pixel(const FloorPoint& p, double* i, double* j) const {
    const Eigen::Vector3d q = m_floor_to_image * Eigen::Vector3d(p.x_m, p.y_m, 1.0);
    if (q.z() <= 0.0) {
        return false;  // behind the camera
    }
    *j = q.x() / q.z();
    *i = q.y() / q.z();
    return *i >= 0.5 && *i <= m_rows + 0.5 && *j >= 0.5 && *j <= m_cols + 0.5;
}

}  // namespace vision
}  // namespace app
