// Colour classes (eqs. 4.1, 4.2, 5.12) at their boundaries, the lookup
// table against the exact rule, and the counting conditions (eqs. 4.3-4.4).
#include <CppUTest/TestHarness.h>

#include "vision/classify.hpp"

using namespace app::vision;

TEST_GROUP(Classify) {
    ClassifyKernel kernel_before = selected_classify_kernel();
    void teardown() override { CHECK_TRUE(select_classify_kernel(kernel_before)); }
};

TEST(Classify, CallsRedOnlyAboveEighteenTenthsOfGreen) {
    // R > 1.8 G: 180 vs 100 is on the boundary (not red), 181 is red.
    CHECK_EQUAL(kClassNone, classify_pixel(180, 100, 50));
    CHECK_EQUAL(kClassRed, classify_pixel(181, 100, 50));
}

TEST(Classify, CallsRedOnlyAboveSeventeenTenthsOfBlue) {
    CHECK_EQUAL(kClassNone, classify_pixel(170, 10, 100));
    CHECK_EQUAL(kClassRed, classify_pixel(171, 10, 100));
}

TEST(Classify, CallsGreenOnlyAboveThirteenTenthsOfRedAndBlue) {
    CHECK_EQUAL(kClassNone, classify_pixel(100, 130, 20));
    CHECK_EQUAL(kClassGreen, classify_pixel(100, 131, 20));
    CHECK_EQUAL(kClassNone, classify_pixel(20, 130, 100));
    CHECK_EQUAL(kClassGreen, classify_pixel(20, 131, 100));
}

TEST(Classify, CallsBlueAboveEightyAndItsTwoRatios) {
    CHECK_EQUAL(kClassNone, classify_pixel(10, 10, 80));   // B > 80 fails
    CHECK_EQUAL(kClassBlue, classify_pixel(10, 10, 81));
    CHECK_EQUAL(kClassNone, classify_pixel(100, 10, 128));  // B > 1.28 R: 128 = 1.28 * 100
    CHECK_EQUAL(kClassBlue, classify_pixel(100, 10, 129));
    CHECK_EQUAL(kClassNone, classify_pixel(10, 100, 110));  // B > 1.10 G
    CHECK_EQUAL(kClassBlue, classify_pixel(10, 100, 111));
}

TEST(Classify, LeavesDarkPixelsWithoutAClassWhateverTheirRatio) {
    CHECK_EQUAL(kClassNone, classify_pixel(40, 2, 2));   // R = kMinTapeLevel
    CHECK_EQUAL(kClassRed, classify_pixel(41, 2, 2));
    CHECK_EQUAL(kClassNone, classify_pixel(2, 40, 2));
    CHECK_EQUAL(kClassGreen, classify_pixel(2, 41, 2));
}

TEST(Classify, TableAgreesWithTheExactRuleOnEveryColour) {
    // All 2^24 colours through classify() with the table's kernel (the
    // default is a vector kernel where the CPU has one): one 256x256 image
    // per red level.
    CHECK_TRUE(select_classify_kernel(ClassifyKernel::table));
    static Rgb pixels[256 * 256];
    static uint8_t classes[256 * 256];
    long mismatches = 0;
    for (int r = 0; r < 256; ++r) {
        for (int g = 0; g < 256; ++g) {
            for (int b = 0; b < 256; ++b) {
                pixels[g * 256 + b] = Rgb{static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(b)};
            }
        }
        ClassifyOutputs out;
        out.class_image = GrayView{classes, 256, 256, 256};
        classify(ConstRgbView{pixels, 256, 256, 256}, out);
        for (int k = 0; k < 256 * 256; ++k) {
            mismatches += classes[k] != classify_pixel(pixels[k]) ? 1 : 0;
        }
    }
    LONGS_EQUAL(0, mismatches);
}

