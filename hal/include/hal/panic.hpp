//! \file panic.hpp
//! Stopping safely when the software finds itself in an impossible state.
#pragma once

namespace hal {

//! Called once by panic before the process ends; the firmware registers the
//! code that commands the robot to stop and brake. It must not allocate and
//! must not block for long.
using EmergencyStopHook = void (*)();

void panic_set_emergency_hook(EmergencyStopHook hook);

//! Prints "<file>:<line>: panic: <message>" (location omitted when file is
//! null), runs the emergency hook once, and ends the process. Safe to call from
//! anywhere, including inside the heap guard: it neither allocates nor returns.
[[noreturn]] void panic_at(const char* file, int line, const char* message);

[[noreturn]] inline void panic(const char* message) { panic_at(nullptr, 0, message); }

}  // namespace hal
