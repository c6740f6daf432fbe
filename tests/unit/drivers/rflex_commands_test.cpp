// rFLEX commands, byte for byte against the worked examples of the fact
// sheet, section 6 (the reference drivers' wire bytes), and the 0x1B rule
// of section 2.1.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "rflex/commands.hpp"
#include "unit/drivers/rflex_test_bytes.hpp"

using rflex_test::Bytes;
using rflex_test::hex;
using rflex_test::to_hex;

namespace {

std::string wire(const drv::rflex::CommandFrame& f) { return to_hex(Bytes(f.bytes, f.bytes + f.length)); }
std::string expected(const char* text) { return to_hex(hex(text)); }

bool escape_free_between_markers(const drv::rflex::CommandFrame& f) {
    for (size_t i = 2; i + 2 < f.length; ++i) {
        if (f.bytes[i] == 0x1B) return false;
    }
    return true;
}

const drv::rflex::B21rModel kModel{};

}  // namespace

TEST_GROUP(RflexCommands){};

TEST(RflexCommands, TranslationAtATenthOfAMetrePerSecondMatchesTheRosFrame) {
    const auto f = drv::rflex::encode_translation_velocity(kModel, 0.1, 0.7);
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 00 00 00 28 3C 00 01 19 A4 00 00 75 30 01 E7 1B 03").c_str(), wire(f).c_str());
    LONGS_EQUAL(0, f.nudges);
}

TEST(RflexCommands, TranslationWithPlayersAccelerationMatchesThePlayerFrame) {
    const auto f = drv::rflex::encode_translation_velocity(kModel, 0.1, 0.5);
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 00 00 00 28 3C 00 00 C9 2C 00 00 75 30 01 BE 1B 03").c_str(), wire(f).c_str());
}

TEST(RflexCommands, ReverseTranslationSendsTheMagnitudeWithDirectionZero) {
    const auto f = drv::rflex::encode_translation_velocity(kModel, -0.1, 0.5);
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 00 00 00 28 3C 00 00 C9 2C 00 00 75 30 00 BF 1B 03").c_str(), wire(f).c_str());
}

TEST(RflexCommands, ReverseTranslationWithRosAccelerationHasChecksumE6) {
    const auto f = drv::rflex::encode_translation_velocity(kModel, -0.1, 0.7);
    LONGS_EQUAL(0xE6, f.bytes[20]);
    LONGS_EQUAL(0x00, f.bytes[19]);
}

TEST(RflexCommands, ZeroRotationGoesOutWithDirectionOneAndTheStandardAccelerationAndTorque) {
    const auto f = drv::rflex::encode_rotation_velocity(kModel, 0.0);
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 01 00 00 00 00 00 01 86 A0 00 00 88 B8 01 1C 1B 03").c_str(), wire(f).c_str());
}

TEST(RflexCommands, AVelocityThatRoundsToZeroGoesOutWithDirectionOne) {
    const auto f = drv::rflex::encode_rotation_velocity(kModel, -1e-9);
    LONGS_EQUAL(1, f.bytes[19]);
}

TEST(RflexCommands, ANanVelocityGoesOutAsZero) {
    const auto f = drv::rflex::encode_rotation_velocity(kModel, std::nan(""));
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 01 00 00 00 00 00 01 86 A0 00 00 88 B8 01 1C 1B 03").c_str(), wire(f).c_str());
}

TEST(RflexCommands, PlayersStartUpSetDirForTranslationMatches) {
    const auto f = drv::rflex::encode_set_dir(0, 0, 51500, 0, 0);
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 00 00 00 00 00 00 00 C9 2C 00 00 00 00 00 EE 1B 03").c_str(), wire(f).c_str());
}

TEST(RflexCommands, PlayersStartUpSetDirForRotationMatches) {
    const auto f = drv::rflex::encode_set_dir(1, 0, drv::rflex::to_counts(0.017, 35000.0), 0, 0);
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 01 00 00 00 00 00 00 02 53 00 00 00 00 00 5B 1B 03").c_str(), wire(f).c_str());
}

TEST(RflexCommands, BrakeOnAndOffMatch) {
    STRCMP_EQUAL(expected("1B 02 02 00 0B 00 09 1B 03").c_str(), wire(drv::rflex::encode_brake_set()).c_str());
    STRCMP_EQUAL(expected("1B 02 02 00 0C 00 0E 1B 03").c_str(), wire(drv::rflex::encode_brake_release()).c_str());
}

TEST(RflexCommands, MotionDefaultsMatch) {
    STRCMP_EQUAL(expected("1B 02 02 00 0A 00 08 1B 03").c_str(), wire(drv::rflex::encode_motion_defaults()).c_str());
}

TEST(RflexCommands, SystemStatusRequestMatches) {
    STRCMP_EQUAL(expected("1B 02 01 00 01 00 00 1B 03").c_str(), wire(drv::rflex::encode_system_status_request()).c_str());
}

