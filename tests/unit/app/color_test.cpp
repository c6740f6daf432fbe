// RGB to YUV (eq. 2.1) on pure colours, eqs. 2.2-2.4's brightness property,
// and the normalised variant (eq. 2.5) as printed.
#include <CppUTest/TestHarness.h>

#include "vision/color.hpp"

using namespace app::vision;

TEST_GROUP(Color){};

TEST(Color, MapsWhiteAndBlackToFullAndZeroLumaWithoutChroma) {
    const Yuv white = rgb_to_yuv(Rgb{255, 255, 255});
    LONGS_EQUAL(255, white.y);
    LONGS_EQUAL(0, white.u);
    LONGS_EQUAL(0, white.v);
    const Yuv black = rgb_to_yuv(Rgb{0, 0, 0});
    LONGS_EQUAL(0, black.y);
    LONGS_EQUAL(0, black.u);
    LONGS_EQUAL(0, black.v);
}

TEST(Color, MapsPureRedGreenAndBlueByTheMatrixColumns) {
    // 255 * column of eq. 2.1: red (76.2, -37.5, 156.8), green (149.7, -73.7,
    // -131.3), blue (29.1, 111.2, -25.5).
    const Yuv r = rgb_to_yuv(Rgb{255, 0, 0});
    LONGS_EQUAL(76, r.y);
    LONGS_EQUAL(-37, r.u);
    LONGS_EQUAL(157, r.v);
    const Yuv g = rgb_to_yuv(Rgb{0, 255, 0});
    LONGS_EQUAL(150, g.y);
    LONGS_EQUAL(-74, g.u);
    LONGS_EQUAL(-131, g.v);
    const Yuv b = rgb_to_yuv(Rgb{0, 0, 255});
    LONGS_EQUAL(29, b.y);
    LONGS_EQUAL(111, b.u);
    LONGS_EQUAL(-26, b.v);
}

TEST(Color, AddingAConstantMovesOnlyLuma) {
    // Eqs. 2.2-2.4.
    const Yuv a = rgb_to_yuv(Rgb{120, 40, 30});
    const Yuv b = rgb_to_yuv(Rgb{170, 90, 80});
    LONGS_EQUAL(a.y + 50, b.y);
    LONGS_EQUAL(a.u, b.u);
    LONGS_EQUAL(a.v, b.v);
}

TEST(Color, NormalisedLumaIsTheMeanOfTheChannels) {
    LONGS_EQUAL(100, rgb_to_normalized_yuv(Rgb{90, 100, 110}).y);
    LONGS_EQUAL(255, rgb_to_normalized_yuv(Rgb{255, 255, 255}).y);
}

TEST(Color, NormalisedChromaFollowsThePrintedMatrix) {
    // U' = -(R + B) / (2 sqrt 3); V' = (R + G) / sqrt 3 - B / (2 sqrt 3).
    const Yuv n = rgb_to_normalized_yuv(Rgb{100, 50, 20});
    LONGS_EQUAL(-35, n.u);  // -120 * 0.288675 = -34.64
    LONGS_EQUAL(81, n.v);   // 150 * 0.577350 - 20 * 0.288675 = 80.83
}

TEST(Color, ConvertsWholeImages) {
    Rgb in[2] = {{255, 0, 0}, {0, 0, 255}};
    Yuv out[2] = {};
    rgb_to_yuv(ConstRgbView{in, 2, 1, 2}, ImageView<Yuv>{out, 2, 1, 2});
    LONGS_EQUAL(76, out[0].y);
    LONGS_EQUAL(111, out[1].u);
}
