// The smoothed-image threshold (eq. 2.13).
#include <CppUTest/TestHarness.h>

#include "vision/threshold.hpp"

using namespace app::vision;

TEST_GROUP(Threshold){};

TEST(Threshold, MarksPixelsAtOrBelowTheSmoothedValuePlusOffset) {
    const uint8_t original[4] = {50, 60, 61, 200};
    const uint8_t smoothed[4] = {55, 55, 55, 55};
    uint8_t out[4] = {9, 9, 9, 9};
    threshold_smoothed(ConstGrayView{original, 4, 1, 4}, ConstGrayView{smoothed, 4, 1, 4}, 5, GrayView{out, 4, 1, 4});
    const uint8_t want[4] = {1, 1, 0, 0};  // 60 <= 55 + 5 holds, 61 does not
    MEMCMP_EQUAL(want, out, 4);
}

TEST(Threshold, NegativeOffsetKeepsOnlyPixelsDarkerThanTheirSurroundings) {
    // A dark dot (20) on a 100 floor: its 3x3 mean is 91; 20 <= 91 - 30, but
    // the floor (mean 100 or 91) is not <= 70.
    uint8_t original[25];
    for (uint8_t& v : original) {
        v = 100;
    }
    original[12] = 20;
    uint8_t scratch[25];
    uint8_t out[25];
    threshold_against_mean(ConstGrayView{original, 5, 5, 5}, -30, GrayView{scratch, 5, 5, 5}, GrayView{out, 5, 5, 5});
    int marked = 0;
    for (uint8_t v : out) {
        marked += v;
    }
    LONGS_EQUAL(1, marked);
    LONGS_EQUAL(1, out[12]);
}
