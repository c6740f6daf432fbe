// The simulated camera's frame source (tools/sim/sim_camera_source.hpp): the
// frame of the robot's true pose, through the renderer; capture failures and
// a random light from the seed; frames begun at their capture, and before it.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>
#include <new>
#include <thread>

#include "sim/camera_render.hpp"
#include "sim/robot_sim.hpp"
#include "sim/sim_camera_source.hpp"
#include "sim/world.hpp"
#include "sim_harness.hpp"
#include "vision/image.hpp"

namespace {

sim::World source_world() {
    sim::World w;
    w.bounds = sim::Bounds{0.0, 0.0, 6.0, 6.0};
    sim::Tape red;
    red.colour = sim::TapeColour::red;
    red.x1_m = 2.6;
    red.y1_m = 0.5;
    red.x2_m = 2.6;
    red.y2_m = 3.5;
    w.tapes = {red};
    w.start = sim::WorldPose{1.2, 2.0, 0.0};  // the tape 1.4 m ahead, across the view
    return w;
}

// The same room with a blue mover crossing the view 1 m ahead of the robot
// at 1 m/s.
sim::World mover_world() {
    sim::World w = source_world();
    sim::Mover mover;
    mover.radius_m = 0.2;
    mover.path = {sim::Waypoint{2.2, 1.4}, sim::Waypoint{2.2, 2.6}};
    mover.speed_mps = 1.0;
    mover.attributes.base = sim::BaseColour::blue;
    w.movers = {mover};
    return w;
}

uint8_t g_frame[hal::sim::kSimCameraFrameBytes];
app::vision::FrameImage g_expected;
uint8_t g_slots[3][hal::sim::kSimCameraFrameBytes];  // drive_and_read()'s buffers

void send(sim::RobotSim* robot, const simtest::Bytes& bytes) { robot->host_to_robot(bytes.data(), bytes.size()); }

}  // namespace