TEST(Classify, FallsBackToTheExactRuleOnlyInAFewBins) {
    int mixed = 0;
    for (int r = 4; r < 256; r += 8) {
        for (int g = 4; g < 256; g += 8) {
            for (int b = 4; b < 256; b += 8) {
                mixed += class_table_entry(Rgb{static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(b)}) ==
                                 kClassMixed
                             ? 1
                             : 0;
            }
        }
    }
    CHECK(mixed > 0);
    CHECK(mixed < 32768 / 8);  // measured 3280 (10 %): the table decides the rest itself
    CHECK_EQUAL(kClassNone, class_table_entry(Rgb{128, 128, 128}));  // the grey floor needs no fallback
}

TEST(Classify, WritesMasksAndCountsInOnePass) {
    Rgb frame[4] = {{200, 20, 20}, {20, 200, 20}, {20, 20, 200}, {120, 120, 120}};
    uint8_t tape[4] = {9, 9, 9, 9};
    uint8_t blue[4] = {9, 9, 9, 9};
    ClassifyOutputs out;
    out.tape_mask = GrayView{tape, 4, 1, 4};
    out.blue_mask = GrayView{blue, 4, 1, 4};
    const ClassCounts counts = classify(ConstRgbView{frame, 4, 1, 4}, out);
    LONGS_EQUAL(1, counts.red);
    LONGS_EQUAL(1, counts.green);
    LONGS_EQUAL(1, counts.blue);
    const uint8_t want_tape[4] = {1, 1, 0, 0};
    const uint8_t want_blue[4] = {0, 0, 1, 0};
    MEMCMP_EQUAL(want_tape, tape, 4);
    MEMCMP_EQUAL(want_blue, blue, 4);
}

TEST(Classify, CountsEvenWithoutMasks) {
    Rgb frame[3] = {{200, 20, 20}, {200, 20, 20}, {0, 0, 0}};
    const ClassCounts counts = classify(ConstRgbView{frame, 3, 1, 3}, ClassifyOutputs{});
    LONGS_EQUAL(2, counts.red);
    LONGS_EQUAL(0, counts.green);
}

TEST(Classify, NeedsMoreThanTwoHundredPixelsOfEachTape) {
    CHECK_FALSE(tapes_in_view(ClassCounts{200, 250, 0}));  // eq. 4.3 is strict
    CHECK_FALSE(tapes_in_view(ClassCounts{250, 200, 0}));
    CHECK_TRUE(tapes_in_view(ClassCounts{201, 201, 0}));
}

TEST(Classify, NeedsTheRedToGreenRatioWithinOnePointThree) {
    CHECK_TRUE(tapes_in_view(ClassCounts{260, 200 + 1, 0}));  // 260/201 < 1.3
    CHECK_TRUE(tapes_in_view(ClassCounts{1300, 1000, 0}));    // exactly RG_th: eq. 4.4 is inclusive
    CHECK_FALSE(tapes_in_view(ClassCounts{1301, 1000, 0}));
    CHECK_TRUE(tapes_in_view(ClassCounts{1000, 1300, 0}));    // exactly 1 / RG_th
    CHECK_FALSE(tapes_in_view(ClassCounts{1000, 1301, 0}));
}

