//! \file firmware_config.hpp
//! The firmware's fixed rates, sizes and budgets, in one place (F Prime's
//! config/): everything the task table and the static pools are sized from.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fw {

//! Base tick: 100 Hz. The rFLEX link is polled every tick: at 115200 baud
//! (11.5 bytes/ms with 8N1's 10 bits a byte) 10 ms bring at most 115 bytes,
//! so a 256-byte read per tick never falls behind. The control law runs at
//! 10 Hz, every 10th tick, as in the thesis' 100 ms control period.
constexpr uint32_t kBasePeriod_us = 10000;
constexpr uint32_t kTicksPerSecond = 1000000 / kBasePeriod_us;
//! The control task's period: every 10th tick, 10 Hz.
constexpr uint32_t kControlPeriod_ticks = kTicksPerSecond / 10;

//! Bytes read from the rFLEX link per tick (see kBasePeriod_us).
constexpr size_t kLinkReadChunk_bytes = 256;
//! Bytes read from the console per tick: a pasted block of commands.
constexpr size_t kConsoleReadChunk_bytes = 128;
//! Log text handed to the sink per tick; the ring holds the rest.
constexpr size_t kLogFlushPerTick_bytes = 1024;
//! Telemetry text handed to its file per tick: a row is 100-200 bytes at
//! 10 Hz, so 1 KiB a tick (100 KiB/s) drains any backlog quickly while
//! bounding each tick's write.
constexpr size_t kTelemetryFlushPerTick_bytes = 1024;
//! Largest console reply: `params`, a line of up to 160 characters a
//! parameter (about 6.8 KB for the 60 of issue 7's thirteenth round; 6 KiB
//! had cut off the last lines), with room for as many again. Within the console's 16 KiB
//! output ring (hal/linux/console_posix.cpp), which takes it in one write.
constexpr size_t kConsoleReply_bytes = 12288;

//! Re-open attempts of a vanished serial device: once a second.
constexpr uint32_t kReopenInterval_ticks = kTicksPerSecond;

}  // namespace fw
