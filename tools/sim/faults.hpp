//! \file faults.hpp
//! Fault injection in the simulated rFLEX's outgoing byte stream, so tests
//! can watch the host driver cope with a bad link: whole frames dropped, a
//! byte of a frame corrupted, random bytes between frames, a stall (reports
//! stop from T for D seconds, then resume) and a hang-up time the pty
//! program acts on. Seeded: the same seed gives the same faults. No heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "sim_math.hpp"

namespace sim {

struct FaultConfig {
    double drop_rate = 0.0;        //!< probability that a frame is not sent at all
    double corrupt_rate = 0.0;     //!< probability that one byte of a frame is changed
    double garbage_rate = 0.0;     //!< probability that 1..kMaxGarbage_bytes random bytes precede a frame
    double stall_after_s = -1.0;   //!< reports stop at this time (< 0: never) ...
    double stall_for_s = 0.0;      //!< ... for this long, then resume
    double hang_up_after_s = -1.0; //!< hang_up_due() from this time on (< 0: never)
};

struct FaultCounters {
    uint32_t frames_dropped;
    uint32_t frames_corrupted;
    uint32_t garbage_bursts;
    uint32_t garbage_bytes;
    uint32_t frames_stalled;  //!< not sent because of the stall
};

//! Longest garbage burst: a few bytes, like line noise or a half frame.
constexpr size_t kMaxGarbage_bytes = 16;

class FaultInjector {
   public:
    void init(const FaultConfig& config, uint64_t seed);
    //! Passes one encoded frame through the faults at time `now_us` (since
    //! power-on). Writes what goes on the wire (garbage, then the frame,
    //! possibly corrupted) to `out`; returns its length, 0 when the frame is
    //! dropped or stalled. `out` must hold length + kMaxGarbage_bytes.
    size_t apply(const uint8_t* frame, size_t length, uint64_t now_us, uint8_t* out);
    bool stalled(uint64_t now_us) const;
    bool hang_up_due(uint64_t now_us) const;
    const FaultCounters& counters() const { return m_counters; }

   private:
    FaultConfig m_config;
    Rng m_rng;
    FaultCounters m_counters = {};
};

}  // namespace sim
