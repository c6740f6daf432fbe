// The superloop's timing rules on the fake clock: the period holds, overruns
// and missed ticks are counted, late ticks are skipped and never burst.
#include <CppUTest/TestHarness.h>

#include <vector>

#include "fakes/fake_hal.hpp"
#include "hal/clock.hpp"
#include "superloop.hpp"

namespace {

constexpr uint32_t kPeriod_us = 10000;

// A task that records when it ran and then takes `work_us` of fake time.
struct SpyTask {
    std::vector<uint64_t> start_times_us;
    uint64_t work_us = 0;
    std::vector<uint64_t> work_plan_us;  // per run, overrides work_us while it lasts

    static void run(void* context) {
        auto& self = *static_cast<SpyTask*>(context);
        const size_t run_index = self.start_times_us.size();
        self.start_times_us.push_back(hal::clock_now_us());
        const uint64_t work = run_index < self.work_plan_us.size() ? self.work_plan_us[run_index] : self.work_us;
        fake::clock::advance_us(work);
    }
};

fw::TaskSpec spec_for(SpyTask& spy, const char* name, uint32_t divisor = 1, uint32_t budget_us = 1000,
                      uint32_t phase = 0) {
    return fw::TaskSpec{name, divisor, phase, budget_us, SpyTask::run, &spy};
}

}  // namespace

TEST_GROUP(Superloop) {
    void setup() override { fake::clock::reset(); }
    void teardown() override { fake::clock::reset(); }
};

TEST(Superloop, HoldsItsPeriodOverTenThousandTicks) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_us = 3000;
    loop.add_task(spec_for(spy, "spy"));
    loop.start();
    const uint64_t start_us = hal::clock_now_us();
    for (int i = 0; i < 10000; ++i) {
        loop.run_cycle();
    }
    LONGS_EQUAL(10000, spy.start_times_us.size());
    for (size_t i = 0; i < spy.start_times_us.size(); ++i) {
        // Every cycle starts exactly on its deadline: no drift accumulates.
        UNSIGNED_LONGLONGS_EQUAL(start_us + i * kPeriod_us, spy.start_times_us[i]);
    }
    UNSIGNED_LONGLONGS_EQUAL(10000, loop.loop_stats().cycles);
    UNSIGNED_LONGLONGS_EQUAL(0, loop.loop_stats().missed_ticks);
    LONGS_EQUAL(0, loop.loop_stats().overruns);
}

TEST(Superloop, DoesNotDriftWhenTheSystemWakesItLate) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_us = 1000;
    loop.add_task(spec_for(spy, "spy"));
    fake::clock::set_oversleep_us(700);  // the kernel always wakes us 0.7 ms late
    loop.start();
    const uint64_t start_us = hal::clock_now_us();
    for (int i = 0; i < 1000; ++i) {
        loop.run_cycle();
    }
    // The deadlines stay on the grid; lateness does not add up.
    UNSIGNED_LONGLONGS_EQUAL(start_us + 999 * kPeriod_us + 700, spy.start_times_us.back());
    LONGS_EQUAL(700, loop.loop_stats().max_lateness_us);
}

TEST(Superloop, CountsACycleThatEndsAfterTheNextDeadlineAsAnOverrun) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_us = 1000;
    spy.work_plan_us = {1000, 15000};  // the second run takes 1.5 periods
    loop.add_task(spec_for(spy, "spy"));
    loop.start();
    for (int i = 0; i < 3; ++i) {
        loop.run_cycle();
    }
    LONGS_EQUAL(1, loop.loop_stats().overruns);
    UNSIGNED_LONGLONGS_EQUAL(0, loop.loop_stats().missed_ticks);
}

TEST(Superloop, RunsTheCycleAfterAnOverrunAtOnceAndReturnsToTheGrid) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_us = 1000;
    spy.work_plan_us = {15000};  // the first run ends 5 ms into the next period
    loop.add_task(spec_for(spy, "spy"));
    loop.start();
    const uint64_t start_us = hal::clock_now_us();
    for (int i = 0; i < 3; ++i) {
        loop.run_cycle();
    }
    UNSIGNED_LONGLONGS_EQUAL(start_us + 15000, spy.start_times_us[1]);   // late, at once
    UNSIGNED_LONGLONGS_EQUAL(start_us + 20000, spy.start_times_us[2]);   // back on the grid
}

