// The Hough transform and the orthogonal-pair search: see hough.hpp.
#include "vision/hough.hpp"

#include <cmath>
#include <cstring>

#include "vision/classify.hpp"

namespace app {
namespace vision {
namespace {

// rho is turned into a bin by truncating rho / rho_step + kRhoBias, which is
// floor(rho / rho_step + 0.5) (round half up) as long as the sum stays
// positive: the bias keeps it so for every |rho bin| < kRhoBiasBins. A float
// near 8192 still resolves 0.001 of a bin.
constexpr int kRhoBiasBins = HoughAccumulator::kRowBaseBias;
constexpr float kRhoBias = 8192.5f;
// Points are voted in batches whose bin indices are computed first (a loop
// the compiler vectorises), then counted.
constexpr int kMaskBatch = 256;

// Four lanes of float and int (GCC/Clang vector extensions: SSE2 on x86-64,
// NEON on ARM, no intrinsics headers).
typedef float Float4 __attribute__((vector_size(16)));
typedef int32_t Int4 __attribute__((vector_size(16)));
inline Float4 load4(const float* p) {
    Float4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline Int4 load4(const int32_t* p) {
    Int4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store4(int32_t* p, Int4 v) { std::memcpy(p, &v, sizeof v); }

int floor_to_int(double v) { return static_cast<int>(std::floor(v)); }

}  // namespace

HoughConfig image_hough_config(int width, int height) {
    HoughConfig config;
    config.x_min = 0;
    config.x_max = width - 1;
    config.y_min = 0;
    config.y_max = height - 1;
    return config;
}

bool HoughAccumulator::configure(const HoughConfig& config) {
    FW_ASSERT(config.theta_step_rad > 0.0 && config.rho_step > 0.0);
    FW_ASSERT(config.x_min <= config.x_max && config.y_min <= config.y_max);
    const int bins = static_cast<int>(std::lround(kHoughPi / config.theta_step_rad));
    if (bins < 1 || bins > kHoughMaxThetaBins) {
        return false;
    }
    const double xs[2] = {static_cast<double>(config.x_min), static_cast<double>(config.x_max)};
    const double ys[2] = {static_cast<double>(config.y_min), static_cast<double>(config.y_max)};
    int16_t lo[kHoughMaxThetaBins];
    int16_t hi[kHoughMaxThetaBins];
    int cells = 0;
    for (int t = 0; t < bins; ++t) {
        const double theta = t * config.theta_step_rad;
        const double c = std::cos(theta) / config.rho_step;
        const double s = std::sin(theta) / config.rho_step;
        double rho_min = 1e300;
        double rho_max = -1e300;
        for (double x : xs) {
            for (double y : ys) {
                const double rho = x * c + y * s;  // eq. 3.22, in bins
                rho_min = rho < rho_min ? rho : rho_min;
                rho_max = rho > rho_max ? rho : rho_max;
            }
        }
        // One bin of margin each side for the float rounding of the votes.
        const int first = floor_to_int(rho_min + 0.5) - 1;
        const int last = floor_to_int(rho_max + 0.5) + 1;
        if (first <= -kRhoBiasBins || last >= kRhoBiasBins) {
            return false;
        }
        lo[t] = static_cast<int16_t>(first);
        hi[t] = static_cast<int16_t>(last);
        cells += last - first + 1;
    }
    if (cells > kHoughMaxCells) {
        return false;
    }
    m_config = config;
    m_theta_bins = bins;
    m_cells = 0;
    for (int t = 0; t < bins; ++t) {
        const double theta = t * config.theta_step_rad;
        m_cos[t] = static_cast<float>(std::cos(theta) / config.rho_step);
        m_sin[t] = static_cast<float>(std::sin(theta) / config.rho_step);
        m_rho_lo[t] = lo[t];
        m_rho_hi[t] = hi[t];
        m_row_base[t] = m_cells - lo[t] - kRhoBiasBins;
        m_cells += hi[t] - lo[t] + 1;
    }
    clear();
    return true;
}

void HoughAccumulator::clear() {
    std::memset(m_votes, 0, sizeof(uint16_t) * static_cast<size_t>(m_cells));
    m_points = 0;
    m_best_votes = 0;
    m_best_theta = 0;
    m_best_rho = 0;
}

int HoughAccumulator::vote(const HoughPoint* points, int count) {
    FW_ASSERT(m_theta_bins > 0 && count >= 0);
    if (count > kHoughMaxVotesPerCell - m_points) {
        count = kHoughMaxVotesPerCell - m_points;
    }
    const int bins = m_theta_bins;
    int best = m_best_votes;
    int32_t index[kHoughMaxThetaBins + 4];
    uint16_t counted[kHoughMaxThetaBins];  // each angle's cell's count after this point's vote
    const Float4 bias = {kRhoBias, kRhoBias, kRhoBias, kRhoBias};
    for (int k = 0; k < count; ++k) {
        const HoughPoint p = points[k];
        FW_ASSERT(p.x >= m_config.x_min && p.x <= m_config.x_max && p.y >= m_config.y_min && p.y <= m_config.y_max);
        const float x = p.x;
        const float y = p.y;
        const Float4 x4 = {x, x, x, x};
        const Float4 y4 = {y, y, y, y};
        // Eq. 3.22 for every angle, as a cell index, four angles at a time
        // (the padding angles past `bins` are computed but never counted).
        for (int t = 0; t < bins; t += 4) {
            const Float4 rho = x4 * load4(m_cos + t) + y4 * load4(m_sin + t) + bias;
            store4(index + t, load4(m_row_base + t) + __builtin_convertvector(rho, Int4));
        }
        // The counts (a point's angles reach distinct cells, one per row:
        // the increments do not wait on each other) ...
        for (int t = 0; t < bins; ++t) {
            counted[t] = ++m_votes[index[t]];
        }
        // ... then the strongest cell, the first to reach the maximum count.
        // Within the point, the running maximum would end on the first angle
        // whose count is the point's largest, and only if that beats the
        // best so far: so the largest is taken first (a reduction without a
        // chain from one angle to the next; a running arg-max a vote was a
        // chain of compares and conditional moves, the vote's latency), and
        // the angle looked for only when the best rises (at most once per
        // count the best reaches).
        uint16_t largest = 0;
        for (int t = 0; t < bins; ++t) {
            largest = counted[t] > largest ? counted[t] : largest;
        }
        if (largest > best) {
            int t = 0;
            while (counted[t] != largest) {
                ++t;  // bounded: some angle holds the largest
            }
            best = largest;
            m_best_theta = t;
            m_best_rho = index[t] - m_row_base[t] - kRhoBiasBins;
        }
    }
    m_best_votes = best;
    m_points += count;
    return count;
}

int HoughAccumulator::vote_mask(ConstGrayView mask) {
    HoughPoint batch[kMaskBatch];
    int filled = 0;
    int voted = 0;
    for (int row = 0; row < mask.height; ++row) {
        const uint8_t* line = mask.row_pointer(row);
        for (int col = 0; col < mask.width; ++col) {
            if (line[col] == 0) {
                continue;
            }
            batch[filled++] = HoughPoint{static_cast<int16_t>(col), static_cast<int16_t>(row)};
            if (filled == kMaskBatch) {
                voted += vote(batch, filled);
                filled = 0;
            }
        }
    }
    return voted + vote(batch, filled);
}

int HoughAccumulator::votes(int theta_bin, int rho_bin) const {
    FW_ASSERT(theta_bin >= 0 && theta_bin < m_theta_bins);
    if (rho_bin < m_rho_lo[theta_bin] || rho_bin > m_rho_hi[theta_bin]) {
        return 0;
    }
    return m_votes[m_row_base[theta_bin] + kRhoBiasBins + rho_bin];
}

int HoughAccumulator::votes_full_circle(int theta_bin, int rho_bin) const {
    FW_ASSERT(theta_bin >= 0 && theta_bin < 2 * m_theta_bins && rho_bin >= 0);
    return theta_bin < m_theta_bins ? votes(theta_bin, rho_bin) : votes(theta_bin - m_theta_bins, -rho_bin);
}

HoughPeak HoughAccumulator::make_peak(int theta_bin, int rho_bin) const {
    return HoughPeak{theta_bin, rho_bin, theta_bin * m_config.theta_step_rad, rho_bin * m_config.rho_step,
                     votes(theta_bin, rho_bin)};
}

HoughPeak HoughAccumulator::make_peak_full_circle(int theta_bin, int rho_bin) const {
    return HoughPeak{theta_bin, rho_bin, theta_bin * m_config.theta_step_rad, rho_bin * m_config.rho_step,
                     votes_full_circle(theta_bin, rho_bin)};
}

HoughPeak HoughAccumulator::strongest() const {
    if (m_best_votes == 0) {
        return HoughPeak{0, 0, 0.0, 0.0, 0};
    }
    return make_peak(m_best_theta, m_best_rho);
}

int HoughAccumulator::find_peaks(HoughPeak* peaks, int max_peaks, int min_votes, int nms_theta_bins,
                                 int nms_rho_bins) const {
    FW_ASSERT(max_peaks >= 0 && nms_theta_bins >= 0 && nms_rho_bins >= 0 && nms_theta_bins < m_theta_bins);
    if (min_votes < 1) {
        min_votes = 1;
    }
    if (max_peaks == 0) {
        return 0;
    }
    int found = 0;
    const int n = m_theta_bins;
    for (int t = 0; t < n; ++t) {
        for (int r = m_rho_lo[t]; r <= m_rho_hi[t]; ++r) {
            const int v = m_votes[m_row_base[t] + kRhoBiasBins + r];
            if (v < min_votes || (found == max_peaks && v <= peaks[found - 1].votes)) {
                continue;
            }
            bool is_peak = true;
            for (int dt = -nms_theta_bins; dt <= nms_theta_bins && is_peak; ++dt) {
                for (int dr = -nms_rho_bins; dr <= nms_rho_bins; ++dr) {
                    if (dt == 0 && dr == 0) {
                        continue;
                    }
                    int tt = t + dt;
                    int rr = r + dr;
                    // Across theta = 0 / pi the same line continues with rho negated.
                    if (tt < 0) {
                        tt += n;
                        rr = -rr;
                    } else if (tt >= n) {
                        tt -= n;
                        rr = -rr;
                    }
                    const int nv = votes(tt, rr);
                    const bool earlier = tt < t || (tt == t && rr < r);
                    if (nv > v || (nv == v && earlier)) {
                        is_peak = false;
                        break;
                    }
                }
            }
            if (!is_peak) {
                continue;
            }
            // Insert, strongest first; equal counts keep scan order.
            int at = found < max_peaks ? found : max_peaks - 1;
            while (at > 0 && peaks[at - 1].votes < v) {
                if (at < max_peaks) {
                    peaks[at] = peaks[at - 1];
                }
                --at;
            }
            peaks[at] = make_peak(t, r);
            if (found < max_peaks) {
                ++found;
            }
        }
    }
    return found;
}

HoughPeak to_full_circle(const HoughAccumulator& hough, const HoughPeak& peak) {
    if (peak.rho_bin >= 0) {
        return hough.make_peak_full_circle(peak.theta_bin, peak.rho_bin);
    }
    return hough.make_peak_full_circle(peak.theta_bin + hough.theta_bins(), -peak.rho_bin);
}

namespace {

// The strongest cell (full-circle view, rho >= 0) among the angles
// centre - half .. centre + half, wrapping around 2 pi. Scan order: angle
// ascending from the window's start, rho ascending; the first maximum wins.
HoughPeak window_maximum(const HoughAccumulator& hough, int centre, int half) {
    const int n = hough.theta_bins();
    HoughPeak best{0, 0, 0.0, 0.0, 0};
    for (int k = centre - half; k <= centre + half; ++k) {
        const int kk = ((k % (2 * n)) + 2 * n) % (2 * n);
        const int t = kk < n ? kk : kk - n;
        const int lo = hough.rho_min_bin(t);
        const int hi = hough.rho_max_bin(t);
        // Full-circle rho r >= 0 is stored rho r (kk < n) or -r (kk >= n).
        // In stored bins: rho >= 0 of row t (kk < n), or rho <= 0 (kk >= n),
        // which the full circle reads in reverse (rho ascending = stored
        // rho descending).
        const uint16_t* votes = hough.row_votes(t);
        if (kk < n) {
            for (int r = lo > 0 ? lo : 0; r <= hi; ++r) {
                if (votes[r - lo] > best.votes) {
                    best = hough.make_peak_full_circle(kk, r);
                }
            }
        } else {
            for (int stored = hi < 0 ? hi : 0; stored >= lo; --stored) {
                if (votes[stored - lo] > best.votes) {
                    best = hough.make_peak_full_circle(kk, -stored);
                }
            }
        }
    }
    return best;
}

}  // namespace

OrthogonalPair find_orthogonal_pair(const HoughAccumulator& hough, double delta_rad, int min_votes) {
    OrthogonalPair pair{};
    const double step = hough.config().theta_step_rad;
    pair.strongest = to_full_circle(hough, hough.strongest());
    if (pair.strongest.votes < min_votes || pair.strongest.votes == 0) {
        return pair;
    }
    const int quarter = static_cast<int>(std::lround(kHoughPi / 2.0 / step));
    const int half = static_cast<int>(std::lround(delta_rad / step));
    const HoughPeak minus = window_maximum(hough, pair.strongest.theta_bin - quarter, half);
    const HoughPeak plus = window_maximum(hough, pair.strongest.theta_bin + quarter, half);
    pair.second_in_minus_window = minus.votes >= plus.votes;
    pair.second = pair.second_in_minus_window ? minus : plus;
    pair.found = pair.second.votes >= min_votes && pair.second.votes > 0;
    // Section 4.6's if statement.
    if (pair.second_in_minus_window) {
        pair.green = pair.second;
        pair.red = pair.strongest;
    } else {
        pair.green = pair.strongest;
        pair.red = pair.second;
    }
    return pair;
}

OrthogonalPair assign_pair_by_colour(const OrthogonalPair& pair, const HoughPoint* points, const uint8_t* classes,
                                     int count, double tolerance_rho) {
    OrthogonalPair out = pair;
    if (!pair.found) {
        return out;
    }
    const HoughPeak* lines[2] = {&pair.strongest, &pair.second};
    int redness[2] = {0, 0};  // red points minus green points on each line
    for (int l = 0; l < 2; ++l) {
        const double c = std::cos(lines[l]->theta_rad);
        const double s = std::sin(lines[l]->theta_rad);
        for (int k = 0; k < count; ++k) {
            const double distance = points[k].x * c + points[k].y * s - lines[l]->rho;
            if (std::fabs(distance) > tolerance_rho) {
                continue;
            }
            if ((classes[k] & kClassRed) != 0) {
                ++redness[l];
            } else if ((classes[k] & kClassGreen) != 0) {
                --redness[l];
            }
        }
    }
    if (redness[0] > redness[1]) {
        out.red = pair.strongest;
        out.green = pair.second;
    } else if (redness[1] > redness[0]) {
        out.red = pair.second;
        out.green = pair.strongest;
    }
    return out;
}

}  // namespace vision
}  // namespace app
