// The B21r model (fact sheet section 4): sonar ids, ring poses, the turning
// enclosure over the fixed base, conversions.
#include <CppUTest/TestHarness.h>

#include <climits>
#include <cmath>
#include <cstring>

#include "rflex/b21r_model.hpp"

namespace {
const drv::rflex::B21rModel kModel{};
constexpr double kDeg = drv::rflex::kDegToRad;
// Bearing counts of a quarter turn: 35000 x pi/2.
const int32_t kQuarterTurn_counts = int32_t(std::lround(35000.0 * drv::rflex::kPi / 2));
}  // namespace

TEST_GROUP(RflexModel){};

TEST(RflexModel, HasFortyEightSonarsTwentyFourOnTheBody) {
    LONGS_EQUAL(48, drv::rflex::sonar_count(kModel));
    LONGS_EQUAL(24, drv::rflex::body_sonar_count(kModel));
}

TEST(RflexModel, MapsSonarIdsToIndices) {
    LONGS_EQUAL(0, drv::rflex::sonar_index_from_id(kModel, 0));
    LONGS_EQUAL(3, drv::rflex::sonar_index_from_id(kModel, 3));
    LONGS_EQUAL(4, drv::rflex::sonar_index_from_id(kModel, 16));
    LONGS_EQUAL(23, drv::rflex::sonar_index_from_id(kModel, 83));
    LONGS_EQUAL(24, drv::rflex::sonar_index_from_id(kModel, 96));
    LONGS_EQUAL(27, drv::rflex::sonar_index_from_id(kModel, 112));
    LONGS_EQUAL(47, drv::rflex::sonar_index_from_id(kModel, 210));
}

TEST(RflexModel, RefusesIdsOfSlotsAndBanksThatDoNotExist) {
    LONGS_EQUAL(-1, drv::rflex::sonar_index_from_id(kModel, 4));    // bank 0 has 4 slots
    LONGS_EQUAL(-1, drv::rflex::sonar_index_from_id(kModel, 99));   // bank 6 has 3
    LONGS_EQUAL(-1, drv::rflex::sonar_index_from_id(kModel, 224));  // bank 14
}

TEST(RflexModel, IdFromIndexIsTheInverse) {
    for (size_t i = 0; i < 48; ++i) {
        LONGS_EQUAL(i, drv::rflex::sonar_index_from_id(kModel, drv::rflex::sonar_id_from_index(kModel, i)));
    }
    LONGS_EQUAL(0xFF, drv::rflex::sonar_id_from_index(kModel, 48));
}

TEST(RflexModel, BodySonarZeroIsAt172AndAHalfDegreesOnTheQuarterMetreRing) {
    const auto p = drv::rflex::sonar_pose_in_heading_frame(kModel, 0, 0);
    DOUBLES_EQUAL(172.5 * kDeg, p.yaw_rad, 1e-9);
    DOUBLES_EQUAL(0.25 * std::cos(172.5 * kDeg), p.x_m, 1e-9);
    DOUBLES_EQUAL(0.25 * std::sin(172.5 * kDeg), p.y_m, 1e-9);
}

TEST(RflexModel, ForwardLiesBetweenBodySonarsElevenAndTwelve) {
    DOUBLES_EQUAL(7.5 * kDeg, drv::rflex::sonar_pose_in_heading_frame(kModel, 11, 0).yaw_rad, 1e-9);
    DOUBLES_EQUAL(-7.5 * kDeg, drv::rflex::sonar_pose_in_heading_frame(kModel, 12, 0).yaw_rad, 1e-9);
}

TEST(RflexModel, BodySonarsDoNotMoveWithTheBearing) {
    const auto p = drv::rflex::sonar_pose_in_heading_frame(kModel, 5, kQuarterTurn_counts);
    DOUBLES_EQUAL(97.5 * kDeg, p.yaw_rad, 1e-9);
}

TEST(RflexModel, BaseSonarZeroIsAt240DegreesAtHome) {
    const auto p = drv::rflex::sonar_pose_in_heading_frame(kModel, 24, 0);
    DOUBLES_EQUAL(-120.0 * kDeg, p.yaw_rad, 1e-9);
    DOUBLES_EQUAL(0.26 * std::cos(-120.0 * kDeg), p.x_m, 1e-9);
}

TEST(RflexModel, BaseSonarsTurnBackwardsWhenTheEnclosureTurns) {
    // Enclosure turned +90 deg from home: the base appears rotated by -90 deg.
    const auto p = drv::rflex::sonar_pose_in_heading_frame(kModel, 24, kQuarterTurn_counts);
    DOUBLES_EQUAL(150.0 * kDeg, p.yaw_rad, 1e-4);
}

TEST(RflexModel, TwistIsMeasuredFromTheHomeBearing) {
    drv::rflex::B21rModel m;
    m.home_bearing_counts = -32500;
    DOUBLES_EQUAL(0.0, drv::rflex::enclosure_twist_rad(m, -32500), 1e-12);
    DOUBLES_EQUAL(1.0, drv::rflex::enclosure_twist_rad(m, -32500 + 35000), 1e-12);
}

TEST(RflexModel, TwistSurvivesThe32BitWrapOfTheBearingCounter) {
    drv::rflex::B21rModel m;
    m.home_bearing_counts = 2147483000;
    // 2147483000 + 1944 wraps to -2147482352.
    DOUBLES_EQUAL(1944.0 / 35000.0, drv::rflex::enclosure_twist_rad(m, -2147482352), 1e-12);
}

