// The self-localization behaviour, stepped at 10 Hz with a turning robot and
// frames whose colour counts the test chooses.
#include <CppUTest/TestHarness.h>

#include "localization/self_localization.hpp"

using app::localization::ColorCounts;
using app::localization::LocalizationState;
using app::localization::Pose2;
using app::localization::SelfLocalization;
using app::localization::SelfLocalizationConfig;

namespace {

constexpr uint64_t kCycle_us = 100000;
const ColorCounts kNothing{0, 0};
const ColorCounts kBothTapes{400, 350};

// A robot that turns at the commanded rate and sends a frame each cycle.
struct Rig {
    SelfLocalization behaviour;
    uint64_t now_us = 1000000;
    double theta_rad = 0.0;
    double omega_radps = 0.0;

    void cycle(const ColorCounts* frame) {
        now_us += kCycle_us;
        omega_radps = behaviour.commanded_omega_radps();
        theta_rad += omega_radps * 0.1;
        behaviour.step(now_us, theta_rad, omega_radps, frame, now_us);
    }
};

}  // namespace

TEST_GROUP(SelfLocalization) {
    Rig rig;
    void setup() override { rig.behaviour.start(rig.now_us, rig.theta_rad); }
};

TEST(SelfLocalization, RevolvesAtItsTurnRateWhileSearching) {
    rig.cycle(&kNothing);
    STRCMP_EQUAL("revolving", app::localization::localization_state_name(rig.behaviour.state()));
    DOUBLES_EQUAL(0.3, rig.behaviour.commanded_omega_radps(), 0.0);
}

TEST(SelfLocalization, StopsAtOnceWhenBothTapesAreInView) {
    rig.cycle(&kNothing);
    rig.cycle(&kBothTapes);
    STRCMP_EQUAL("settling", app::localization::localization_state_name(rig.behaviour.state()));
    DOUBLES_EQUAL(0.0, rig.behaviour.commanded_omega_radps(), 0.0);
}

TEST(SelfLocalization, KeepsTurningWhenOneTapeDominates) {
    const ColorCounts mostly_red{600, 300};  // ratio 2 > RG_th = 1.3 (condition 4.4)
    rig.cycle(&mostly_red);
    STRCMP_EQUAL("revolving", app::localization::localization_state_name(rig.behaviour.state()));
}

TEST(SelfLocalization, AppliesConditionsFourThreeAndFourFourAtTheirThresholds) {
    const SelfLocalizationConfig config;
    CHECK_FALSE(app::localization::both_tapes_in_view(ColorCounts{200, 201}, config));  // R > 200 is strict
    CHECK_TRUE(app::localization::both_tapes_in_view(ColorCounts{201, 201}, config));
    CHECK_TRUE(app::localization::both_tapes_in_view(ColorCounts{260, 200 + 1}, config));   // 1.294 <= 1.3
    CHECK_FALSE(app::localization::both_tapes_in_view(ColorCounts{264, 201}, config));      // 1.313 > 1.3
    CHECK_FALSE(app::localization::both_tapes_in_view(ColorCounts{201, 264}, config));      // below 1 / 1.3
}

TEST(SelfLocalization, TurnsBackToTheBestViewAfterTwoRotationsWithoutTheConditions) {
    const ColorCounts lopsided{500, 120};  // both tapes, but the ratio is 4.2: condition 4.4 fails
    for (int i = 0; i < 500 && rig.behaviour.state() == LocalizationState::revolving; ++i) {
        // The lopsided view shows up once, early in the search.
        rig.cycle(i == 20 ? &lopsided : &kNothing);
    }
    STRCMP_EQUAL("returning", app::localization::localization_state_name(rig.behaviour.state()));
    const double best_theta = 21 * 0.03;  // the odometry heading when that frame came
    for (int i = 0; i < 200 && rig.behaviour.state() == LocalizationState::returning; ++i) {
        rig.cycle(nullptr);
    }
    STRCMP_EQUAL("settling", app::localization::localization_state_name(rig.behaviour.state()));
    DOUBLES_EQUAL(0.0, app::localization::wrap_pi(rig.theta_rad - best_theta), 0.5 * 3.14159265358979 / 180.0);
}

TEST(SelfLocalization, GivesUpAfterTwoFullRotations) {
    for (int i = 0; i < 500 && rig.behaviour.state() == LocalizationState::revolving; ++i) {
        rig.cycle(&kNothing);
    }
    STRCMP_EQUAL("failed", app::localization::localization_state_name(rig.behaviour.state()));
    STRCMP_EQUAL("tapes not found after two rotations", rig.behaviour.reason());
    DOUBLES_EQUAL(4 * 3.14159265358979, rig.behaviour.rotated_rad(), 0.04);  // at most one cycle's turn past it
}