TEST_GROUP(SimCameraSource) {
    sim::World world = source_world();
    char error[128] = {};
    sim::RobotSim* robot_sim = nullptr;  // 16 KiB of link rings: off the stack
    sim::RobotSim& robot() { return *robot_sim; }
    void setup() override {
        robot_sim = new sim::RobotSim;
        sim::SimConfig config;
        CHECK_TRUE(robot().init(world, config, error, sizeof error));
    }
    void teardown() override { delete robot_sim; }
    // A source whose frames have no noise (only those are shared with the
    // band helper) and whose renderer has the helper; false, and said so,
    // on a single CPU (no helper: no frame is begun at its capture).
    bool noiseless_source_with_helper(sim::SimCameraSource* source, sim::SimCameraSourceConfig* config) {
        if (std::thread::hardware_concurrency() < 2) {
            UT_PRINT("a single CPU: no band helper, no frame is begun at its capture");
            return false;
        }
        config->render.light.noise_sigma_levels = 0.0;
        CHECK_TRUE(source->init(world, &robot(), *config, error, sizeof error));
        CHECK_TRUE(source->renderer().start_band_helper());
        return true;
    }
    // The room with the mover crossing the view, the robot at its start.
    void use_mover_world() {
        delete robot_sim;
        world = mover_world();
        robot_sim = new sim::RobotSim;
        CHECK_TRUE(robot().init(world, sim::SimConfig{}, error, sizeof error));
    }
    // Captures 1-4, slot 0's (2 and 4) into g_frame and read, slot 1's into
    // `other`: capture 6 is then likely read, 5 is not.
    void read_captures_two_and_four(sim::SimCameraSource* source, uint8_t* other) {
        for (int capture = 1; capture <= 4; ++capture) {
            const int slot = capture % 2;
            CHECK_TRUE(source->capture(0, slot, slot == 0 ? g_frame : other, sizeof g_frame));
            if (slot == 0) {
                CHECK_TRUE(source->develop(0, g_frame, sizeof g_frame));
            }
        }
    }
    // g_frame is the frame a fresh renderer of `config` draws of the robot's
    // true pose with the mover at `at`.
    bool frame_shows_the_mover_at(const sim::SimCameraSourceConfig& config, sim::MoverPoint at) {
        sim::CameraRenderer reference;
        CHECK_TRUE(reference.init(world, config.render, error, sizeof error));
        const sim::Pose pose = robot().true_pose();
        reference.set_mover_position(0, at.x_m, at.y_m);
        reference.render(pose.x_m, pose.y_m, pose.theta_rad, g_expected.view());
        return std::memcmp(g_expected.pixels, g_frame, sizeof g_frame) == 0;
    }
    // The firmware's rhythm on the robot's clock: a tick every 10 ms (the
    // robot advanced to it, then anticipate()), a frame due every 1/30 s
    // captured at the first tick at or after it (ticks 0, 4 and 7 of a
    // cycle of ten), into the next of three buffers, and every tenth tick a
    // control cycle that reads the newest frame (the one taken at tick 7 of
    // the cycle before). Its commands go on the link at `rhythm.command_tick`
    // of every cycle, before that tick's capture, as the firmware's link
    // task runs before its camera task: at tick 7 as in the suite's worlds,
    // or at tick 0 right after the read. The drive gets a new turn rate every
    // cycle, as the firmware's steering does, unless `rhythm.steady_turn`.
    // In cycle `rhythm.meddle_cycle`, at `rhythm.meddle_tick`, a command the
    // prediction at the read could not know of. Checks every frame read
    // against the scene at its capture (the robot's pose and the mover's
    // place then).
    struct Rhythm {
        int cycles;
        int command_tick;
        bool steady_turn;
        int meddle_cycle;  // -1: none
        int meddle_tick;
    };
    struct Reads {
        int reads;
        uint32_t anticipated_at_reads;  // frames anticipate() began inside develop()
    };
    Reads drive_and_read(sim::SimCameraSource* source, const sim::SimCameraSourceConfig& config,
                         const Rhythm& rhythm) {
        sim::CameraRenderer reference;
        CHECK_TRUE(reference.init(world, config.render, error, sizeof error));
        sim::Pose taken_pose[3] = {};
        sim::MoverPoint taken_place[3] = {};
        send(&robot(), simtest::brake_release());
        uint64_t frames_due = 0;
        int newest = -1, captures = 0, right = 0;
        Reads result{0, 0};
        for (uint64_t tick = 0; tick < static_cast<uint64_t>(rhythm.cycles) * 10u; ++tick) {
            const uint64_t now_us = tick * 10000u;
            robot().advance_to(now_us);
            source->anticipate();
            const int cycle = static_cast<int>(tick / 10u);
            const int tick_in_cycle = static_cast<int>(tick % 10u);
            if (tick_in_cycle == 0 && newest >= 0) {
                const uint32_t anticipated_before = source->frames_anticipated();
                CHECK_TRUE(source->develop(newest, g_slots[newest], sizeof g_slots[newest]));
                result.anticipated_at_reads += source->frames_anticipated() - anticipated_before;
                ++result.reads;
                reference.set_mover_position(0, taken_place[newest].x_m, taken_place[newest].y_m);
                reference.render(taken_pose[newest].x_m, taken_pose[newest].y_m, taken_pose[newest].theta_rad,
                                 g_expected.view());
                right += std::memcmp(g_expected.pixels, g_slots[newest], sizeof g_slots[newest]) == 0 ? 1 : 0;
                newest = -1;
            }
            if (tick_in_cycle == rhythm.command_tick) {
                const uint32_t turn = rhythm.steady_turn ? 1u : static_cast<uint32_t>(cycle % 3);
                send(&robot(), simtest::set_dir(0, 10300, 103000));  // 0.1 m/s
                send(&robot(), simtest::set_dir(1, 4000u * turn, 100000, 35000));
            }
            if (cycle == rhythm.meddle_cycle && tick_in_cycle == rhythm.meddle_tick) {
                send(&robot(), simtest::set_dir(1, 30000, 100000, 35000));
            }
            const uint64_t due = now_us * 30u / 1000000u;
            if (due > frames_due) {
                frames_due = due;
                const int slot = captures++ % 3;
                CHECK_TRUE(source->capture(now_us, slot, g_slots[slot], sizeof g_slots[slot]));
                taken_pose[slot] = robot().true_pose();
                taken_place[slot] = robot().mover_position(0);
                newest = slot;
            }
        }
        LONGS_EQUAL(result.reads, right);
        return result;
    }
    // g_frame is the first frame a renderer of `config` draws of the robot's true pose.
    bool frame_is_a_fresh_renderers(const sim::SimCameraSourceConfig& config) {
        sim::CameraRenderer reference;
        CHECK_TRUE(reference.init(world, config.render, error, sizeof error));
        const sim::Pose pose = robot().true_pose();
        reference.render(pose.x_m, pose.y_m, pose.theta_rad, g_expected.view());
        return std::memcmp(g_expected.pixels, g_frame, sizeof g_frame) == 0;
    }
};

