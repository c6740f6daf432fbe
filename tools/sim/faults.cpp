// Fault injection on the outgoing stream: see faults.hpp.
#include "faults.hpp"

namespace sim {
namespace {
constexpr double kMicrosecondsPerSecond = 1e6;
}

void FaultInjector::init(const FaultConfig& config, uint64_t seed) {
    m_config = config;
    m_rng.seed(seed);
    m_counters = FaultCounters{};
}

bool FaultInjector::stalled(uint64_t now_us) const {
    if (m_config.stall_after_s < 0.0) {
        return false;
    }
    const double t_s = static_cast<double>(now_us) / kMicrosecondsPerSecond;
    return t_s >= m_config.stall_after_s && t_s < m_config.stall_after_s + m_config.stall_for_s;
}

bool FaultInjector::hang_up_due(uint64_t now_us) const {
    return m_config.hang_up_after_s >= 0.0 &&
           static_cast<double>(now_us) / kMicrosecondsPerSecond >= m_config.hang_up_after_s;
}

size_t FaultInjector::apply(const uint8_t* frame, size_t length, uint64_t now_us, uint8_t* out) {
    if (stalled(now_us)) {
        ++m_counters.frames_stalled;
        return 0;
    }
    // chance() draws from the generator only when its rate is non-zero, so a
    // fault that is off does not shift the sequence of the others.
    if (m_rng.chance(m_config.drop_rate)) {
        ++m_counters.frames_dropped;
        return 0;
    }
    size_t n = 0;
    if (m_rng.chance(m_config.garbage_rate)) {
        const size_t burst = 1 + m_rng.below(static_cast<uint32_t>(kMaxGarbage_bytes));
        for (size_t i = 0; i < burst; ++i) {
            out[n++] = static_cast<uint8_t>(m_rng.next_u64());
        }
        ++m_counters.garbage_bursts;
        m_counters.garbage_bytes += static_cast<uint32_t>(burst);
    }
    for (size_t i = 0; i < length; ++i) {
        out[n + i] = frame[i];
    }
    if (length > 0 && m_rng.chance(m_config.corrupt_rate)) {
        const size_t at = m_rng.below(static_cast<uint32_t>(length));
        // XOR with a non-zero value: the byte certainly changes.
        out[n + at] = static_cast<uint8_t>(out[n + at] ^ static_cast<uint8_t>(1 + m_rng.below(255)));
        ++m_counters.frames_corrupted;
    }
    return n + length;
}

}  // namespace sim
