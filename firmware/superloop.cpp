// The superloop: see superloop.hpp for the rules it keeps.
#include "superloop.hpp"

#include <cstdio>

#include "hal/assert.hpp"
#include "hal/clock.hpp"

namespace fw {
namespace {

uint32_t clamp_to_u32(uint64_t value) {
    return value > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(value);
}

}  // namespace

Superloop::Superloop(uint32_t period_us)
    : m_period_us(period_us), m_deadline_us(0), m_tick(0), m_started(false), m_tasks{}, m_task_count(0), m_loop{} {
    FW_ASSERT(period_us > 0);
}

void Superloop::add_task(const TaskSpec& spec) {
    FW_ASSERT(m_task_count < kMaxTasks);
    FW_ASSERT(spec.run != nullptr);
    FW_ASSERT(spec.rate_divisor > 0);
    FW_ASSERT(spec.phase < spec.rate_divisor);
    TaskRow& row = m_tasks[m_task_count++];
    row.spec = spec;
    row.stats = TaskStats{};
    row.next_due_tick = spec.phase;
}

const TaskSpec& Superloop::task(size_t index) const {
    FW_ASSERT(index < m_task_count);
    return m_tasks[index].spec;
}

const TaskStats& Superloop::task_stats(size_t index) const {
    FW_ASSERT(index < m_task_count);
    return m_tasks[index].stats;
}

void Superloop::start() {
    m_deadline_us = hal::clock_now_us();
    m_tick = 0;
    m_started = true;
}

void Superloop::run_cycle() {
    FW_ASSERT(m_started);
    hal::clock_sleep_until_us(m_deadline_us);
    const uint64_t wake_us = hal::clock_now_us();
    const uint64_t lateness_us = wake_us > m_deadline_us ? wake_us - m_deadline_us : 0;
    if (lateness_us > m_loop.max_lateness_us) {
        m_loop.max_lateness_us = clamp_to_u32(lateness_us);
    }
    if (lateness_us >= m_period_us) {
        // Late by whole periods: those ticks are gone. Move the deadline along
        // the same grid to the tick we are in, and run it once.
        const uint64_t skipped = lateness_us / m_period_us;
        m_loop.missed_ticks += skipped;
        m_tick += skipped;
        m_deadline_us += skipped * m_period_us;
    }

    run_due_tasks();

    const uint64_t end_us = hal::clock_now_us();
    const uint32_t cycle_us = clamp_to_u32(end_us - wake_us);
    ++m_loop.cycles;
    m_loop.last_cycle_us = cycle_us;
    m_loop.total_cycle_us += cycle_us;
    if (cycle_us > m_loop.max_cycle_us) {
        m_loop.max_cycle_us = cycle_us;
    }
    m_deadline_us += m_period_us;
    ++m_tick;
    if (end_us > m_deadline_us) {
        ++m_loop.overruns;
    }
}

void Superloop::run_due_tasks() {
    for (size_t i = 0; i < m_task_count; ++i) {
        TaskRow& row = m_tasks[i];
        if (m_tick < row.next_due_tick) {
            continue;
        }
        const uint64_t divisor = row.spec.rate_divisor;
        // Runs that fell on skipped ticks are lost, not replayed.
        row.stats.skipped_runs += clamp_to_u32((m_tick - row.next_due_tick) / divisor);
        // The next due tick stays on the task's own grid (phase + k * divisor).
        row.next_due_tick += ((m_tick - row.next_due_tick) / divisor + 1) * divisor;

        const uint64_t start_us = hal::clock_now_us();
        row.spec.run(row.spec.context);
        const uint32_t run_us = clamp_to_u32(hal::clock_now_us() - start_us);
        TaskStats& stats = row.stats;
        ++stats.runs;
        stats.total_us += run_us;
        stats.last_us = run_us;
        if (run_us > stats.max_us) {
            stats.max_us = run_us;
        }
        if (run_us > row.spec.budget_us) {
            ++stats.overruns;
        }
    }
}

void Superloop::run(bool (*should_stop)(void* context), void* context) {
    FW_ASSERT(should_stop != nullptr);
    if (!m_started) {
        start();
    }
    while (!should_stop(context)) {
        run_cycle();
    }
}

void Superloop::reset_maxima() {
    m_loop.max_cycle_us = 0;
    m_loop.max_lateness_us = 0;
    for (size_t i = 0; i < m_task_count; ++i) {
        m_tasks[i].stats.max_us = 0;
    }
}

size_t Superloop::format_stats(char* out, size_t capacity) const {
    FW_ASSERT(out != nullptr && capacity > 0);
    size_t used = 0;
    auto append = [&](int written) {
        if (written > 0) {
            used += static_cast<size_t>(written);
        }
        if (used >= capacity) {
            used = capacity - 1;  // truncated: snprintf kept it terminated
        }
    };
    append(std::snprintf(out + used, capacity - used, "%-12s %5s %10s %8s %8s %8s %8s %6s %6s\n", "task", "every",
                         "runs", "mean_us", "max_us", "last_us", "budget", "ovr", "skip"));
    for (size_t i = 0; i < m_task_count && used + 1 < capacity; ++i) {
        const TaskRow& row = m_tasks[i];
        append(std::snprintf(out + used, capacity - used, "%-12s %5lu %10llu %8lu %8lu %8lu %8lu %6lu %6lu\n",
                             row.spec.name, static_cast<unsigned long>(row.spec.rate_divisor),
                             static_cast<unsigned long long>(row.stats.runs),
                             static_cast<unsigned long>(row.stats.mean_us()),
                             static_cast<unsigned long>(row.stats.max_us),
                             static_cast<unsigned long>(row.stats.last_us),
                             static_cast<unsigned long>(row.spec.budget_us),
                             static_cast<unsigned long>(row.stats.overruns),
                             static_cast<unsigned long>(row.stats.skipped_runs)));
    }
    if (used + 1 < capacity) {
        append(std::snprintf(out + used, capacity - used,
                             "loop: period_us=%lu cycles=%llu overruns=%lu missed_ticks=%llu max_cycle_us=%lu "
                             "max_late_us=%lu load=%lu.%lu%% max_load=%lu.%lu%%\n",
                             static_cast<unsigned long>(m_period_us), static_cast<unsigned long long>(m_loop.cycles),
                             static_cast<unsigned long>(m_loop.overruns),
                             static_cast<unsigned long long>(m_loop.missed_ticks),
                             static_cast<unsigned long>(m_loop.max_cycle_us),
                             static_cast<unsigned long>(m_loop.max_lateness_us),
                             static_cast<unsigned long>(m_loop.mean_load_permille(m_period_us) / 10),
                             static_cast<unsigned long>(m_loop.mean_load_permille(m_period_us) % 10),
                             static_cast<unsigned long>(m_loop.max_load_permille(m_period_us) / 10),
                             static_cast<unsigned long>(m_loop.max_load_permille(m_period_us) % 10)));
    }
    return used;
}

}  // namespace fw
