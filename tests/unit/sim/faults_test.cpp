// Fault injection on the robot's outgoing stream (rates honoured with a
// fixed seed, stall start and end, hang-up timing), and the facade's promise
// of no heap use after init.
#include <CppUTest/TestHarness.h>
#include <CppUTest/TestMemoryAllocator.h>

#include "sim/faults.hpp"
#include "sim_harness.hpp"

using simtest::Bytes;

namespace {

constexpr int kFrames = 4000;

struct Run {
    sim::FaultCounters counters;
    Bytes wire;
    int changed_frames;
};

Run inject(const sim::FaultConfig& config, uint64_t seed) {
    sim::FaultInjector f;
    f.init(config, seed);
    const Bytes frame = simtest::hex("1B 02 02 00 0B 00 09 1B 03");
    Run run{};
    uint8_t out[64];
    for (int i = 0; i < kFrames; ++i) {
        const size_t n = f.apply(frame.data(), frame.size(), static_cast<uint64_t>(i) * 1000, out);
        run.wire.insert(run.wire.end(), out, out + n);
        if (n == frame.size() && !std::equal(frame.begin(), frame.end(), out)) ++run.changed_frames;
    }
    run.counters = f.counters();
    return run;
}

}  // namespace

TEST_GROUP(Faults){};

TEST(Faults, DropsWholeFramesAtRoughlyTheConfiguredRate) {
    sim::FaultConfig c;
    c.drop_rate = 0.25;
    const Run r = inject(c, 11);
    CHECK(r.counters.frames_dropped > 900 && r.counters.frames_dropped < 1100);
    LONGS_EQUAL((kFrames - r.counters.frames_dropped) * 9, r.wire.size());  // the rest arrive whole
}

TEST(Faults, CorruptsOneByteOfAFrameAtRoughlyTheConfiguredRate) {
    sim::FaultConfig c;
    c.corrupt_rate = 0.1;
    const Run r = inject(c, 12);
    CHECK(r.counters.frames_corrupted > 340 && r.counters.frames_corrupted < 460);
    LONGS_EQUAL(r.counters.frames_corrupted, r.changed_frames);
    LONGS_EQUAL(kFrames * 9, r.wire.size());
}

TEST(Faults, InsertsGarbageBetweenFramesAtRoughlyTheConfiguredRate) {
    sim::FaultConfig c;
    c.garbage_rate = 0.2;
    const Run r = inject(c, 13);
    CHECK(r.counters.garbage_bursts > 700 && r.counters.garbage_bursts < 900);
    LONGS_EQUAL(kFrames * 9 + r.counters.garbage_bytes, r.wire.size());
    CHECK(r.counters.garbage_bytes >= r.counters.garbage_bursts);
}

TEST(Faults, PassesEverythingWhenNoFaultIsConfigured) {
    const Run r = inject(sim::FaultConfig(), 14);
    LONGS_EQUAL(kFrames * 9, r.wire.size());
    LONGS_EQUAL(0, r.changed_frames);
}

TEST(Faults, TheSameSeedGivesTheSameFaults) {
    sim::FaultConfig c;
    c.drop_rate = 0.1;
    c.corrupt_rate = 0.1;
    c.garbage_rate = 0.1;
    CHECK(inject(c, 5).wire == inject(c, 5).wire);
    CHECK(inject(c, 5).wire != inject(c, 6).wire);
}

TEST(Faults, StallsFromItsStartForItsDuration) {
    sim::FaultConfig c;
    c.stall_after_s = 1.0;
    c.stall_for_s = 0.5;
    sim::FaultInjector f;
    f.init(c, 1);
    CHECK_FALSE(f.stalled(999999));
    CHECK_TRUE(f.stalled(1000000));
    CHECK_TRUE(f.stalled(1499999));
    CHECK_FALSE(f.stalled(1500000));
}

TEST(Faults, ReportsStopDuringTheStallAndResumeAfterIt) {
    sim::SimConfig config = simtest::quiet_config();
    config.faults.stall_after_s = 1.0;
    config.faults.stall_for_s = 0.5;
    simtest::Harness h(simtest::world_from(""), config);
    h.send(simtest::odometry_req(100000, 3));
    h.run_s(2.5);
    int before = 0, during = 0, after = 0;
    for (const simtest::Decoded& d : h.of(2, 33)) {
        const uint32_t t_ms = d.u32(4);
        if (t_ms < 1000) ++before;
        else if (t_ms < 1500) ++during;
        else ++after;
    }
    LONGS_EQUAL(18, before);
    LONGS_EQUAL(0, during);
    LONGS_EQUAL(20, after);
    LONGS_EQUAL(10, h.robot.counters().faults.frames_stalled);
}

TEST(Faults, DroppedAndCorruptedReportsReachTheHostAtRoughlyTheRates) {
    sim::SimConfig config = simtest::quiet_config();
    config.faults.drop_rate = 0.2;
    config.faults.corrupt_rate = 0.1;
    simtest::Harness h(simtest::world_from(""), config);
    h.send(simtest::odometry_req(10000, 3));
    h.run_s(10.0);
    const sim::DeviceCounters c = h.robot.counters();
    LONGS_EQUAL(1998, c.mot_reports);  // from 11 ms to 9991 ms, two axes
    CHECK(c.faults.frames_dropped > 340 && c.faults.frames_dropped < 460);
    const size_t good = h.of(2, 33).size();
    CHECK(good > 1350 && good < 1530);  // 0.8 x 0.9 x 2000 = 1440
    CHECK(h.bad_frames > 100);
}