TEST(SimCameraSource, RendersTheRobotsTruePose) {
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    config.render.light.noise_sigma_levels = 0.0;
    CHECK_TRUE(source.init(world, &robot(), config, error, sizeof error));
    hal::sim::SimCamera& camera = source;
    CHECK_TRUE(camera.capture(1000, 0, g_frame, sizeof g_frame));
    CHECK_TRUE(camera.develop(0, g_frame, sizeof g_frame));
    CHECK_EQUAL(1u, source.frames_rendered());
    CHECK_TRUE(frame_is_a_fresh_renderers(config));
    // The red tape crosses the image centre (row 60, column 80: byte offset).
    const uint8_t* centre = g_frame + ((60 - 1) * 160 + (80 - 1)) * 3;
    CHECK(centre[0] > 1.8 * centre[1] && centre[0] > 1.7 * centre[2]);
}

TEST(SimCameraSource, AFrameIsRenderedOnlyWhenDevelopedAndShowsTheSceneAtItsCapture) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    CHECK_TRUE(source.init(world, &robot(), config, error, sizeof error));
    robot().advance_to(0);
    CHECK_TRUE(source.capture(0, 2, g_frame, sizeof g_frame));
    const sim::MoverPoint taken = robot().mover_position(0);
    CHECK_EQUAL(1u, source.frames_captured());
    CHECK_EQUAL(0u, source.frames_rendered());
    robot().advance_to(300000);  // the mover 0.3 m on
    CHECK(std::fabs(robot().mover_position(0).y_m - taken.y_m) > 0.25);
    CHECK_TRUE(source.develop(2, g_frame, sizeof g_frame));
    CHECK_EQUAL(1u, source.frames_rendered());
    CHECK_TRUE(frame_shows_the_mover_at(config, taken));
    // ... and not the scene now.
    CHECK_FALSE(frame_shows_the_mover_at(config, robot().mover_position(0)));
    // A second develop of the same capture renders nothing again.
    CHECK_TRUE(source.develop(2, g_frame, sizeof g_frame));
    CHECK_EQUAL(1u, source.frames_rendered());
}

TEST(SimCameraSource, BeginsAtItsCaptureEachFrameThatComesAsManyCapturesAfterTheLastReadAsThatDidAfterTheOneBefore) {
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    // The firmware's way: every capture into a free slot, every third one
    // read (the newest at a control cycle), the others given back unread.
    int reads = 0;
    for (int capture = 1; capture <= 30; ++capture) {
        const int slot = capture % 2;
        std::memset(g_frame, 0xA5, sizeof g_frame);
        CHECK_TRUE(source.capture(static_cast<uint64_t>(capture) * 33333u, slot, g_frame, sizeof g_frame));
        if (capture % 3 == 0) {
            CHECK_TRUE(source.develop(slot, g_frame, sizeof g_frame));
            ++reads;
            CHECK_TRUE(frame_is_a_fresh_renderers(config));
        }
    }
    // The first two reads tell the interval; every read after them was
    // begun at its capture, and no frame given back unread was.
    CHECK_EQUAL(static_cast<uint32_t>(reads - 2), source.frames_begun());
    CHECK_EQUAL(source.frames_begun(), source.frames_begun_and_read());
    CHECK_EQUAL(static_cast<uint32_t>(reads), source.frames_rendered());
}

TEST(SimCameraSource, DrawsAtItsReadAFrameBegunAtItsCaptureThatAnotherFramesReadLeft) {
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    static uint8_t other[hal::sim::kSimCameraFrameBytes];
    read_captures_two_and_four(&source, other);
    CHECK_EQUAL(0u, source.frames_begun());
    CHECK_TRUE(source.capture(0, 1, other, sizeof other));      // capture 5
    CHECK_TRUE(source.capture(0, 0, g_frame, sizeof g_frame));  // capture 6: begun
    CHECK_EQUAL(1u, source.frames_begun());
    // Capture 5 read first: its render opens a frame of its own, which
    // leaves capture 6's; that one is drawn whole at its own read.
    CHECK_TRUE(source.develop(1, other, sizeof other));
    std::memset(g_frame, 0xA5, sizeof g_frame);
    CHECK_TRUE(source.develop(0, g_frame, sizeof g_frame));
    CHECK_EQUAL(0u, source.frames_begun_and_read());
    CHECK_EQUAL(4u, source.frames_rendered());
    CHECK_TRUE(frame_is_a_fresh_renderers(config));
}