namespace {

// All 2^24 colours through all three outputs and the counts at once, with
// the kernel classify() has selected, in rows of `width` pixels inside a
// 256-pixel stride, one image per red level (every (g, b) of it). At width
// 256 the vector kernels take every pixel in their 16- or 32-pixel steps;
// at 251 every row has the SSSE3 kernel's 11-pixel tail, the AVX2 kernel's
// 27 pixels (one 16-pixel SSSE3 step, then 11 single pixels) and the
// table's four-pixel, single-pixel and eight-byte tails.
void check_every_colour_through_every_output(int width) {
    CHECK(width >= 251 && width <= 256);
    constexpr int kStride = 256;
    const int rows = (256 * 256 + width - 1) / width;  // 256 or 262
    static Rgb pixels[kStride * 262];
    static uint8_t tape[kStride * 262];
    static uint8_t blue[kStride * 262];
    static uint8_t classes[kStride * 262];
    long mismatches = 0;
    long count_mismatches = 0;
    for (int r = 0; r < 256; ++r) {
        ClassCounts expected{0, 0, 0};
        for (int k = 0; k < width * rows; ++k) {
            const int gb = k % (256 * 256);
            const Rgb p{static_cast<uint8_t>(r), static_cast<uint8_t>(gb / 256), static_cast<uint8_t>(gb % 256)};
            pixels[(k / width) * kStride + k % width] = p;
            const uint8_t c = classify_pixel(p);
            expected.red += c == kClassRed ? 1 : 0;
            expected.green += c == kClassGreen ? 1 : 0;
            expected.blue += c == kClassBlue ? 1 : 0;
        }
        ClassifyOutputs out;
        out.tape_mask = GrayView{tape, width, rows, kStride};
        out.blue_mask = GrayView{blue, width, rows, kStride};
        out.class_image = GrayView{classes, width, rows, kStride};
        const ClassCounts counts = classify(ConstRgbView{pixels, width, rows, kStride}, out);
        count_mismatches += counts.red != expected.red || counts.green != expected.green || counts.blue != expected.blue;
        for (int row = 0; row < rows; ++row) {
            for (int col = 0; col < width; ++col) {
                const int at = row * kStride + col;
                const uint8_t c = classify_pixel(pixels[at]);
                mismatches += classes[at] != c ? 1 : 0;
                mismatches += tape[at] != ((c & (kClassRed | kClassGreen)) != 0 ? 1 : 0) ? 1 : 0;
                mismatches += blue[at] != (c == kClassBlue ? 1 : 0) ? 1 : 0;
            }
        }
    }
    LONGS_EQUAL(0, mismatches);
    LONGS_EQUAL(0, count_mismatches);
}

}  // namespace

TEST(Classify, GivesEveryOutputTheExactRuleOnEveryColourWithTheTable) {
    CHECK_TRUE(select_classify_kernel(ClassifyKernel::table));
    check_every_colour_through_every_output(251);
}

TEST(Classify, GivesEveryOutputTheExactRuleOnEveryColourWithTheSsse3Kernel) {
    if (!classify_kernel_available(ClassifyKernel::ssse3)) {
        // Not an x86-64 CPU with SSSE3: the kernel is refused, the table kept.
        CHECK_FALSE(select_classify_kernel(ClassifyKernel::ssse3));
        CHECK_TRUE(selected_classify_kernel() == ClassifyKernel::table);
        return;
    }
    CHECK_TRUE(select_classify_kernel(ClassifyKernel::ssse3));
    check_every_colour_through_every_output(256);  // every colour in the vector steps
    check_every_colour_through_every_output(251);  // and the tails
}

TEST(Classify, GivesEveryOutputTheExactRuleOnEveryColourWithTheAvx2Kernel) {
    if (!classify_kernel_available(ClassifyKernel::avx2)) {
        // Not an x86-64 CPU with AVX2: the kernel is refused, the one before kept.
        const ClassifyKernel before = selected_classify_kernel();
        CHECK_FALSE(select_classify_kernel(ClassifyKernel::avx2));
        CHECK_TRUE(selected_classify_kernel() == before);
        UT_PRINT("skipped: this CPU has no AVX2, so the AVX2 colour-class kernel was not tested");
        return;
    }
    CHECK_TRUE(select_classify_kernel(ClassifyKernel::avx2));
    check_every_colour_through_every_output(256);  // every colour in the 32-pixel steps
    check_every_colour_through_every_output(251);  // and the tails
}

