//! \file superloop.hpp
//! The fixed-rate, single-threaded superloop and its task table.
//!
//! One base tick of `period_us`; each task runs every `rate_divisor` ticks
//! and has a time budget. Deadlines are absolute (next = previous + period),
//! so the rate never drifts. A cycle that ends after the next deadline is an
//! overrun; when the loop wakes late by one or more whole periods, those ticks
//! are skipped and counted as missed, never run in a burst to catch up
//! (Betaflight's rule): a controller fed stale data twice in a row is worse
//! than one that skips a beat.
//!
//! Time comes only from hal/clock.hpp, so the same loop runs on the robot's
//! monotonic clock, on the simulator's virtual clock and on a test's fake.
//! Memory: a fixed table of kMaxTasks entries inside the object.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fw {

using TaskFunction = void (*)(void* context);

//! One row of the task table.
struct TaskSpec {
    const char* name;       //!< shown in `stats`; a string literal
    uint32_t rate_divisor;  //!< runs every rate_divisor base ticks (1 = every tick)
    uint32_t phase;         //!< first runs at tick `phase` (< rate_divisor): spreads slow tasks over ticks
    uint32_t budget_us;     //!< a run longer than this counts as a task overrun
    TaskFunction run;
    void* context;
};

struct TaskStats {
    uint64_t runs;
    uint64_t total_us;
    uint32_t last_us;
    uint32_t max_us;        //!< since start or the last reset_maxima()
    uint32_t overruns;      //!< runs longer than budget_us
    uint32_t skipped_runs;  //!< due runs lost to missed ticks
    uint32_t mean_us() const { return runs == 0 ? 0 : static_cast<uint32_t>(total_us / runs); }
};

struct LoopStats {
    uint64_t cycles;          //!< cycles executed
    uint64_t missed_ticks;    //!< base ticks skipped because the loop woke a whole period late or more
    uint32_t overruns;        //!< cycles that ended after the next cycle's deadline
    uint32_t last_cycle_us;   //!< work time of the last cycle (wake to end)
    uint32_t max_cycle_us;    //!< since start or the last reset_maxima()
    uint64_t total_cycle_us;  //!< sum of the cycles' work times
    uint32_t max_lateness_us; //!< worst wake-up after the deadline (a measure of the OS's jitter)
    //! Mean load: work time as a share of the time the executed cycles had, in per mille.
    uint32_t mean_load_permille(uint32_t period_us) const {
        return cycles == 0 ? 0 : static_cast<uint32_t>(total_cycle_us * 1000u / (cycles * period_us));
    }
    //! Worst load of one cycle, per mille (over 1000 means an overrun).
    uint32_t max_load_permille(uint32_t period_us) const {
        return static_cast<uint32_t>(static_cast<uint64_t>(max_cycle_us) * 1000u / period_us);
    }
};

class Superloop {
public:
    static constexpr size_t kMaxTasks = 16;

    explicit Superloop(uint32_t period_us);

    //! Adds a row to the table (at init only). A full table, a null function,
    //! a zero divisor or a phase past the divisor is a programming error.
    void add_task(const TaskSpec& spec);

    //! Fixes the first deadline at the current time. Call once before run_cycle().
    void start();

    //! Sleeps until the next deadline, then runs every task due on that tick.
    void run_cycle();

    //! Runs cycles until `should_stop(context)` returns true (checked before each cycle).
    void run(bool (*should_stop)(void* context), void* context);

    uint32_t period_us() const { return m_period_us; }
    uint64_t tick() const { return m_tick; }              //!< base ticks elapsed, missed ones included
    uint64_t next_deadline_us() const { return m_deadline_us; }
    size_t task_count() const { return m_task_count; }
    const TaskSpec& task(size_t index) const;
    const TaskStats& task_stats(size_t index) const;
    const LoopStats& loop_stats() const { return m_loop; }

    //! Zeroes the maxima (the per-window figures) but keeps the counters.
    void reset_maxima();

    //! Writes the per-task table (ArduPilot style: RUNS MEAN MAX LAST BUDGET
    //! OVR SKIP) and a loop summary into `out`; returns the length written
    //! (truncated to fit, always NUL-terminated).
    size_t format_stats(char* out, size_t capacity) const;

private:
    struct TaskRow {
        TaskSpec spec;
        TaskStats stats;
        uint64_t next_due_tick;
    };

    void run_due_tasks();

    uint32_t m_period_us;
    uint64_t m_deadline_us;
    uint64_t m_tick;
    bool m_started;
    TaskRow m_tasks[kMaxTasks];
    size_t m_task_count;
    LoopStats m_loop;
};

}  // namespace fw
