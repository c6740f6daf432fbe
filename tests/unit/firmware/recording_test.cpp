// The host's recordable calls into the firmware (firmware/recording.hpp):
// the header says exactly how the firmware was started, every call is
// recorded with its arguments inside the firmware's scope, and a run records
// its stop answers and one checkpoint per control cycle.
#include <CppUTest/TestHarness.h>

#include <cstring>
#include <string>

#include "fakes/fake_hal.hpp"
#include "fakes/record_fake.hpp"
#include "firmware.hpp"
#include "firmware_fixture.hpp"
#include "hal/recording_format.hpp"
#include "log/log.hpp"
#include "recording.hpp"

namespace {

using fw::recorded::Call;
using fw::recorded::Header;

size_t stored_bytes(const fw::ParamSpec& spec) {
    switch (spec.storage) {
        case fw::ParamSpec::Storage::f64: return sizeof(double);
        case fw::ParamSpec::Storage::u32: return sizeof(uint32_t);
        case fw::ParamSpec::Storage::i32: return sizeof(int32_t);
        case fw::ParamSpec::Storage::boolean: return sizeof(bool);
    }
    return 0;
}

// Headers are big (the parameters): static, as the firmware keeps them.
Header g_written;
Header g_read;
char g_text[hal::recording::kMaxHeaderText_bytes];

struct StopAfter {
    int checks_left;
    bool ever_in_scope = false;
    static bool step(void* self) {
        auto& s = *static_cast<StopAfter*>(self);
        s.ever_in_scope = s.ever_in_scope || fake::record::in_firmware_scope();
        return s.checks_left-- <= 0;
    }
};

}  // namespace

TEST_GROUP(RecordingHeader) {
    fw::Parameters parameters;
    const char* argv[3] = {"b21r-fw", "--record", "run.rec"};

    void setup() override {
        g_written = Header{};
        g_read = Header{};
    }
    void teardown() override { fake::record::reset(); }

    bool round_trip(const fw::FirmwareSetup& setup, char* why, size_t capacity) {
        fw::recorded::describe(&g_written, "b21r-fw", 3, argv, setup, parameters, drv::LogLevel::warning);
        const size_t length = fw::recorded::format_header(g_written, g_text, sizeof g_text);
        CHECK_TRUE(length > 0);
        return fw::recorded::parse_header(g_text, &g_read, why, capacity);
    }
};

TEST(RecordingHeader, KeepsEveryParameterBitForBit) {
    parameters.tape_frame = fw::TapeFramePose{0.1 + 0.2, -1.0 / 3.0, 2.0943951023931953, true};
    parameters.camera.theta_deg = 37.123456789012345;
    parameters.rflex.stale_after_us = 123456;
    char why[160] = {};
    CHECK_TRUE_TEXT(round_trip(fw::FirmwareSetup{"/dev/ttyR0", "stdio", fw::CameraKind::v4l2, "/dev/video0"}, why,
                               sizeof why),
                    why);
    size_t count = 0;
    const fw::ParamSpec* table = fw::parameter_table(&count);
    for (size_t i = 0; i < count; ++i) {
        const void* written = table[i].field(g_written.parameters);
        const void* read = table[i].field(g_read.parameters);
        MEMCMP_EQUAL_TEXT(written, read, stored_bytes(table[i]), table[i].key);
    }
}

TEST(RecordingHeader, KeepsTheSetupTheProgramAndTheLogLevel) {
    char why[160] = {};
    CHECK_TRUE_TEXT(
        round_trip(fw::FirmwareSetup{"sim:rflex", nullptr, fw::CameraKind::ppm_dir, "/tmp/frames", false}, why, sizeof why),
        why);
    const fw::FirmwareSetup setup = fw::recorded::setup_of(g_read);
    STRCMP_EQUAL("sim:rflex", setup.serial_path);
    POINTERS_EQUAL(nullptr, setup.console);
    CHECK_TRUE(setup.camera_kind == fw::CameraKind::ppm_dir);
    STRCMP_EQUAL("/tmp/frames", setup.camera_path);
    CHECK_FALSE(setup.best_method);
    CHECK_TRUE(g_read.log_level == drv::LogLevel::warning);
    STRCMP_EQUAL("b21r-fw", g_read.program);
    STRCMP_EQUAL("b21r-fw --record run.rec", g_read.command);
}

TEST(RecordingHeader, AnUnknownParameterNamesItsLine) {
    Header header{};
    char why[160] = {};
    CHECK_FALSE(fw::recorded::parse_header("program=b21r-fw\nserial=/dev/ttyR0\nparam.no.such=1\n", &header, why, sizeof why));
    STRCMP_EQUAL("header line 3: unknown parameter 'no.such' (recorded by another build?)", why);
}