TEST(SimCameraSource, WithNoiseEveryCaptureIsRenderedAtOnceInCaptureOrder) {
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    config.render.light.noise_sigma_levels = 3.0;
    CHECK_TRUE(source.init(world, &robot(), config, error, sizeof error));
    CHECK_TRUE(source.capture(0, 0, g_frame, sizeof g_frame));
    CHECK_EQUAL(1u, source.frames_rendered());
    CHECK_TRUE(source.develop(0, g_frame, sizeof g_frame));
    CHECK_EQUAL(1u, source.frames_rendered());
    // The noise stream's first frame, as a renderer of the same seed draws it.
    CHECK_TRUE(frame_is_a_fresh_renderers(config));
}

TEST(SimCameraSource, RefusesASmallBufferAndFailsCapturesAtItsRate) {
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    config.failure_rate = 1.0;
    CHECK_TRUE(source.init(world, &robot(), config, error, sizeof error));
    CHECK_FALSE(source.render(0, g_frame, sizeof g_frame));
    config.failure_rate = 0.0;
    CHECK_TRUE(source.init(world, &robot(), config, error, sizeof error));
    CHECK_FALSE(source.render(0, g_frame, sizeof g_frame - 1));
    CHECK_TRUE(source.render(0, g_frame, sizeof g_frame));
    config.failure_rate = 0.25;
    CHECK_TRUE(source.init(world, &robot(), config, error, sizeof error));
    int failed = 0;
    for (int k = 0; k < 400; ++k) {
        failed += source.render(0, g_frame, sizeof g_frame) ? 0 : 1;
    }
    CHECK(failed > 60 && failed < 140);
    config.failure_rate = 2.0;
    CHECK_FALSE(source.init(world, &robot(), config, error, sizeof error));
    CHECK_FALSE(source.init(world, nullptr, sim::SimCameraSourceConfig{}, error, sizeof error));
}

TEST(SimCameraSource, DrawsARandomLightFromTheSeed) {
    sim::SimCameraSource a;
    sim::SimCameraSource b;
    sim::SimCameraSourceConfig config;
    config.random_light = true;
    config.render.seed = 9;
    CHECK_TRUE(a.init(world, &robot(), config, error, sizeof error));
    CHECK_TRUE(b.init(world, &robot(), config, error, sizeof error));
    DOUBLES_EQUAL(a.renderer().illumination().gain, b.renderer().illumination().gain, 0.0);
    CHECK(a.renderer().illumination().gain >= 0.6 && a.renderer().illumination().gain <= 1.3);
    CHECK(a.renderer().illumination().noise_sigma_levels > 0.0);
    config.render.seed = 10;
    CHECK_TRUE(b.init(world, &robot(), config, error, sizeof error));
    CHECK(a.renderer().illumination().gain != b.renderer().illumination().gain);
}

TEST(SimCameraSource, BeginsAFrameWithAMoverAtItsCaptureAndShowsTheMoverWhereItWasThen) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    // Every third capture read, as the firmware does; the mover walks on
    // 33 ms between captures, and 20 ms more before a read.
    int reads = 0, compared = 0;
    for (int capture = 1; capture <= 18; ++capture) {
        const int slot = capture % 2;
        robot().advance_to(static_cast<uint64_t>(capture) * 33333u);
        std::memset(g_frame, 0xA5, sizeof g_frame);
        CHECK_TRUE(source.capture(0, slot, g_frame, sizeof g_frame));
        const sim::MoverPoint taken = robot().mover_position(0);
        if (capture % 3 != 0) {
            continue;
        }
        robot().advance_to(static_cast<uint64_t>(capture) * 33333u + 20000u);
        CHECK_TRUE(source.develop(slot, g_frame, sizeof g_frame));
        ++reads;
        compared += frame_shows_the_mover_at(config, taken) ? 1 : 0;
    }
    LONGS_EQUAL(reads, compared);
    CHECK_EQUAL(static_cast<uint32_t>(reads - 2), source.frames_begun());
    CHECK_EQUAL(source.frames_begun(), source.frames_begun_and_read());
}

