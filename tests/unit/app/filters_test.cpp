// Mean and median filters (section 2.1.2), hand-computed, with the border.
#include <CppUTest/TestHarness.h>

#include "vision/filters.hpp"

using namespace app::vision;

TEST_GROUP(Filters){};

TEST(Filters, MeanOfASinglePeakIsANinthOfItRounded) {
    uint8_t in[25] = {};
    uint8_t out[25] = {};
    in[12] = 90;
    mean3x3(ConstGrayView{in, 5, 5, 5}, GrayView{out, 5, 5, 5});
    LONGS_EQUAL(10, out[12]);
    LONGS_EQUAL(10, out[6]);
    LONGS_EQUAL(0, out[0]);
}

TEST(Filters, MeanRoundsToTheNearestLevel) {
    uint8_t in[9] = {1, 1, 1, 1, 1, 0, 0, 0, 0};  // centre window: sum 5 -> 0.56 -> 1
    uint8_t out[9] = {};
    mean3x3(ConstGrayView{in, 3, 3, 3}, GrayView{out, 3, 3, 3});
    LONGS_EQUAL(1, out[4]);
}

TEST(Filters, MeanReplicatesTheBorder) {
    // A corner pixel sees itself four times, its two neighbours twice, the
    // diagonal once: (4*90 + 2*0 + 2*0 + 0) / 9 = 40.
    uint8_t in[9] = {90, 0, 0, 0, 0, 0, 0, 0, 0};
    uint8_t out[9] = {};
    mean3x3(ConstGrayView{in, 3, 3, 3}, GrayView{out, 3, 3, 3});
    LONGS_EQUAL(40, out[0]);
}

TEST(Filters, MedianRemovesSaltAndPepper) {
    uint8_t in[25];
    for (uint8_t& v : in) {
        v = 100;
    }
    in[12] = 255;
    in[7] = 0;
    uint8_t out[25] = {};
    median3x3(ConstGrayView{in, 5, 5, 5}, GrayView{out, 5, 5, 5});
    for (uint8_t v : out) {
        LONGS_EQUAL(100, v);
    }
}

TEST(Filters, MedianPicksTheFifthOfNine) {
    uint8_t in[9] = {9, 1, 8, 2, 7, 3, 6, 4, 5};
    uint8_t out[9] = {};
    median3x3(ConstGrayView{in, 3, 3, 3}, GrayView{out, 3, 3, 3});
    LONGS_EQUAL(5, out[4]);
}

TEST(Filters, RgbFiltersWorkPerChannel) {
    Rgb in[9] = {};
    in[4] = Rgb{90, 180, 9};
    Rgb out[9] = {};
    mean3x3(ConstRgbView{in, 3, 3, 3}, RgbView{out, 3, 3, 3});
    LONGS_EQUAL(10, out[4].r);
    LONGS_EQUAL(20, out[4].g);
    LONGS_EQUAL(1, out[4].b);
    median3x3(ConstRgbView{in, 3, 3, 3}, RgbView{out, 3, 3, 3});
    LONGS_EQUAL(0, out[4].r);
}
