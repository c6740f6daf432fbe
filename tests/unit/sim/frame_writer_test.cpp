// b21r-robot --frames DIR (tools/sim/frame_writer.hpp): frame-%06u.ppm P6
// files at the configured rate, written under a .tmp name and renamed, the
// newest `keep` kept.
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "hal/pnm.hpp"
#include "sim/frame_writer.hpp"
#include "sim/robot_sim.hpp"
#include "sim/world.hpp"

namespace {

bool exists(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f != nullptr) {
        std::fclose(f);
        return true;
    }
    return false;
}

std::string read_all(const std::string& path) {
    std::string out;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        return out;
    }
    char buffer[4096];
    size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) {
        out.append(buffer, n);
    }
    std::fclose(f);
    return out;
}

std::string frame_name(const char* dir, unsigned n) {
    char name[256];
    std::snprintf(name, sizeof name, "%s/frame-%06u.ppm", dir, n);
    return name;
}

}  // namespace

TEST_GROUP(FrameWriter) {
    char dir[64] = {};
    sim::World world;
    sim::RobotSim* robot = nullptr;
    sim::FrameWriter* writer = nullptr;
    char error[256] = {};

    void setup() override {
        std::snprintf(dir, sizeof dir, "/tmp/b21r_frames_test_XXXXXX");
        CHECK(mkdtemp(dir) != nullptr);
        world.bounds = sim::Bounds{0.0, 0.0, 6.0, 6.0};
        world.start = sim::WorldPose{1.0, 1.0, 0.0};
        robot = new sim::RobotSim;
        sim::SimConfig config;
        CHECK_TRUE(robot->init(world, config, error, sizeof error));
        writer = new sim::FrameWriter;
    }
    void teardown() override {
        delete writer;
        delete robot;
        const std::string command = std::string("rm -rf '") + dir + "'";
        CHECK_EQUAL(0, std::system(command.c_str()));
    }
};

TEST(FrameWriter, WritesP6FramesAtTheRateAndKeepsTheNewest) {
    sim::FrameWriterConfig config;
    config.keep = 3;
    CHECK_TRUE(writer->init(dir, world, robot, config, error, sizeof error));
    CHECK_TRUE(writer->poll(0));                 // frame 1 at once
    CHECK_FALSE(writer->poll(33333));            // frame 2 is due at 33333.3 us
    CHECK_TRUE(writer->poll(33334));
    for (uint64_t t = 33334; t <= 200334; t += 1000) {  // the last poll at 0.200334 s
        writer->poll(t);
    }
    CHECK_EQUAL(7u, writer->last_sequence());  // 1 + floor(0.2 s x 30)
    CHECK_EQUAL(7u, writer->counters().written);
    CHECK_EQUAL(0u, writer->counters().errors);
    CHECK_EQUAL(4u, writer->counters().removed);
    CHECK_FALSE(exists(frame_name(dir, 4)));
    CHECK_TRUE(exists(frame_name(dir, 5)));
    CHECK_TRUE(exists(frame_name(dir, 7)));
    CHECK_FALSE(exists(frame_name(dir, 7) + ".tmp"));
    const std::string bytes = read_all(frame_name(dir, 7));
    hal::pnm::Header header{};
    const hal::pnm::Result r =
        hal::pnm::parse_header(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &header);
    CHECK(r.error == hal::pnm::Error::none);
    CHECK(header.format == hal::pnm::Format::p6_pixmap_raw);
    CHECK_EQUAL(160u, header.width);
    CHECK_EQUAL(120u, header.height);
    CHECK_EQUAL(255u, header.maxval);
    CHECK_EQUAL(header.raster_offset + 57600u, bytes.size());
}

TEST(FrameWriter, WritesOnlyTheNewestWhenPolledLate) {
    sim::FrameWriterConfig config;
    CHECK_TRUE(writer->init(dir, world, robot, config, error, sizeof error));
    CHECK_TRUE(writer->poll(1000000));
    CHECK_TRUE(writer->poll(1000000 + 100001));  // frames 2..4 due
    CHECK_EQUAL(4u, writer->last_sequence());
    CHECK_EQUAL(2u, writer->counters().skipped);
    CHECK_FALSE(exists(frame_name(dir, 2)));
}

TEST(FrameWriter, RefusesAMissingDirectoryAndABadConfig) {
    CHECK_FALSE(writer->init("/nonexistent/b21r", world, robot, sim::FrameWriterConfig{}, error, sizeof error));
    STRCMP_CONTAINS("cannot write", error);
    sim::FrameWriterConfig config;
    config.keep = 1;
    CHECK_FALSE(writer->init(dir, world, robot, config, error, sizeof error));
    CHECK_FALSE(writer->init(dir, world, nullptr, sim::FrameWriterConfig{}, error, sizeof error));
}