TEST(SimCameraSource, DrawsAtItsReadWithItsOwnMoverPlacesAFrameBegunThatAnotherFramesReadLeft) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    static uint8_t other[hal::sim::kSimCameraFrameBytes];
    read_captures_two_and_four(&source, other);
    robot().advance_to(100000);
    CHECK_TRUE(source.capture(0, 1, other, sizeof other));  // capture 5
    robot().advance_to(300000);  // the mover 0.2 m on
    CHECK_TRUE(source.capture(0, 0, g_frame, sizeof g_frame));  // capture 6: begun, the mover placed
    const sim::MoverPoint taken = robot().mover_position(0);
    CHECK_EQUAL(1u, source.frames_begun());
    // Capture 5 read first: its mover placed where it was then, which
    // leaves capture 6's frame; that one is drawn whole at its own read,
    // with capture 6's place.
    CHECK_TRUE(source.develop(1, other, sizeof other));
    std::memset(g_frame, 0xA5, sizeof g_frame);
    CHECK_TRUE(source.develop(0, g_frame, sizeof g_frame));
    CHECK_EQUAL(0u, source.frames_begun_and_read());
    CHECK_TRUE(frame_shows_the_mover_at(config, taken));
}

TEST(SimCameraSource, BeginsTheNextFrameReadAtTheReadBeforeAndTheCaptureKeepsItWhenThePredictionHolds) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    const Reads got = drive_and_read(&source, config, Rhythm{12, 7, false, -1, 0});
    CHECK_EQUAL(12 - 1, got.reads);
    // The first two reads tell the rhythm; every read after them was begun
    // ahead, at the read before (nothing on the link then), and kept at its
    // capture, and so was the frame a 13th cycle would read.
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), source.frames_anticipated());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), got.anticipated_at_reads);
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), source.frames_anticipated_and_kept());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 2), source.frames_begun_and_read());
}

TEST(SimCameraSource, BeginsTheNextFrameAgainWhenTheCommandsAfterTheReadChangeTheMotion) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    const Reads got = drive_and_read(&source, config, Rhythm{12, 0, false, -1, 0});
    // Begun at each read, then again once the cycle's new turn rate has
    // come over the link; the second one is kept.
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), got.anticipated_at_reads);
    CHECK_EQUAL(static_cast<uint32_t>(2 * (got.reads - 1)), source.frames_anticipated());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), source.frames_anticipated_and_kept());
}

TEST(SimCameraSource, KeepsTheFrameBegunAtTheReadWhenTheCommandsAfterItLeaveTheMotionAsItWas) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    const Reads got = drive_and_read(&source, config, Rhythm{12, 0, true, -1, 0});
    // Predicted at each read and again after the bytes, the same pose: not
    // begun again.
    CHECK_EQUAL(static_cast<uint32_t>(2 * (got.reads - 1)), source.poses_predicted());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), source.frames_anticipated());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), source.frames_anticipated_and_kept());
}

TEST(SimCameraSource, BeginsAgainAFrameBegunAheadWhenACommandComesBeforeItsCapture) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    const Reads got = drive_and_read(&source, config, Rhythm{12, 7, false, 6, 3});  // (the frames checked there)
    CHECK_EQUAL(static_cast<uint32_t>(got.reads), source.frames_anticipated());  // one begun twice
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), source.frames_anticipated_and_kept());
}

TEST(SimCameraSource, BeginsAtItsCaptureAFrameBegunAheadWhosePredictedPoseWasWrong) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    // The command in the tick before the capture: taken in on the way to it,
    // too late to predict again.
    const Reads got = drive_and_read(&source, config, Rhythm{12, 7, false, 6, 6});  // (the frames checked there)
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 1), source.frames_anticipated());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 2), source.frames_anticipated_and_kept());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 2), source.frames_begun_and_read());  // that one begun at its capture
}

TEST(SimCameraSource, AnticipatesNothingWhenTurnedOff) {
    use_mover_world();
    sim::SimCameraSource source;
    sim::SimCameraSourceConfig config;
    if (!noiseless_source_with_helper(&source, &config)) {
        return;
    }
    source.set_anticipation(false);
    const Reads got = drive_and_read(&source, config, Rhythm{6, 7, false, -1, 0});
    CHECK_EQUAL(0u, source.frames_anticipated());
    CHECK_EQUAL(static_cast<uint32_t>(got.reads - 2), source.frames_begun_and_read());  // begun at their captures
}
