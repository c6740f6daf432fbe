// Total-least-squares line refinement: see line_fit.hpp.
#include "localization/line_fit.hpp"

#include <cmath>

namespace app {
namespace localization {
namespace {

constexpr double kPi = 3.14159265358979323846;

double distance_to(const Line& line, const Point2& p) {
    return p.x_m * std::cos(line.theta_rad) + p.y_m * std::sin(line.theta_rad) - line.rho_m;
}

}  // namespace

LineFit refine_line(const Point2* points, size_t count, const Line& initial, double band_m, size_t min_points) {
    LineFit fit{initial, 0, 0.0, false};
    // First pass: the centroid of the points in the band.
    double sum_x = 0.0;
    double sum_y = 0.0;
    size_t used = 0;
    for (size_t k = 0; k < count; ++k) {
        if (std::fabs(distance_to(initial, points[k])) <= band_m) {
            sum_x += points[k].x_m;
            sum_y += points[k].y_m;
            ++used;
        }
    }
    if (used < min_points || used < 2) {
        fit.used_points = used;
        return fit;
    }
    const double mean_x = sum_x / static_cast<double>(used);
    const double mean_y = sum_y / static_cast<double>(used);
    // Second pass: the scatter about the centroid.
    double sxx = 0.0;
    double syy = 0.0;
    double sxy = 0.0;
    for (size_t k = 0; k < count; ++k) {
        if (std::fabs(distance_to(initial, points[k])) <= band_m) {
            const double dx = points[k].x_m - mean_x;
            const double dy = points[k].y_m - mean_y;
            sxx += dx * dx;
            syy += dy * dy;
            sxy += dx * dy;
        }
    }
    // The normal is the eigenvector of the smaller eigenvalue: its angle is
    // half the angle of (sxx - syy, 2 sxy), turned by 90 degrees.
    if (std::fabs(sxx - syy) < 1e-18 && std::fabs(sxy) < 1e-18) {
        fit.used_points = used;
        return fit;  // a blob, not a line: no direction to fit
    }
    const double direction = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
    double normal = direction + kPi / 2.0;
    double rho = mean_x * std::cos(normal) + mean_y * std::sin(normal);
    if (rho < 0.0) {
        normal += kPi;
        rho = -rho;
    }
    normal = std::fmod(normal, 2.0 * kPi);
    if (normal < 0.0) {
        normal += 2.0 * kPi;
    }
    fit.line = Line{normal, rho};
    // Residual: the smaller eigenvalue is the mean squared perpendicular distance.
    const double half_trace = 0.5 * (sxx + syy);
    const double half_gap = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
    const double smaller = half_trace - half_gap;
    fit.rms_m = std::sqrt((smaller > 0.0 ? smaller : 0.0) / static_cast<double>(used));
    fit.used_points = used;
    fit.ok = true;
    return fit;
}

void LineFitAccumulator::add(double x_m, double y_m) {
    ++m_count;
    m_sx += x_m;
    m_sy += y_m;
    m_sxx += x_m * x_m;
    m_syy += y_m * y_m;
    m_sxy += x_m * y_m;
}

bool LineFitAccumulator::moments(double* mean_x, double* mean_y, double* sxx, double* syy, double* sxy) const {
    if (m_count == 0) {
        return false;
    }
    const double n = static_cast<double>(m_count);
    *mean_x = m_sx / n;
    *mean_y = m_sy / n;
    *sxx = m_sxx - n * *mean_x * *mean_x;
    *syy = m_syy - n * *mean_y * *mean_y;
    *sxy = m_sxy - n * *mean_x * *mean_y;
    return true;
}

bool fit_orthogonal_pair(const LineFitAccumulator& green, const LineFitAccumulator& red, const Line& green_guess,
                         size_t min_points, Line* green_out, Line* red_out) {
    if (green.count() < min_points || red.count() < min_points) {
        return false;
    }
    double gx = 0, gy = 0, gxx = 0, gyy = 0, gxy = 0;
    double rx = 0, ry = 0, rxx = 0, ryy = 0, rxy = 0;
    (void)green.moments(&gx, &gy, &gxx, &gyy, &gxy);
    (void)red.moments(&rx, &ry, &rxx, &ryy, &rxy);
    // D = C_green - C_red; the normal of the smaller eigenvalue is at half the
    // angle of (dxx - dyy, 2 dxy), turned by 90 degrees (as in fit()).
    const double dxx = gxx - rxx;
    const double dyy = gyy - ryy;
    const double dxy = gxy - rxy;
    double normal = 0.5 * std::atan2(2.0 * dxy, dxx - dyy) + kPi / 2.0;
    if (std::cos(normal - green_guess.theta_rad) < 0.0) {
        normal += kPi;  // the side the Hough saw the green line on
    }
    const double c = std::cos(normal);
    const double s = std::sin(normal);
    // Green: normal n; red: n turned by -90 degrees, i.e. (sin, -cos).
    double green_rho = gx * c + gy * s;
    double red_rho = rx * s - ry * c;
    double green_theta = normal;
    double red_theta = normal - kPi / 2.0;
    if (green_rho < 0.0) {
        green_rho = -green_rho;
        green_theta += kPi;
    }
    if (red_rho < 0.0) {
        red_rho = -red_rho;
        red_theta += kPi;
    }
    auto wrap = [](double a) {
        a = std::fmod(a, 2.0 * kPi);
        return a < 0.0 ? a + 2.0 * kPi : a;
    };
    *green_out = Line{wrap(green_theta), green_rho};
    *red_out = Line{wrap(red_theta), red_rho};
    return true;
}

LineFit LineFitAccumulator::fit(size_t min_points) const {
    LineFit result{Line{0.0, 0.0}, m_count, 0.0, false};
    if (m_count < min_points || m_count < 2) {
        return result;
    }
    const double n = static_cast<double>(m_count);
    const double mean_x = m_sx / n;
    const double mean_y = m_sy / n;
    // The scatter about the centroid, from the raw moments.
    const double sxx = m_sxx - n * mean_x * mean_x;
    const double syy = m_syy - n * mean_y * mean_y;
    const double sxy = m_sxy - n * mean_x * mean_y;
    if (std::fabs(sxx - syy) < 1e-18 && std::fabs(sxy) < 1e-18) {
        return result;
    }
    double normal = 0.5 * std::atan2(2.0 * sxy, sxx - syy) + kPi / 2.0;
    double rho = mean_x * std::cos(normal) + mean_y * std::sin(normal);
    if (rho < 0.0) {
        normal += kPi;
        rho = -rho;
    }
    normal = std::fmod(normal, 2.0 * kPi);
    if (normal < 0.0) {
        normal += 2.0 * kPi;
    }
    const double half_gap = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
    const double smaller = 0.5 * (sxx + syy) - half_gap;
    result.line = Line{normal, rho};
    result.rms_m = std::sqrt((smaller > 0.0 ? smaller : 0.0) / n);
    result.ok = true;
    return result;
}

}  // namespace localization
}  // namespace app
