//! \file hough.hpp
//! The (rho, theta) Hough transform of thesis section 3.4 and section 4.6's
//! search for two orthogonal lines.
//!
//! A point (x, y) votes for every line rho = x cos(theta) + y sin(theta)
//! through it (eqs. 3.21-3.22). The thesis allows two equivalent ranges:
//! theta in [0, pi) with signed rho, or theta in [0, 2 pi) with rho >= 0.
//! The accumulator stores the first (half the cells, and every point votes
//! once per stored angle, branch-free); the second is a view of it, since
//! (theta + pi, rho) is (theta, -rho). Section 4.6 works in that view:
//! votes_full_circle(), to_full_circle(), find_orthogonal_pair().
//!
//! Points are integers in the caller's units: top-view cells (0.5 cm) with
//! the origin at C_P (topview.hpp) for localization, or pixels (x = column,
//! y = row, origin at the top-left pixel, as OpenCV and CONTRACTS section 2)
//! for image-space use. rho is in point units; rho bin b is the rho range
//! (b - 0.5, b + 0.5] * rho_step, theta bin t is t * theta_step.
//!
//! Memory: the accumulator object owns kHoughMaxCells 16-bit counters
//! (256 KiB) and its angle tables; declare it FW_STATIC. Each angle row keeps
//! only the rho range that the configured point box can reach, so the
//! 160x120 image needs 32 k cells, the top view 110 k, 640x480 at 1 degree
//! 128 k. Cost: clear() is a memset of the used cells; vote() is one multiply
//! pair, a truncation and an increment per point per angle; the strongest
//! cell is tracked while voting, so finding it needs no scan.
#pragma once

#include <cstdint>

#include "vision/image.hpp"

namespace app {
namespace vision {

constexpr double kHoughPi = 3.14159265358979323846;

struct HoughPoint {
    int16_t x;
    int16_t y;
};

//! The accumulator's geometry.
struct HoughConfig {
    double theta_step_rad = kHoughPi / 180.0;  //!< 1 degree
    double rho_step = 1.0;                     //!< point units per rho bin
    //! The box every point lies in (inclusive, point units): it bounds rho.
    int x_min = 0;
    int x_max = kFrameWidth - 1;
    int y_min = 0;
    int y_max = kFrameHeight - 1;
};

//! Image-space use (CONTRACTS section 2's `b21r-vision hough`): pixels of a
//! width x height image, 1 degree, 1 pixel.
HoughConfig image_hough_config(int width, int height);

//! One accumulator cell. In the stored half-circle view theta is in [0, pi)
//! and rho is signed; in the full-circle view theta is in [0, 2 pi), rho >= 0.
struct HoughPeak {
    int theta_bin;
    int rho_bin;
    double theta_rad;
    double rho;  //!< point units
    int votes;
};

constexpr int kHoughMaxThetaBins = 720;    //!< 0.25 degree over [0, pi)
constexpr int kHoughMaxCells = 128 * 1024;  //!< 256 KiB of 16-bit counters
constexpr int kHoughMaxVotesPerCell = 65535;

class HoughAccumulator {
public:
    //! Sets the geometry and clears. False (and unchanged) if the angle
    //! tables or the cells would not fit the static capacity.
    bool configure(const HoughConfig& config);
    void clear();

    //! Votes with `count` points; returns how many were accepted. Points
    //! outside the configured box are a programming error. Once the total
    //! would exceed kHoughMaxVotesPerCell (a counter could overflow) further
    //! points are refused.
    int vote(const HoughPoint* points, int count);
    //! Image-space voting: every nonzero pixel, x = column, y = row.
    int vote_mask(ConstGrayView mask);

    int theta_bins() const { return m_theta_bins; }
    int cells_used() const { return m_cells; }
    int points_voted() const { return m_points; }
    const HoughConfig& config() const { return m_config; }

