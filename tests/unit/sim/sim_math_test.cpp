// The simulator's angle wraps: bit for bit what fmod alone gives (they call
// it only for angles outside the range), against the wraps written out with
// fmod on every angle.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "sim/sim_math.hpp"

namespace {

double reference_wrap_angle_rad(double a) {
    a = std::fmod(a + sim::kPi, sim::kTwoPi);
    if (a < 0.0) {
        a += sim::kTwoPi;
    }
    return a - sim::kPi;
}

double reference_wrap_positive_rad(double a) {
    a = std::fmod(a, sim::kTwoPi);
    return a < 0.0 ? a + sim::kTwoPi : a;
}

uint64_t bits(double x) {
    uint64_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

// Zeros, the range's edges and their neighbours, several turns either way,
// the infinities and a NaN, then 100 000 angles of up to 50 turns.
template <typename Check>
void for_each_angle(Check check) {
    const double edges[] = {0.0, sim::kPi, sim::kTwoPi, 3.0 * sim::kPi, 4.0 * sim::kPi, 1e-300, 1e6};
    for (const double edge : edges) {
        for (const double sign : {1.0, -1.0}) {
            double x = sign * edge;
            for (int k = 0; k < 3; ++k) {
                x = std::nextafter(x, -std::numeric_limits<double>::infinity());
            }
            for (int k = 0; k < 7; ++k, x = std::nextafter(x, std::numeric_limits<double>::infinity())) {
                check(x);
            }
            check(sign * edge);
        }
    }
    check(-0.0);
    check(std::numeric_limits<double>::infinity());
    check(-std::numeric_limits<double>::infinity());
    check(std::numeric_limits<double>::quiet_NaN());
    uint64_t state = 0x2545F4914F6CDD1Dull;
    for (int i = 0; i < 100000; ++i) {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        const double unit = static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
        check((unit - 0.5) * (i % 2 == 0 ? 4.0 * sim::kPi : 100.0 * sim::kTwoPi));
    }
}

}  // namespace

TEST_GROUP(SimAngles){};

TEST(SimAngles, WrapsIntoMinusPiToPiWithTheBitsOfTheWrapThatCallsFmodOnEveryAngle) {
    int checked = 0;
    for_each_angle([&](double a) {
        ++checked;
        if (bits(reference_wrap_angle_rad(a)) != bits(sim::wrap_angle_rad(a))) {
            FAIL("wrap_angle_rad differs from the fmod reference");
        }
    });
    CHECK_TRUE(checked > 100000);
}

TEST(SimAngles, WrapsIntoZeroToTwoPiWithTheBitsOfTheWrapThatCallsFmodOnEveryAngle) {
    for_each_angle([&](double a) {
        if (bits(reference_wrap_positive_rad(a)) != bits(sim::wrap_positive_rad(a))) {
            FAIL("wrap_positive_rad differs from the fmod reference");
        }
    });
}
