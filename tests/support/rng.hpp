// Small deterministic generators for the tests' and benchmarks' random
// inputs: the same seed gives the same worlds, grids and readings on every
// run and machine (no <random>, whose distributions differ by library).
#pragma once

#include <cstdint>

namespace support {

//! xorshift64* (shifts 12, 25, 27; Vigna's multiplier): the benchmarks'
//! clutter and the sonar cone's random readings.
struct Xorshift64Star {
    uint64_t state;
    //! In [0, 1), 53 bits.
    double uniform() {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        return static_cast<double>((state * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
    }
};

//! xorshift64 (shifts 13, 7, 17): the planner's and the simulator's random
//! grids and worlds.
struct Xorshift64 {
    uint64_t state;
    uint64_t next() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        return state;
    }
    //! In [0, 1), 53 bits.
    double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
    //! In [0, n), n >= 1.
    int below(int n) { return static_cast<int>(static_cast<uint32_t>(next() >> 11) % static_cast<uint32_t>(n)); }
};

}  // namespace support