TEST(Superloop, SkipsWholeMissedPeriodsInsteadOfBurstingToCatchUp) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_us = 1000;
    spy.work_plan_us = {35000};  // 3.5 periods: the deadlines at +10, +20 and +30 ms pass
    loop.add_task(spec_for(spy, "spy"));
    loop.start();
    const uint64_t start_us = hal::clock_now_us();
    for (int i = 0; i < 4; ++i) {
        loop.run_cycle();
    }
    UNSIGNED_LONGLONGS_EQUAL(2, loop.loop_stats().missed_ticks);  // +10 and +20 ms are gone
    // The late cycle runs once, for the tick it woke in (+30 ms)...
    UNSIGNED_LONGLONGS_EQUAL(start_us + 35000, spy.start_times_us[1]);
    // ...and the next ones are on the grid, one per period: no burst.
    UNSIGNED_LONGLONGS_EQUAL(start_us + 40000, spy.start_times_us[2]);
    UNSIGNED_LONGLONGS_EQUAL(start_us + 50000, spy.start_times_us[3]);
    UNSIGNED_LONGLONGS_EQUAL(6, loop.tick());  // missed ticks still count as time
}

TEST(Superloop, RunsADividedTaskEveryNthTick) {
    fw::Superloop loop(kPeriod_us);
    SpyTask fast;
    SpyTask slow;
    loop.add_task(spec_for(fast, "fast"));
    loop.add_task(spec_for(slow, "slow", 10));
    loop.start();
    for (int i = 0; i < 100; ++i) {
        loop.run_cycle();
    }
    LONGS_EQUAL(100, fast.start_times_us.size());
    LONGS_EQUAL(10, slow.start_times_us.size());
    UNSIGNED_LONGLONGS_EQUAL(10 * kPeriod_us, slow.start_times_us[1] - slow.start_times_us[0]);
}

TEST(Superloop, StartsAPhasedTaskOnItsPhaseTick) {
    fw::Superloop loop(kPeriod_us);
    SpyTask slow;
    loop.add_task(spec_for(slow, "slow", 10, 1000, 3));
    loop.start();
    const uint64_t start_us = hal::clock_now_us();
    for (int i = 0; i < 20; ++i) {
        loop.run_cycle();
    }
    LONGS_EQUAL(2, slow.start_times_us.size());
    UNSIGNED_LONGLONGS_EQUAL(start_us + 3 * kPeriod_us, slow.start_times_us[0]);
    UNSIGNED_LONGLONGS_EQUAL(start_us + 13 * kPeriod_us, slow.start_times_us[1]);
}

TEST(Superloop, RunsADividedTaskOnceAfterMissedTicksAndCountsTheLostRuns) {
    fw::Superloop loop(kPeriod_us);
    SpyTask hog;
    SpyTask slow;
    hog.work_plan_us = {0, 250000};  // the second tick takes 25 periods
    loop.add_task(spec_for(hog, "hog", 1, 100000));
    loop.add_task(spec_for(slow, "slow", 10));
    loop.start();
    for (int i = 0; i < 3; ++i) {
        loop.run_cycle();
    }
    // Ticks 0 and 1 ran; ticks 2..25 were missed; the third cycle is tick 26.
    UNSIGNED_LONGLONGS_EQUAL(24, loop.loop_stats().missed_ticks);
    // slow ran at tick 0; its runs due at 10 and 20 fell in the gap: it ran
    // once at tick 26 (not twice or three times), and one run is lost.
    LONGS_EQUAL(2, slow.start_times_us.size());
    LONGS_EQUAL(1, loop.task_stats(1).skipped_runs);
}

