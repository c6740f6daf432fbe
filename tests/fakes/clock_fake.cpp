// The fake clock: time moves only when a test (or a task under test) moves it.
// Compiled into both the unit tests and the benchmarks, so it uses no
// CppUTest facilities.
#include "hal/clock.hpp"

#include <cstdint>

namespace fake {
namespace clock {
namespace {
uint64_t g_now_us = 1000000;
uint64_t g_oversleep_us = 0;
uint64_t g_sleeps = 0;
uint64_t g_last_deadline_us = 0;
}  // namespace

void reset(uint64_t start_us) {
    g_now_us = start_us;
    g_oversleep_us = 0;
    g_sleeps = 0;
    g_last_deadline_us = 0;
}
void set_us(uint64_t now_us) { g_now_us = now_us; }
void advance_us(uint64_t delta_us) { g_now_us += delta_us; }
void set_oversleep_us(uint64_t oversleep_us) { g_oversleep_us = oversleep_us; }
uint64_t sleeps() { return g_sleeps; }
uint64_t last_sleep_deadline_us() { return g_last_deadline_us; }
}  // namespace clock
}  // namespace fake

namespace hal {

uint64_t clock_now_us() { return fake::clock::g_now_us; }

void clock_sleep_until_us(uint64_t deadline_us) {
    ++fake::clock::g_sleeps;
    fake::clock::g_last_deadline_us = deadline_us;
    if (deadline_us > fake::clock::g_now_us) {
        fake::clock::g_now_us = deadline_us + fake::clock::g_oversleep_us;
    }
}

}  // namespace hal