TEST(Faults, GarbageBetweenReportsDoesNotHideTheReports) {
    sim::SimConfig config = simtest::quiet_config();
    config.faults.garbage_rate = 0.3;
    simtest::Harness h(simtest::world_from(""), config);
    h.send(simtest::odometry_req(10000, 3));
    h.run_s(2.0);
    CHECK(h.robot.counters().faults.garbage_bursts > 80);
    CHECK(h.of(2, 33).size() > 350);  // 400 sent; a burst ending in ESC can cost the next frame
}

TEST(Faults, AsksForTheHangUpAtItsTime) {
    sim::SimConfig config = simtest::quiet_config();
    config.faults.hang_up_after_s = 2.0;
    simtest::Harness h(simtest::world_from(""), config);
    h.run_us(1999000);
    CHECK_FALSE(h.robot.hang_up_due());
    h.run_us(1000);
    CHECK_TRUE(h.robot.hang_up_due());
}

TEST(Faults, NeverAsksForAHangUpByDefault) {
    simtest::Harness h(simtest::world_from(""));
    h.run_s(5.0);
    CHECK_FALSE(h.robot.hang_up_due());
}

TEST(Faults, RejectsARateOutsideZeroToOne) {
    sim::SimConfig config = simtest::quiet_config();
    config.faults.drop_rate = 1.5;
    sim::RobotSim robot;
    char error[120] = "";
    CHECK_FALSE(robot.init(simtest::world_from(""), config, error, sizeof error));
    STRCMP_CONTAINS("rate", error);
}

// ---- no heap after init ---------------------------------------------------------------

namespace {
class CountingAllocator : public TestMemoryAllocator {
   public:
    explicit CountingAllocator(TestMemoryAllocator* real) : m_real(real) {}
    char* alloc_memory(size_t size, const char* file, size_t line) override {
        ++count;
        return m_real->alloc_memory(size, file, line);
    }
    void free_memory(char* memory, size_t size, const char* file, size_t line) override {
        m_real->free_memory(memory, size, file, line);
    }
    int count = 0;

   private:
    TestMemoryAllocator* m_real;
};
}  // namespace

TEST(Faults, TheRobotNeverAllocatesAfterInit) {
    sim::SimConfig config = simtest::quiet_config();
    config.link_bytes_per_s = 11520;
    config.sonar_misreading_rate = 0.01;
    config.faults.drop_rate = 0.05;
    config.faults.corrupt_rate = 0.05;
    config.faults.garbage_rate = 0.05;
    config.drive.slip_trans_m_per_sqrt_m = 0.01;
    const sim::World world = simtest::world_from("box 4.5 3 0.2 2\ncircle 2 2 0.3\n");
    const Bytes setup = [] {
        Bytes b;
        for (const Bytes& f : {simtest::odometry_req(100000, 3), simtest::dio_req(100000), simtest::sonar_run(true),
                               simtest::brake_release(),
                               simtest::hex("1B 02 06 00 00 15 00 00 00 00 00 00 00 46 00 00 00 0A 00 00 00 14 00 "
                                            "00 00 96 02 DF 1B 03")}) {
            b.insert(b.end(), f.begin(), f.end());
        }
        return b;
    }();
    const Bytes drive = simtest::set_dir(0, 51500, 103000);
    const Bytes status = simtest::sys_status_req();
    sim::RobotSim* robot = new sim::RobotSim();
    char error[120];
    CHECK_TRUE(robot->init(world, config, error, sizeof error));

    TestMemoryAllocator* const real_new = getCurrentNewAllocator();
    TestMemoryAllocator* const real_array = getCurrentNewArrayAllocator();
    TestMemoryAllocator* const real_malloc = getCurrentMallocAllocator();
    CountingAllocator new_counter(real_new);
    CountingAllocator array_counter(real_array);
    CountingAllocator malloc_counter(real_malloc);
    setCurrentNewAllocator(&new_counter);
    setCurrentNewArrayAllocator(&array_counter);
    setCurrentMallocAllocator(&malloc_counter);
    uint8_t sink[512];
    uint64_t now = 0;
    robot->advance_to(now);
    robot->host_to_robot(setup.data(), setup.size());
    for (int cycle = 0; cycle < 400; ++cycle) {  // 4 s: drive into the box, bump, stream
        if (cycle % 10 == 0) {
            robot->host_to_robot(drive.data(), drive.size());
            robot->host_to_robot(status.data(), status.size());
        }
        now += 10000;
        robot->advance_to(now);
        while (robot->robot_to_host(sink, sizeof sink) > 0) {
        }
    }
    const uint32_t collisions = robot->collisions();
    setCurrentNewAllocator(real_new);
    setCurrentNewArrayAllocator(real_array);
    setCurrentMallocAllocator(real_malloc);
    delete robot;
    LONGS_EQUAL(0, new_counter.count);
    LONGS_EQUAL(0, array_counter.count);
    LONGS_EQUAL(0, malloc_counter.count);
    LONGS_EQUAL(1, collisions);  // the run did exercise the contact path
}
