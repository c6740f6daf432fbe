// The real rflex-dump binary (../shared/CONTRACTS.md section 2): worked-example
// bytes of the fact sheet (section 6) in, JSON out; garbage and truncated
// input reported, never a crash; flags and exit codes.
#include <CppUTest/TestHarness.h>

#include <cstdlib>
#include <string>

#include "support/run_command.hpp"

namespace {

support::CommandResult dump(std::vector<std::string> args, const std::string& input) {
    args.insert(args.begin(), support::bin_path("rflex-dump"));
    return support::run_command(args, 10000, input);
}

std::string raw(std::initializer_list<int> bytes) {
    std::string s;
    for (int b : bytes) s += char(b);
    return s;
}

}  // namespace

TEST_GROUP(RflexDump){};

TEST(RflexDump, HelpPrintsUsageAndExitsZero) {
    const auto r = dump({"--help"}, "");
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_CONTAINS("usage: rflex-dump", r.out.c_str());
    STRCMP_CONTAINS("--hex", r.out.c_str());
}

TEST(RflexDump, AnUnknownFlagExitsTwoNamingIt) {
    const auto r = dump({"--hexx"}, "");
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("'--hexx'", r.err.c_str());
}

TEST(RflexDump, DecodesTheVelocityExampleInSiUnits) {
    const auto r = dump({"--hex"}, "1B 02 02 00 07 0E 00 00 00 28 3C 00 01 19 A4 00 00 75 30 01 E7 1B 03\n");
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_EQUAL(
        "{\"port\": 2, \"id\": 0, \"opcode\": 7, \"name\": \"MOT_AXIS_SET_DIR\", \"length\": 14, \"axis\": 0, "
        "\"velocity_counts\": 10300, \"accel_counts\": 72100, \"torque\": 30000, \"direction\": 1, "
        "\"velocity_mps\": 0.1, \"accel_mps2\": 0.7, \"checksum_ok\": true}\n",
        r.out.c_str());
}

TEST(RflexDump, DecodesRawBytesOnStdin) {
    // Sonar on, section 6 (c).
    const auto r = dump({}, raw({0x1B, 0x02, 0x04, 0x04, 0x00, 0x0D, 0x00, 0x00, 0x75, 0x30, 0, 0, 0, 0, 0, 0, 0, 0,
                                 0x02, 0x4A, 0x1B, 0x03}));
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_EQUAL(
        "{\"port\": 4, \"id\": 4, \"opcode\": 0, \"name\": \"SONAR_RUN\", \"length\": 13, \"echo_delay_us\": 30000, "
        "\"ping_delay_us\": 0, \"set_delay_us\": 0, \"mode\": 2, \"on\": true, \"checksum_ok\": true}\n",
        r.out.c_str());
}

TEST(RflexDump, AcceptsHexWithPrefixesAndCommas) {
    const auto r = dump({"--hex"}, "0x1B,0x02,0x02,0x00,0x0B,0x00,0x09,0x1B,0x03  # brake on\n");
    STRCMP_CONTAINS("\"name\": \"MOT_BRAKE_SET\"", r.out.c_str());
    STRCMP_CONTAINS("\"checksum_ok\": true", r.out.c_str());
}

TEST(RflexDump, DecodesReportsWithTheB21rModel) {
    const auto r = dump({"--hex"},
                        "1B 02 04 00 02 0E 00 00 00 00 00 00 00 00 11 05 C4 60 02 E2 58 1B 03\n"
                        "1B 02 01 00 01 09 00 00 00 00 00 00 08 E8 01 E8 1B 03\n"
                        "1B 02 05 00 01 07 00 00 00 00 42 00 05 44 1B 03\n");
    STRCMP_CONTAINS("{\"id\": 17, \"index\": 5, \"range_m\": 1, \"valid\": true}", r.out.c_str());
    STRCMP_CONTAINS("\"battery_v\": 24, \"brake_engaged\": true", r.out.c_str());
    STRCMP_CONTAINS("\"bump_panel\": 2, \"zones\": 5", r.out.c_str());
}

TEST(RflexDump, ReportsABadChecksum) {
    const auto r = dump({"--hex"}, "1B 02 02 00 0B 00 0A 1B 03");
    STRCMP_CONTAINS("\"checksum_ok\": false", r.out.c_str());
}

TEST(RflexDump, ReportsATruncatedFrameAsGarbage) {
    const auto r = dump({"--hex"}, "1B 02 02 00 22 08 00 01");
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_EQUAL("{\"garbage\": 8}\n", r.out.c_str());
}

TEST(RflexDump, ReportsGarbageBetweenFrames) {
    const auto r = dump({"--hex"}, "1B 02 02 00 0A 00 08 1B 03 FF FE 1B 02 02 00 0B 00 09 1B 03");
    const std::string out = r.out;
    const size_t garbage = out.find("{\"garbage\": 2}");
    CHECK(garbage != std::string::npos);
    CHECK(out.find("MOT_SET_DEFAULTS") < garbage);
    CHECK(out.find("MOT_BRAKE_SET") > garbage);
}

TEST(RflexDump, SurvivesRandomBytes) {
    std::srand(4242);
    std::string noise;
    for (int i = 0; i < 50000; ++i) noise += char(std::rand() & 0xFF);
    const auto r = dump({}, noise);
    CHECK_TRUE(r.exited);
    LONGS_EQUAL(0, r.exit_code);
    STRCMP_CONTAINS("{\"garbage\": ", r.out.c_str());
}

TEST(RflexDump, BadHexExitsTwoNamingTheLine) {
    const auto r = dump({"--hex"}, "1B 02\n02 zz\n");
    LONGS_EQUAL(2, r.exit_code);
    STRCMP_CONTAINS("stdin:2:", r.err.c_str());
    STRCMP_CONTAINS("'zz'", r.err.c_str());
}