TEST(RecordingHeader, ABadValueNamesItsLineAndKey) {
    Header header{};
    char why[160] = {};
    CHECK_FALSE(fw::recorded::parse_header("program=x\nparam.rflex.stale_after_ms=soon\n", &header, why, sizeof why));
    STRCMP_EQUAL("header line 2: bad value 'soon' for param.rflex.stale_after_ms", why);
}

TEST(RecordingHeader, AHeaderWithoutTheSerialPortIsRefused) {
    Header header{};
    char why[160] = {};
    CHECK_FALSE(fw::recorded::parse_header("program=b21r-fw\ncamera_kind=none\n", &header, why, sizeof why));
    STRCMP_EQUAL("the header has no serial line", why);
}

TEST(RecordingHeader, OpeningARecordingWritesTheHeaderThatDescribesTheRun) {
    const fw::FirmwareSetup setup{"/dev/ttyR0", "stdio", fw::CameraKind::none, nullptr};
    CHECK_TRUE(fw::recorded::open_recording("b21r-fw", "run.rec", 3, argv, setup, parameters, drv::LogLevel::info));
    CHECK_TRUE(fake::record::is_open());
    STRCMP_EQUAL("run.rec", fake::record::path().c_str());
    char why[160] = {};
    CHECK_TRUE_TEXT(fw::recorded::parse_header(fake::record::header_text().c_str(), &g_read, why, sizeof why), why);
    STRCMP_EQUAL("/dev/ttyR0", g_read.serial_path);
    CHECK_TRUE(fw::recorded::close_recording("b21r-fw", "run.rec"));
    CHECK_FALSE(fake::record::is_open());
}

TEST_GROUP(RecordedCalls) {
    fw::Firmware* firmware = nullptr;
    char why[160] = {};

    void setup() override {
        firmware_fixture::reset_fakes();
        firmware = new fw::Firmware();
        CHECK_TRUE(fw::recorded::start(*firmware, fw::FirmwareSetup{"/dev/ttyR0", nullptr, fw::CameraKind::none, nullptr},
                                       fw::Parameters{}));
    }
    void teardown() override {
        delete firmware;
        firmware_fixture::reset_fakes();
    }
};

TEST(RecordedCalls, StartIsRecordedAndLeavesTheFirmwaresScope) {
    LONGS_EQUAL(1, fake::record::host_calls().size());
    LONGS_EQUAL(static_cast<long>(Call::start), static_cast<long>(fake::record::host_calls()[0].call));
    CHECK_FALSE(fake::record::in_firmware_scope());
}

TEST(RecordedCalls, AHostCallCarriesItsArgumentsBitForBit) {
    fw::recorded::set_goal(*firmware, 1.5, 0.1 + 0.2);
    const hal::HostCall& call = fake::record::host_calls().back();
    LONGS_EQUAL(static_cast<long>(Call::set_goal), static_cast<long>(call.call));
    UNSIGNED_LONGLONGS_EQUAL(hal::recording::double_bits(1.5), call.args[0]);
    UNSIGNED_LONGLONGS_EQUAL(hal::recording::double_bits(0.1 + 0.2), call.args[1]);
    CHECK_TRUE(firmware->goal_set());
}

TEST(RecordedCalls, ARecordedCallIsRepeatedByDispatch) {
    fw::recorded::set_pose(*firmware, app::localization::Pose2{2.0, 3.0, 0.5});
    const hal::HostCall recorded = fake::record::host_calls().back();
    auto* other = new fw::Firmware();
    CHECK_TRUE(fw::recorded::dispatch(*other, recorded));
    CHECK_TRUE(other->pose_known());
    DOUBLES_EQUAL(2.0, other->world_pose().x_m, 0.0);
    DOUBLES_EQUAL(0.5, other->world_pose().theta_rad, 0.0);
    delete other;
}

TEST(RecordedCalls, StartRunAndShutDownAreTheReplaysOwnToMake) {
    hal::HostCall call{static_cast<uint32_t>(Call::run), {0, 0, 0}, nullptr};
    CHECK_FALSE(fw::recorded::dispatch(*firmware, call));
}

TEST(RecordedCalls, ARunRecordsEveryStopAnswerAndOneCheckpointPerControlCycle) {
    StopAfter stop{35};
    fw::recorded::run(*firmware, StopAfter::step, &stop);
    LONGS_EQUAL(36, fake::record::host_stops().size());
    CHECK_TRUE(fake::record::host_stops().back());
    LONGS_EQUAL(static_cast<long>(firmware->control_cycles()), fake::record::checkpoints().size());
    UNSIGNED_LONGLONGS_EQUAL(firmware->control_cycles(), fake::record::checkpoints().back().control_cycle);
}

TEST(RecordedCalls, TheHostsOwnStopCheckRunsOutsideTheFirmwaresScope) {
    StopAfter stop{3};
    fw::recorded::run(*firmware, StopAfter::step, &stop);
    CHECK_FALSE(stop.ever_in_scope);
    CHECK_FALSE(fake::record::in_firmware_scope());
}
