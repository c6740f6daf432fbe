// The Sobel gradient (eqs. 2.10-2.12) on step edges.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "vision/sobel.hpp"

using namespace app::vision;

namespace {
uint8_t g_in[25];
int16_t g_gx[25];
int16_t g_gy[25];
uint16_t g_mag[25];
float g_dir[25];
void run_sobel() {
    sobel3x3(ConstGrayView{g_in, 5, 5, 5}, ImageView<int16_t>{g_gx, 5, 5, 5}, ImageView<int16_t>{g_gy, 5, 5, 5});
    gradient_magnitude(ImageView<const int16_t>{g_gx, 5, 5, 5}, ImageView<const int16_t>{g_gy, 5, 5, 5},
                       ImageView<uint16_t>{g_mag, 5, 5, 5});
    gradient_direction(ImageView<const int16_t>{g_gx, 5, 5, 5}, ImageView<const int16_t>{g_gy, 5, 5, 5},
                       ImageView<float>{g_dir, 5, 5, 5});
}
}  // namespace

TEST_GROUP(Sobel){};

TEST(Sobel, AVerticalStepGivesFourTimesTheStepInGx) {
    // Columns 0-1 dark (10), 2-4 bright (110): at column 2 the right column
    // minus the left is 100 in each row, weighted 1 2 1 -> 400.
    for (int r = 0; r < 5; ++r) {
        for (int c = 0; c < 5; ++c) {
            g_in[r * 5 + c] = c < 2 ? 10 : 110;
        }
    }
    run_sobel();
    LONGS_EQUAL(400, g_gx[2 * 5 + 1]);
    LONGS_EQUAL(400, g_gx[2 * 5 + 2]);
    LONGS_EQUAL(0, g_gx[2 * 5 + 3]);
    LONGS_EQUAL(0, g_gy[2 * 5 + 2]);
    LONGS_EQUAL(400, g_mag[2 * 5 + 2]);
    DOUBLES_EQUAL(0.0, g_dir[2 * 5 + 2], 1e-6);
}

TEST(Sobel, AHorizontalStepGivesGyPositiveDownwards) {
    for (int r = 0; r < 5; ++r) {
        for (int c = 0; c < 5; ++c) {
            g_in[r * 5 + c] = r < 2 ? 10 : 110;
        }
    }
    run_sobel();
    LONGS_EQUAL(400, g_gy[2 * 5 + 2]);
    LONGS_EQUAL(0, g_gx[2 * 5 + 2]);
    DOUBLES_EQUAL(M_PI / 2.0, g_dir[2 * 5 + 2], 1e-6);
}

TEST(Sobel, ADiagonalStepPointsAtFortyFiveDegrees) {
    for (int r = 0; r < 5; ++r) {
        for (int c = 0; c < 5; ++c) {
            g_in[r * 5 + c] = r + c < 4 ? 0 : 100;
        }
    }
    run_sobel();
    CHECK(g_gx[2 * 5 + 2] > 0);
    LONGS_EQUAL(g_gx[2 * 5 + 2], g_gy[2 * 5 + 2]);
    DOUBLES_EQUAL(M_PI / 4.0, g_dir[2 * 5 + 2], 1e-6);
    LONGS_EQUAL(std::lround(std::sqrt(2.0) * g_gx[12]), g_mag[12]);
}

TEST(Sobel, AFlatImageHasNoGradientAndDirectionZero) {
    for (uint8_t& v : g_in) {
        v = 77;
    }
    run_sobel();
    for (int k = 0; k < 25; ++k) {
        LONGS_EQUAL(0, g_mag[k]);
        DOUBLES_EQUAL(0.0, g_dir[k], 0.0);
    }
}