    //! Half-circle view: theta_bin in [0, theta_bins()), any rho bin (0 if unreached).
    int votes(int theta_bin, int rho_bin) const;
    //! Full-circle view: theta_bin in [0, 2 theta_bins()), rho_bin >= 0.
    int votes_full_circle(int theta_bin, int rho_bin) const;
    //! The reachable rho bins of a stored angle row.
    int rho_min_bin(int theta_bin) const { return m_rho_lo[theta_bin]; }
    int rho_max_bin(int theta_bin) const { return m_rho_hi[theta_bin]; }
    //! The counters of a stored angle row, rho_min_bin() first.
    const uint16_t* row_votes(int theta_bin) const {
        // The index summed first: m_row_base alone may point before the
        // array (its bias), and a pointer out of its array is undefined even
        // on the way to a valid one (found by make fuzz's UBSan).
        return m_votes + (m_row_base[theta_bin] + kRowBaseBias + m_rho_lo[theta_bin]);
    }
    static constexpr int kRowBaseBias = 8192;  //!< see hough.cpp's kRhoBias

    //! The strongest cell (half-circle view), tracked while voting: the first
    //! to reach the maximum count. votes == 0 when nothing was voted.
    HoughPeak strongest() const;

    //! Strongest `max_peaks` local maxima with at least `min_votes`, strongest
    //! first (half-circle view). A cell is a peak when no cell within
    //! +/- nms_theta_bins and +/- nms_rho_bins beats it (ties: the earlier
    //! cell in scan order wins); the neighbourhood wraps from theta = pi back
    //! to 0 with rho negated. Scans every used cell: for tools, not the loop.
    int find_peaks(HoughPeak* peaks, int max_peaks, int min_votes, int nms_theta_bins = 1, int nms_rho_bins = 1) const;

    //! A cell of either view with its angle and distance filled in.
    HoughPeak make_peak(int theta_bin, int rho_bin) const;
    HoughPeak make_peak_full_circle(int theta_bin, int rho_bin) const;

private:
    HoughConfig m_config{};
    int m_theta_bins = 0;
    int m_cells = 0;
    int m_points = 0;
    int m_best_votes = 0;
    int m_best_theta = 0;
    int m_best_rho = 0;
    // Padded to a multiple of 4 angles: vote() computes four at a time.
    float m_cos[kHoughMaxThetaBins + 4] = {};  // cos(theta) / rho_step
    float m_sin[kHoughMaxThetaBins + 4] = {};
    int32_t m_row_base[kHoughMaxThetaBins + 4] = {};  // cell index of rho bin 0 minus kRhoBias
    int16_t m_rho_lo[kHoughMaxThetaBins] = {};
    int16_t m_rho_hi[kHoughMaxThetaBins] = {};
    // Not zeroed here: configure() clears the cells it uses, and nothing
    // reads a vote before it (a 256 KB fill at every start faulted 64 pages
    // that a run without the camera never touches; static storage is zero
    // anyway).
    uint16_t m_votes[kHoughMaxCells];
};

//! Converts a half-circle peak to the full-circle view (rho >= 0).
HoughPeak to_full_circle(const HoughAccumulator& hough, const HoughPeak& peak);

//! Section 4.6: the strongest line, the strongest cell in each of the two
//! windows theta_max - 90 deg +/- delta and theta_max + 90 deg +/- delta
//! (full-circle view, wrapping at 0 / 360 degrees), the larger of the two
//! (the minus window on a tie), and the thesis' assignment: if the second
//! line lies in the minus window it is green and the strongest red,
//! otherwise the strongest is green and the second red.
struct OrthogonalPair {
    bool found;             //!< both lines have at least min_votes
    HoughPeak strongest;    //!< H(theta_max, rho_max), full-circle view
    HoughPeak second;       //!< H(theta_l-max, rho_l-max), full-circle view
    bool second_in_minus_window;
    HoughPeak red;
    HoughPeak green;
};
OrthogonalPair find_orthogonal_pair(const HoughAccumulator& hough, double delta_rad = 5.0 * kHoughPi / 180.0,
                                    int min_votes = 1);

//! Colour-aware assignment (not in the thesis): keeps the pair's lines but
//! names red the one that more red points lie on (within tolerance_rho of
//! it), using each point's class bits (classify.hpp). Falls back to the
//! thesis' assignment when the counts tie. `classes[k]` belongs to points[k].
OrthogonalPair assign_pair_by_colour(const OrthogonalPair& pair, const HoughPoint* points, const uint8_t* classes,
                                     int count, double tolerance_rho);

}  // namespace vision
}  // namespace app
