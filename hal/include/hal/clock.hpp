//! \file clock.hpp
//! The monotonic clock the superloop runs on.
//!
//! The HAL owns time (as ArduPilot's SITL does): the Linux implementation reads
//! CLOCK_MONOTONIC, a test double is advanced by the test, and the simulation
//! HAL's virtual clock is advanced by the simulator, so the same loop runs in
//! real time on the robot and as fast as the CPU allows at a desk.
#pragma once

#include <cstdint>

namespace hal {

//! Microseconds since an arbitrary fixed origin; never goes backwards.
uint64_t clock_now_us();

//! Returns once clock_now_us() >= deadline_us (at once if that has passed).
//! An absolute deadline, so a loop that sleeps until `next += period` never
//! drifts.
void clock_sleep_until_us(uint64_t deadline_us);

}  // namespace hal