TEST(Superloop, KeepsRunsMeanAndMaxPerTask) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_plan_us = {1000, 3000, 2000};
    loop.add_task(spec_for(spy, "spy"));
    loop.start();
    for (int i = 0; i < 3; ++i) {
        loop.run_cycle();
    }
    const fw::TaskStats& stats = loop.task_stats(0);
    UNSIGNED_LONGLONGS_EQUAL(3, stats.runs);
    LONGS_EQUAL(2000, stats.mean_us());
    LONGS_EQUAL(3000, stats.max_us);
    LONGS_EQUAL(2000, stats.last_us);
}

TEST(Superloop, CountsRunsOverTheTaskBudget) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_plan_us = {400, 600, 500, 501};
    loop.add_task(spec_for(spy, "spy", 1, 500));
    loop.start();
    for (int i = 0; i < 4; ++i) {
        loop.run_cycle();
    }
    LONGS_EQUAL(2, loop.task_stats(0).overruns);  // 600 and 501; 500 is within budget
}

TEST(Superloop, ReportsLoadAsTheShareOfThePeriodUsed) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_plan_us = {1000, 3000};
    loop.add_task(spec_for(spy, "spy"));
    loop.start();
    loop.run_cycle();
    loop.run_cycle();
    LONGS_EQUAL(200, loop.loop_stats().mean_load_permille(kPeriod_us));  // (1 + 3) ms of 20 ms
    LONGS_EQUAL(300, loop.loop_stats().max_load_permille(kPeriod_us));
}

TEST(Superloop, ResettingTheMaximaKeepsTheCounters) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    spy.work_plan_us = {15000};
    loop.add_task(spec_for(spy, "spy"));
    loop.start();
    loop.run_cycle();
    loop.reset_maxima();
    LONGS_EQUAL(0, loop.task_stats(0).max_us);
    LONGS_EQUAL(0, loop.loop_stats().max_cycle_us);
    LONGS_EQUAL(1, loop.loop_stats().overruns);
    UNSIGNED_LONGLONGS_EQUAL(1, loop.task_stats(0).runs);
}

TEST(Superloop, RunStopsWhenAskedBeforeTheNextCycle) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    loop.add_task(spec_for(spy, "spy"));
    struct Stopper {
        const SpyTask* spy;
        static bool after_five(void* context) { return static_cast<Stopper*>(context)->spy->start_times_us.size() >= 5; }
    } stopper{&spy};
    loop.run(Stopper::after_five, &stopper);
    LONGS_EQUAL(5, spy.start_times_us.size());
}

TEST(Superloop, FormatsAStatsTableWithARowPerTask) {
    fw::Superloop loop(kPeriod_us);
    SpyTask link;
    SpyTask health;
    link.work_us = 120;
    loop.add_task(spec_for(link, "link"));
    loop.add_task(spec_for(health, "health", 100));
    loop.start();
    loop.run_cycle();
    char table[1024];
    loop.format_stats(table, sizeof table);
    STRCMP_CONTAINS("task", table);
    STRCMP_CONTAINS("link", table);
    STRCMP_CONTAINS("health", table);
    STRCMP_CONTAINS("loop: period_us=10000 cycles=1 overruns=0 missed_ticks=0", table);
}

TEST(Superloop, TruncatesTheStatsTableToTheBufferAndTerminatesIt) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    loop.add_task(spec_for(spy, "spy"));
    char table[40];
    memset(table, 'x', sizeof table);
    const size_t length = loop.format_stats(table, sizeof table);
    LONGS_EQUAL(39, length);
    LONGS_EQUAL('\0', table[39]);
}

TEST(Superloop, RefusesATaskWithAZeroDivisorAsAProgrammingError) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    try {
        loop.add_task(spec_for(spy, "bad", 0));
        FAIL("add_task accepted a zero divisor");
    } catch (const fake::PanicCalled& panic) {
        STRCMP_CONTAINS("rate_divisor > 0", panic.message.c_str());
    }
}

TEST(Superloop, RefusesMoreTasksThanTheTableHolds) {
    fw::Superloop loop(kPeriod_us);
    SpyTask spy;
    for (size_t i = 0; i < fw::Superloop::kMaxTasks; ++i) {
        loop.add_task(spec_for(spy, "spy"));
    }
    CHECK_THROWS(fake::PanicCalled, loop.add_task(spec_for(spy, "one-too-many")));
}