TEST(RflexCommands, OdometryStreamOnAndOffMatch) {
    STRCMP_EQUAL(expected("1B 02 02 00 22 08 00 01 86 A0 00 00 00 03 0C 1B 03").c_str(),
                 wire(drv::rflex::encode_odometry_stream(100000, 3)).c_str());
    STRCMP_EQUAL(expected("1B 02 02 00 22 08 00 00 00 00 00 00 00 00 28 1B 03").c_str(),
                 wire(drv::rflex::encode_odometry_stream(0, 0)).c_str());
}

TEST(RflexCommands, DioStreamOnMatches) {
    STRCMP_EQUAL(expected("1B 02 05 00 00 04 00 01 86 A0 26 1B 03").c_str(), wire(drv::rflex::encode_dio_stream(100000)).c_str());
}

TEST(RflexCommands, SonarOnUsesIdFourAndMatches) {
    const auto f = drv::rflex::encode_sonar_on(30000, 0, 0);
    STRCMP_EQUAL(expected("1B 02 04 04 00 0D 00 00 75 30 00 00 00 00 00 00 00 00 02 4A 1B 03").c_str(), wire(f).c_str());
    LONGS_EQUAL(22, f.length);
}

TEST(RflexCommands, SonarOffIsAllZeroDataWithChecksum0D) {
    STRCMP_EQUAL(expected("1B 02 04 04 00 0D 00 00 00 00 00 00 00 00 00 00 00 00 00 0D 1B 03").c_str(),
                 wire(drv::rflex::encode_sonar_off()).c_str());
}

TEST(RflexCommands, IrOnMatches) {
    STRCMP_EQUAL(
        expected("1B 02 06 00 00 15 00 00 00 00 00 00 00 46 00 00 00 0A 00 00 00 14 00 00 00 96 02 DF 1B 03").c_str(),
        wire(drv::rflex::encode_ir_on()).c_str());
}

TEST(RflexCommands, IrOffIsAllZeroData) {
    // 06^00^00^15 = 13
    STRCMP_EQUAL(expected("1B 02 06 00 00 15 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 13 1B 03").c_str(),
                 wire(drv::rflex::encode_ir_off()).c_str());
}

TEST(RflexCommands, NearestEscapeFreeMovesALow0x1BByOneCountTowardsZero) {
    LONGS_EQUAL(0x281A, drv::rflex::nearest_escape_free(0x281B));
    LONGS_EQUAL(0x281C, drv::rflex::nearest_escape_free(0x281C));
}

TEST(RflexCommands, NearestEscapeFreeMovesA0x1BInBits8To15AsPlayerDoes) {
    LONGS_EQUAL(0x1AFF, drv::rflex::nearest_escape_free(0x1B05));  // 6 below, 251 above
    LONGS_EQUAL(0x1C00, drv::rflex::nearest_escape_free(0x1BF0));  // 16 above
    LONGS_EQUAL(0x1AFFFF, drv::rflex::nearest_escape_free(0x1B1B1B));
}

TEST(RflexCommands, AVelocityWithA0x1BByteIsNudgedAndCounted) {
    // 10267 counts = 0x281B; sent as 0x281A.
    const auto f = drv::rflex::encode_set_dir(0, 0x281B, 72100, 30000, 1);
    LONGS_EQUAL(1, f.nudges);
    CHECK_TRUE(escape_free_between_markers(f));
    LONGS_EQUAL(0x1A, f.bytes[10]);
}

TEST(RflexCommands, AnAccelerationWithA0x1BByteIsNudged) {
    const auto f = drv::rflex::encode_set_dir(0, 10300, 0x00011B00, 30000, 1);
    LONGS_EQUAL(1, f.nudges);
    CHECK_TRUE(escape_free_between_markers(f));
}

TEST(RflexCommands, AChecksumThatWouldBe0x1BIsAvoidedByMovingTheAccelerationOneCount) {
    // Example (a) frame 1 has checksum E7 with accel ..19 A4; accel ..19 58
    // (A4^E7^1B = 58) would give checksum 1B. Accel - 1 = ..19 57 gives
    // 1B^58^57 = 14.
    const auto f = drv::rflex::encode_set_dir(0, 10300, 0x00011958, 30000, 1);
    STRCMP_EQUAL(expected("1B 02 02 00 07 0E 00 00 00 28 3C 00 01 19 57 00 00 75 30 01 14 1B 03").c_str(), wire(f).c_str());
    LONGS_EQUAL(1, f.nudges);
}

TEST(RflexCommands, NoVelocityAndAccelerationEverPutsA0x1BOnTheWire) {
    // A sweep over speeds with both accelerations: whatever the value, the
    // bytes between the markers are free of 0x1B.
    for (uint32_t speed = 0; speed < 70000; speed += 7) {
        const auto t = drv::rflex::encode_set_dir(0, speed, 51500 + (speed & 0xFF), 30000, 1);
        const auto r = drv::rflex::encode_set_dir(1, speed, 100000, 35000, 0);
        if (!escape_free_between_markers(t) || !escape_free_between_markers(r)) {
            FAIL(("0x1B on the wire at speed " + std::to_string(speed)).c_str());
        }
    }
}
