// The fake panic throws, so a test can see that a programming error was
// caught (CHECK_THROWS or try/catch) instead of the test binary aborting.
#include <string>

#include "fakes/fake_hal.hpp"
#include "hal/panic.hpp"

namespace hal {

void panic_set_emergency_hook(EmergencyStopHook) {}

void panic_at(const char* file, int line, const char* message) {
    std::string text = message;
    if (file != nullptr) {
        text = std::string(file) + ":" + std::to_string(line) + ": " + text;
    }
    throw fake::PanicCalled{text};
}

}  // namespace hal
