// The virtual clock: the simulator owns time (ArduPilot SITL's stopped clock).
// A sleep until a deadline advances the simulated device to that deadline and
// jumps there at once; nothing waits on the host's clock.
#include "hal/clock.hpp"
#include "sim_device.hpp"

namespace hal {
namespace {

// Virtual time starts at 1 s rather than 0, so "never set" shows as 0.
constexpr uint64_t kStart_us = 1000000;

uint64_t g_now_us = kStart_us;
sim::SimDevice* g_time_device = nullptr;

}  // namespace

namespace sim {
void set_time_us(uint64_t now_us) {
    if (now_us > g_now_us) {
        g_now_us = now_us;
    }
}
// The clock advances the same device the serial port is wired to.
void attach_clock_device(SimDevice* device) { g_time_device = device; }
}  // namespace sim

uint64_t clock_now_us() { return g_now_us; }

void clock_sleep_until_us(uint64_t deadline_us) {
    if (deadline_us <= g_now_us) {
        return;
    }
    if (g_time_device != nullptr) {
        g_time_device->advance_to(deadline_us);
    }
    g_now_us = deadline_us;
}

}  // namespace hal
