// The monotonic clock on CLOCK_MONOTONIC. Behaviour only, no timing targets:
// shared machines are noisy, so the bounds are generous.
#include <CppUTest/TestHarness.h>

#include "hal/clock.hpp"

TEST_GROUP(ClockPosix){};

TEST(ClockPosix, NeverGoesBackwards) {
    uint64_t previous = hal::clock_now_us();
    for (int i = 0; i < 100000; ++i) {
        const uint64_t now = hal::clock_now_us();
        CHECK(now >= previous);
        previous = now;
    }
}

TEST(ClockPosix, SleepsUntilAnAbsoluteDeadline) {
    const uint64_t deadline = hal::clock_now_us() + 20000;
    hal::clock_sleep_until_us(deadline);
    CHECK(hal::clock_now_us() >= deadline);
}

TEST(ClockPosix, ReturnsAtOnceForAPastDeadline) {
    const uint64_t before = hal::clock_now_us();
    hal::clock_sleep_until_us(before - 1000000);
    CHECK(hal::clock_now_us() - before < 500000);
}