namespace {

// All 2^24 colours through classify_blue() with the kernel selected, as
// check_every_colour_through_every_output() takes them through classify():
// the mask is the exact rule's blue, and the count its pixels.
void check_every_colour_through_the_blue_mask(int width) {
    CHECK(width >= 251 && width <= 256);
    constexpr int kStride = 256;
    const int rows = (256 * 256 + width - 1) / width;
    static Rgb pixels[kStride * 262];
    static uint8_t blue[kStride * 262];
    long mismatches = 0;
    long count_mismatches = 0;
    for (int r = 0; r < 256; ++r) {
        int expected = 0;
        for (int k = 0; k < width * rows; ++k) {
            const int gb = k % (256 * 256);
            const Rgb p{static_cast<uint8_t>(r), static_cast<uint8_t>(gb / 256), static_cast<uint8_t>(gb % 256)};
            pixels[(k / width) * kStride + k % width] = p;
            expected += classify_pixel(p) == kClassBlue ? 1 : 0;
        }
        const int count = classify_blue(ConstRgbView{pixels, width, rows, kStride}, GrayView{blue, width, rows, kStride});
        count_mismatches += count != expected ? 1 : 0;
        for (int row = 0; row < rows; ++row) {
            for (int col = 0; col < width; ++col) {
                const int at = row * kStride + col;
                mismatches += blue[at] != (classify_pixel(pixels[at]) == kClassBlue ? 1 : 0) ? 1 : 0;
            }
        }
    }
    LONGS_EQUAL(0, mismatches);
    LONGS_EQUAL(0, count_mismatches);
}

}  // namespace

TEST(Classify, GivesTheBlueMaskAloneTheExactRuleOnEveryColourWithEachKernel) {
    CHECK_TRUE(select_classify_kernel(ClassifyKernel::table));
    check_every_colour_through_the_blue_mask(251);
    for (ClassifyKernel kernel : {ClassifyKernel::ssse3, ClassifyKernel::avx2}) {
        if (!select_classify_kernel(kernel)) {
            UT_PRINT("a vector kernel this CPU lacks: the blue mask not tested with it");
            continue;
        }
        check_every_colour_through_the_blue_mask(256);  // every colour in the vector steps
        check_every_colour_through_the_blue_mask(251);  // and the tails
    }
}

TEST(Classify, UsesTheVectorKernelWhereTheCpuHasIt) {
    // The kernel chosen before main() (the teardown puts it back after each
    // test): the fastest the CPU has, AVX2, else SSSE3, else the table.
    const ClassifyKernel expected = classify_kernel_available(ClassifyKernel::avx2)    ? ClassifyKernel::avx2
                                    : classify_kernel_available(ClassifyKernel::ssse3) ? ClassifyKernel::ssse3
                                                                                       : ClassifyKernel::table;
    CHECK_TRUE(kernel_before == expected);
    CHECK_TRUE(classify_kernel_available(ClassifyKernel::table));
}

TEST(Classify, CountsTheSameWithAndWithoutEachOutput) {
    // The eight output combinations take eight specialised passes.
    static Rgb frame[kFrameWidth * kFrameHeight];
    uint32_t state = 99;
    for (Rgb& p : frame) {
        state = state * 1664525u + 1013904223u;
        p = Rgb{static_cast<uint8_t>(state >> 24), static_cast<uint8_t>(state >> 16), static_cast<uint8_t>(state >> 8)};
    }
    static uint8_t tape[kFrameWidth * kFrameHeight];
    static uint8_t blue[kFrameWidth * kFrameHeight];
    static uint8_t classes[kFrameWidth * kFrameHeight];
    const ConstRgbView view{frame, kFrameWidth, kFrameHeight, kFrameWidth};
    ClassifyOutputs all;
    all.tape_mask = GrayView{tape, kFrameWidth, kFrameHeight, kFrameWidth};
    all.blue_mask = GrayView{blue, kFrameWidth, kFrameHeight, kFrameWidth};
    all.class_image = GrayView{classes, kFrameWidth, kFrameHeight, kFrameWidth};
    const ClassCounts reference = classify(view, all);
    CHECK(reference.red > 0 && reference.green > 0 && reference.blue > 0);
    for (int which = 0; which < 8; ++which) {
        ClassifyOutputs out;
        if ((which & 1) != 0) out.tape_mask = all.tape_mask;
        if ((which & 2) != 0) out.blue_mask = all.blue_mask;
        if ((which & 4) != 0) out.class_image = all.class_image;
        const ClassCounts counts = classify(view, out);
        LONGS_EQUAL(reference.red, counts.red);
        LONGS_EQUAL(reference.green, counts.green);
        LONGS_EQUAL(reference.blue, counts.blue);
    }
}
