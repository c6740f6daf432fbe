// The monotonic clock on CLOCK_MONOTONIC, with absolute-deadline sleeps.
#include "hal/clock.hpp"

#include <cerrno>
#include <time.h>

namespace hal {
namespace {

constexpr uint64_t kMicrosecondsPerSecond = 1000000;
constexpr uint64_t kNanosecondsPerMicrosecond = 1000;

}  // namespace

uint64_t clock_now_us() {
    timespec ts{};
    // CLOCK_MONOTONIC cannot fail with a valid pointer; a failure would be a
    // broken kernel, and time 0 keeps the loop alive rather than crashing it.
    if (::clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
        return 0;
    }
    return static_cast<uint64_t>(ts.tv_sec) * kMicrosecondsPerSecond +
           static_cast<uint64_t>(ts.tv_nsec) / kNanosecondsPerMicrosecond;
}

void clock_sleep_until_us(uint64_t deadline_us) {
    timespec deadline{};
    deadline.tv_sec = static_cast<time_t>(deadline_us / kMicrosecondsPerSecond);
    deadline.tv_nsec = static_cast<long>((deadline_us % kMicrosecondsPerSecond) * kNanosecondsPerMicrosecond);
    // A signal (SIGINT from the operator) interrupts the sleep; the deadline is
    // absolute, so sleeping again loses nothing. The loop sees the stop request
    // at the top of the next cycle, at most one period later.
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
    }
}

}  // namespace hal
