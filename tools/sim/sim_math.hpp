//! \file sim_math.hpp
//! Small shared pieces of the simulated B21r: angles, a seeded PRNG.
//!
//! The PRNG is SplitMix64 (Steele, Lea, Flood 2014): tiny, fast, and the same
//! sequence on every platform and compiler for a given seed, which is what a
//! reproducible simulation needs (std::normal_distribution is not portable
//! across standard libraries, so the normal deviate is our own Box-Muller).
#pragma once

#include <cmath>
#include <cstdint>

namespace sim {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kRadiansPerDegree = kPi / 180.0;

// fmod(x, y) is exact, and x itself (its sign of zero too) when |x| < |y|:
// the wraps below call it only for an angle outside the range already, the
// same bits either way (the calls were 1 % of a walled-lab run, nearly all
// for angles that needed no wrap).

//! Wraps an angle into [-pi, pi).
inline double wrap_angle_rad(double a) {
    a += kPi;
    if (!(a >= 0.0 && a < kTwoPi)) {
        a = std::fmod(a, kTwoPi);
        if (a < 0.0) {
            a += kTwoPi;
        }
    }
    return a - kPi;
}

//! Wraps an angle into [0, 2 pi).
inline double wrap_positive_rad(double a) {
    if (a >= 0.0 && a < kTwoPi) {
        return a;
    }
    a = std::fmod(a, kTwoPi);
    return a < 0.0 ? a + kTwoPi : a;
}

class Rng {
   public:
    explicit Rng(uint64_t seed = 0) : m_state(seed) {}
    void seed(uint64_t s) { m_state = s; }
    uint64_t next_u64() {
        uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);  // the golden-ratio increment of SplitMix64
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    //! Uniform in [0, 1): the top 53 bits as a double's mantissa.
    double uniform() { return static_cast<double>(next_u64() >> 11) * (1.0 / 9007199254740992.0); }
    //! Uniform in [0, n).
    uint32_t below(uint32_t n) { return n == 0 ? 0 : static_cast<uint32_t>(uniform() * static_cast<double>(n)); }
    //! True with probability p.
    bool chance(double p) { return p > 0.0 && uniform() < p; }
    //! Standard normal deviate (Box-Muller; one of the pair is discarded for
    //! simplicity: slip noise is not on a hot path).
    double normal() {
        const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
    }

   private:
    uint64_t m_state;
};

//! Independent streams from one user seed, so turning one noise source on or
//! off does not change the others' sequences.
inline uint64_t derive_seed(uint64_t seed, uint64_t stream) {
    Rng r(seed ^ (stream * 0xD1B54A32D192ED03ull));
    return r.next_u64();
}

}  // namespace sim
