// SIGINT, SIGTERM and SIGHUP become a stop request the superloop polls.
#include "hal/system.hpp"

#include <csignal>

namespace hal {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signal_number) { g_stop_signal = signal_number; }

}  // namespace

void system_init() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // no SA_RESTART: let a blocking call notice, though none should block
    (void)sigaction(SIGINT, &action, nullptr);
    (void)sigaction(SIGTERM, &action, nullptr);
    // The controlling terminal closing (the operator's ssh session ending) is a
    // stop too: a robot whose operator vanished should not drive on. The
    // devices are opened O_NOCTTY, so the link itself never raises SIGHUP.
    (void)sigaction(SIGHUP, &action, nullptr);
    // A console or link whose far end vanished must give EPIPE/EIO, not kill us.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    (void)sigaction(SIGPIPE, &ignore, nullptr);
}

bool stop_requested() { return g_stop_signal != 0; }

int stop_signal() { return static_cast<int>(g_stop_signal); }

}  // namespace hal
