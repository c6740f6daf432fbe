//! \file system.hpp
//! Process-level services: the stop request from the operating system.
#pragma once

namespace hal {

//! Arranges for SIGINT and SIGTERM (or the simulator's equivalent) to set the
//! stop request instead of killing the process, so the firmware can stop and
//! brake the robot before it exits.
void system_init();

//! True once a stop was requested from outside (a signal); stays true.
bool stop_requested();

//! The signal number that asked for the stop, or 0.
int stop_signal();

}  // namespace hal