TEST(RflexModel, BumpPanelsOfTheBodyAreFixedAndOfTheBaseTurn) {
    DOUBLES_EQUAL(150.0 * kDeg, drv::rflex::bump_panel_angle_in_heading_frame(kModel, 0, kQuarterTurn_counts), 1e-9);
    DOUBLES_EQUAL(-150.0 * kDeg, drv::rflex::bump_panel_angle_in_heading_frame(kModel, 5, 0), 1e-9);
    DOUBLES_EQUAL(157.5 * kDeg, drv::rflex::bump_panel_angle_in_heading_frame(kModel, 6, 0), 1e-9);
    DOUBLES_EQUAL(67.5 * kDeg, drv::rflex::bump_panel_angle_in_heading_frame(kModel, 6, kQuarterTurn_counts), 1e-4);
}

TEST(RflexModel, SonarRangesOutsideTheBandOrWithoutEchoAreInvalid) {
    CHECK_TRUE(drv::rflex::sonar_range_valid(kModel, 1476));    // 1 m
    CHECK_TRUE(drv::rflex::sonar_range_valid(kModel, 5904));    // 4.0 m exactly
    CHECK_FALSE(drv::rflex::sonar_range_valid(kModel, 200));    // 0.14 m
    CHECK_FALSE(drv::rflex::sonar_range_valid(kModel, 6000));   // 4.07 m
    CHECK_FALSE(drv::rflex::sonar_range_valid(kModel, 32766));  // no echo
}

TEST(RflexModel, ConvertsBatteryAndIrReadings) {
    DOUBLES_EQUAL(25.2, drv::rflex::battery_volts(kModel, 2400), 1e-9);
    DOUBLES_EQUAL(0.0, drv::rflex::ir_range_m(kModel, 0), 1e-12);
    DOUBLES_EQUAL(0.0, drv::rflex::ir_range_m(kModel, 250), 1e-12);  // 0.064 m: below 0.10
    DOUBLES_EQUAL(4000.0 / (150.0 * 150.0), drv::rflex::ir_range_m(kModel, 150), 1e-12);
}

namespace {
bool same_bits(const drv::rflex::SensorPose& a, const drv::rflex::SensorPose& b) {
    return std::memcmp(&a.x_m, &b.x_m, sizeof a.x_m) == 0 && std::memcmp(&a.y_m, &b.y_m, sizeof a.y_m) == 0 &&
           std::memcmp(&a.yaw_rad, &b.yaw_rad, sizeof a.yaw_rad) == 0;
}
}  // namespace

TEST(RflexModel, TheSonarPoseCacheGivesTheFunctionsBitsForEverySonarAsTheBearingComesAndGoes) {
    drv::rflex::SonarPoseCache cache;
    const int32_t bearings[] = {0, kQuarterTurn_counts, kQuarterTurn_counts, -7, 0, INT32_MAX, INT32_MIN, -7};
    for (const int32_t bearing : bearings) {
        for (size_t i = 0; i < drv::rflex::sonar_count(kModel); ++i) {
            CHECK(same_bits(drv::rflex::sonar_pose_in_heading_frame(kModel, i, bearing), cache.pose(kModel, i, bearing)));
        }
    }
}

TEST(RflexModel, TheSonarPoseCacheForgetsItsPosesOnReset) {
    drv::rflex::SonarPoseCache cache;
    drv::rflex::B21rModel turned = kModel;
    turned.body_ring_start_rad += 0.5;
    (void)cache.pose(kModel, 3, 0);
    cache.reset();
    CHECK(same_bits(drv::rflex::sonar_pose_in_heading_frame(turned, 3, 0), cache.pose(turned, 3, 0)));
}

TEST(RflexModel, NormalizesAnAngleWithTheBitsOfTheWrapThatCallsFmodOnEveryAngle) {
    // normalize_angle_rad() calls fmod only a turn or more away: the
    // reference calls it on every angle.
    auto reference = [](double angle_rad) {
        double a = std::fmod(angle_rad, 2.0 * drv::rflex::kPi);
        if (a <= -drv::rflex::kPi) {
            a += 2.0 * drv::rflex::kPi;
        } else if (a > drv::rflex::kPi) {
            a -= 2.0 * drv::rflex::kPi;
        }
        return a;
    };
    auto bits = [](double x) {
        uint64_t b = 0;
        std::memcpy(&b, &x, sizeof b);
        return b;
    };
    const double turn = 2.0 * drv::rflex::kPi;
    const double edges[] = {0.0, drv::rflex::kPi, turn, 2.0 * turn, 1e6};
    for (const double edge : edges) {
        for (const double sign : {1.0, -1.0}) {
            double x = sign * edge;
            for (int k = 0; k < 3; ++k) x = std::nextafter(x, -INFINITY);
            for (int k = 0; k < 7; ++k, x = std::nextafter(x, INFINITY)) {
                CHECK_EQUAL(bits(reference(x)), bits(drv::rflex::normalize_angle_rad(x)));
            }
        }
    }
    CHECK_EQUAL(bits(reference(-0.0)), bits(drv::rflex::normalize_angle_rad(-0.0)));
    for (int i = -20000; i <= 20000; ++i) {
        const double x = i * 0.00731;  // -146 to 146 rad
        CHECK_EQUAL(bits(reference(x)), bits(drv::rflex::normalize_angle_rad(x)));
    }
}
