// Panic on Linux: message to stderr with write(2) (no stdio, no heap: this
// runs inside the heap guard too), the emergency stop hook once, then abort()
// so a core dump and the service manager's restart both happen.
#include "hal/panic.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace hal {
namespace {

EmergencyStopHook g_hook = nullptr;
volatile bool g_in_panic = false;

void write_text(const char* text) { (void)::write(STDERR_FILENO, text, std::strlen(text)); }

}  // namespace

void panic_set_emergency_hook(EmergencyStopHook hook) { g_hook = hook; }

void panic_at(const char* file, int line, const char* message) {
    if (file != nullptr) {
        char location[32];
        write_text(file);
        // snprintf on a stack buffer does not allocate.
        (void)std::snprintf(location, sizeof location, ":%d: ", line);
        write_text(location);
    }
    write_text("panic: ");
    write_text(message);
    write_text("\n");
    if (!g_in_panic) {  // a panic inside the hook must not recurse into it
        g_in_panic = true;
        if (g_hook != nullptr) {
            g_hook();
        }
    }
    std::abort();
}

}  // namespace hal
