// Erosion and dilation (eqs. 2.6-2.7, section 4.3) on hand-made masks, and
// the 3x3 fast path against the general structuring-element code.
#include <CppUTest/TestHarness.h>

#include <cstdlib>

#include "vision/morphology.hpp"

using namespace app::vision;

namespace {

constexpr int kW = 21;  // not a multiple of 8: the word loop and its tail both run
constexpr int kH = 7;

struct Mask {
    uint8_t p[kW * kH] = {};
    GrayView view() { return GrayView{p, kW, kH, kW}; }
    ConstGrayView cview() const { return ConstGrayView{p, kW, kH, kW}; }
    int count() const {
        int n = 0;
        for (uint8_t v : p) {
            n += v;
        }
        return n;
    }
};

}  // namespace

TEST_GROUP(Morphology){};

TEST(Morphology, DilatesASinglePixelIntoAThreeByThreeSquare) {
    Mask in;
    Mask out;
    in.p[3 * kW + 10] = 1;
    dilate3x3(in.cview(), out.view());
    LONGS_EQUAL(9, out.count());
    for (int r = 2; r <= 4; ++r) {
        for (int c = 9; c <= 11; ++c) {
            LONGS_EQUAL(1, out.p[r * kW + c]);
        }
    }
}

TEST(Morphology, DilatesACornerPixelWithoutWrappingToTheNextRow) {
    Mask in;
    Mask out;
    in.p[0 * kW + kW - 1] = 1;  // top-right corner
    dilate3x3(in.cview(), out.view());
    LONGS_EQUAL(4, out.count());
    LONGS_EQUAL(0, out.p[1 * kW + 0]);  // the next row's first pixel stays clear
}

TEST(Morphology, ErodesASolidSquareToItsCentre) {
    Mask in;
    Mask out;
    for (int r = 2; r <= 4; ++r) {
        for (int c = 9; c <= 11; ++c) {
            in.p[r * kW + c] = 1;
        }
    }
    erode3x3(in.cview(), out.view());
    LONGS_EQUAL(1, out.count());
    LONGS_EQUAL(1, out.p[3 * kW + 10]);
}

TEST(Morphology, ErosionTreatsOutsideAsObjectSoAFullImageSurvives) {
    Mask in;
    Mask out;
    for (uint8_t& v : in.p) {
        v = 1;
    }
    erode3x3(in.cview(), out.view());
    LONGS_EQUAL(kW * kH, out.count());
}

TEST(Morphology, FastPathEqualsTheGeneralStructuringElementOnRandomMasks) {
    std::srand(7);
    const StructuringElement box = StructuringElement::box(3, 3);
    for (int trial = 0; trial < 20; ++trial) {
        Mask in;
        for (uint8_t& v : in.p) {
            v = static_cast<uint8_t>(std::rand() % 5 == 0 ? 1 : 0);
        }
        Mask fast;
        Mask general;
        dilate3x3(in.cview(), fast.view());
        dilate(in.cview(), general.view(), box);
        MEMCMP_EQUAL(general.p, fast.p, sizeof fast.p);
        erode3x3(in.cview(), fast.view());
        erode(in.cview(), general.view(), box);
        MEMCMP_EQUAL(general.p, fast.p, sizeof fast.p);
    }
}

TEST(Morphology, CrossElementDilatesIntoAPlus) {
    Mask in;
    Mask out;
    in.p[3 * kW + 10] = 1;
    dilate(in.cview(), out.view(), StructuringElement::cross3x3());
    LONGS_EQUAL(5, out.count());
    LONGS_EQUAL(0, out.p[2 * kW + 9]);
    LONGS_EQUAL(1, out.p[2 * kW + 10]);
}

TEST(Morphology, GreyDilationTakesTheMaximumUnderTheElement) {
    Mask in;
    Mask out;
    in.p[3 * kW + 10] = 200;
    in.p[3 * kW + 12] = 90;
    dilate(in.cview(), out.view(), StructuringElement::box(3, 1));
    LONGS_EQUAL(200, out.p[3 * kW + 11]);
    LONGS_EQUAL(90, out.p[3 * kW + 13]);
    LONGS_EQUAL(0, out.p[2 * kW + 10]);  // a 3x1 element does not reach the row above
}