TEST(SelfLocalization, FailsWhenTheCameraSendsNothing) {
    for (int i = 0; i < 40; ++i) {
        rig.cycle(nullptr);
    }
    STRCMP_EQUAL("no camera frames while revolving", rig.behaviour.reason());
}

TEST(SelfLocalization, AsksForAFixOnlyFromAFrameAfterTheImageHasSettled) {
    rig.cycle(&kBothTapes);
    const uint64_t stopped_at = rig.now_us;
    CHECK_FALSE(rig.behaviour.wants_fix_from(stopped_at));
    for (int i = 0; i < 6; ++i) {
        rig.cycle(nullptr);  // 0.5 s of rest
    }
    STRCMP_EQUAL("fixing", app::localization::localization_state_name(rig.behaviour.state()));
    CHECK_FALSE(rig.behaviour.wants_fix_from(stopped_at));  // captured while settling
    CHECK_TRUE(rig.behaviour.wants_fix_from(rig.now_us));
}

TEST(SelfLocalization, KeepsThePoseAndTheOdometryHeadingOfTheFix) {
    rig.cycle(&kNothing);
    rig.cycle(&kBothTapes);
    for (int i = 0; i < 6; ++i) {
        rig.cycle(nullptr);
    }
    rig.behaviour.fix(true, Pose2{1.0, 0.8, -2.3}, "-", rig.theta_rad);
    STRCMP_EQUAL("done", app::localization::localization_state_name(rig.behaviour.state()));
    DOUBLES_EQUAL(1.0, rig.behaviour.tape_pose().x_m, 0.0);
    DOUBLES_EQUAL(rig.theta_rad, rig.behaviour.theta_offset_rad(), 0.0);
    DOUBLES_EQUAL(0.06, rig.behaviour.theta_offset_rad(), 1e-12);  // two cycles at 0.3 rad/s
}

TEST(SelfLocalization, TriesTheFixOnTheNextFramesBeforeGivingUp) {
    rig.cycle(&kBothTapes);
    for (int i = 0; i < 6; ++i) {
        rig.cycle(nullptr);
    }
    rig.behaviour.fix(false, Pose2{0, 0, 0}, "lines not orthogonal", rig.theta_rad);
    rig.behaviour.fix(false, Pose2{0, 0, 0}, "lines not orthogonal", rig.theta_rad);
    STRCMP_EQUAL("fixing", app::localization::localization_state_name(rig.behaviour.state()));
    rig.behaviour.fix(true, Pose2{1.0, 0.5, 0.3}, "-", rig.theta_rad);  // the third frame succeeds
    STRCMP_EQUAL("done", app::localization::localization_state_name(rig.behaviour.state()));
    LONGS_EQUAL(3, rig.behaviour.fix_attempts());
}

TEST(SelfLocalization, ReportsThePipelinesReasonWhenEveryFixAttemptFails) {
    rig.cycle(&kBothTapes);
    for (int i = 0; i < 6; ++i) {
        rig.cycle(nullptr);
    }
    for (int attempt = 0; attempt < 3; ++attempt) {
        rig.behaviour.fix(false, Pose2{0, 0, 0}, "lines not orthogonal", rig.theta_rad);
    }
    STRCMP_EQUAL("failed", app::localization::localization_state_name(rig.behaviour.state()));
    STRCMP_EQUAL("lines not orthogonal", rig.behaviour.reason());
}

TEST(SelfLocalization, WaitsForTheTurnToStopBeforeSettling) {
    rig.cycle(&kBothTapes);
    // The drive is still coasting: measured omega stays above the threshold.
    for (int i = 0; i < 10; ++i) {
        rig.now_us += kCycle_us;
        rig.behaviour.step(rig.now_us, rig.theta_rad, 0.05, nullptr, 0);
    }
    STRCMP_EQUAL("settling", app::localization::localization_state_name(rig.behaviour.state()));
}

TEST(SelfLocalization, AbortKeepsTheReason) {
    rig.behaviour.abort("bump: panel 2");
    STRCMP_EQUAL("failed", app::localization::localization_state_name(rig.behaviour.state()));
    STRCMP_EQUAL("bump: panel 2", rig.behaviour.reason());
}
