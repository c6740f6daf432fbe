// The fake process services: a test plays the operator's SIGINT.
#include "fakes/fake_hal.hpp"
#include "hal/system.hpp"

namespace {
int g_stop_signal = 0;
}  // namespace

namespace fake {
namespace system {
void reset() { g_stop_signal = 0; }
void request_stop(int signal_number) { g_stop_signal = signal_number; }
}  // namespace system
}  // namespace fake

namespace hal {
void system_init() {}
bool stop_requested() { return g_stop_signal != 0; }
int stop_signal() { return g_stop_signal; }
}  // namespace hal
