//! \file classify.hpp
//! Colour classes of the tapes and the obstacle bases, one pass per frame.
//!
//! The classes are the thesis' measured inequalities: red tape (eq. 4.1)
//! R > 1.8 G and R > 1.7 B; green tape (eq. 4.2) G > 1.3 R and G > 1.3 B;
//! blue obstacle base (eq. 5.12) B > 80, B > 1.28 R and B > 1.10 G. The three
//! are mutually exclusive (each pair of rules contradicts itself), so a pixel
//! has at most one class.
//!
//! Brightness guard (a project addition, research note section 5.1): in dark
//! pixels the ratios are noise (R = 4, G = 2 would pass as red), so a red
//! pixel also needs R > kMinTapeLevel and a green pixel G > kMinTapeLevel.
//! Blue already has its own floor, B > 80 (eq. 5.12).
//!
//! Speed: a 32x32x32 lookup table over RGB quantised to 5 bits per channel,
//! built at compile time (32 KiB of read-only data, no initialisation call).
//! A bin wholly inside or wholly outside every class stores the class; a bin
//! that one of the inequalities cuts is marked kClassMixed and its pixels are
//! decided by the exact integer test, so the table is exact, not an
//! approximation of the thesis' rules. A row is done in two steps: the table
//! entries of four pixels at a time (two pixels' indices cut out of one
//! 8-byte load of their packed RGB bytes), the exact test for the few mixed
//! entries, then the masks and the counts from eight class bytes at a time.
//! About 0.9 ns a pixel (17 us a 160x120 frame; the per-pixel test of every
//! output was 42 us).
//!
//! On x86-64 CPUs with SSSE3 step one is instead the inequalities themselves
//! in vector arithmetic, 16 pixels at a time (pmaddubsw gives each ratio
//! rule's two products and their sum in one instruction, exactly): the same
//! class bytes, the whole pass about twice as fast (see `make bench`'s
//! classify rows). Where the CPU also has AVX2 the same arithmetic takes 32
//! pixels at a time (pixels 0-15 in the low 128-bit half of each register,
//! 16-31 in the high, since AVX2's shuffles and packs stay within a half).
//! The fastest kernel the CPU has is chosen once, before main(); the build
//! has no -mavx2, so the binary still runs without AVX2. The table stays for
//! every other CPU, and in the tests beside the vector kernels.
//!
//! Calling rate: once per frame. Memory: none of its own beyond the table
//! (and one row of class bytes on the stack when no class image is asked
//! for).
#pragma once

#include <cstdint>

#include "vision/image.hpp"

namespace app {
namespace vision {

//! Class bits of one pixel (a class image stores these).
constexpr uint8_t kClassNone = 0;
constexpr uint8_t kClassRed = 1;    //!< eq. 4.1
constexpr uint8_t kClassGreen = 2;  //!< eq. 4.2
constexpr uint8_t kClassBlue = 4;   //!< eq. 5.12
//! Lookup-table only: the bin straddles a class boundary.
constexpr uint8_t kClassMixed = 0x80;

//! The tape's own channel must exceed this (of 255) for red and green: about
//! 16 % of full scale, where sensor noise of a few levels can no longer turn
//! a grey pixel into a ratio of 1.3 or 1.8.
constexpr int kMinTapeLevel = 40;
//! Eq. 5.12's absolute floor for blue.
constexpr int kMinBlueLevel = 80;

//! The exact class of one pixel, in integers (10 R > 18 G is R > 1.8 G).
constexpr uint8_t classify_pixel(int r, int g, int b) {
    if (r > kMinTapeLevel && 10 * r > 18 * g && 10 * r > 17 * b) {
        return kClassRed;  // eq. 4.1
    }
    if (g > kMinTapeLevel && 10 * g > 13 * r && 10 * g > 13 * b) {
        return kClassGreen;  // eq. 4.2
    }
    if (b > kMinBlueLevel && 100 * b > 128 * r && 100 * b > 110 * g) {
        return kClassBlue;  // eq. 5.12
    }
    return kClassNone;
}
inline uint8_t classify_pixel(Rgb p) { return classify_pixel(p.r, p.g, p.b); }

//! The table's entry for a pixel (the class, or kClassMixed); for tests.
uint8_t class_table_entry(Rgb p);

//! How classify() computes the classes; every kernel gives the same bytes.
enum class ClassifyKernel : uint8_t {
    table,  //!< the lookup table, four pixels at a time (any CPU)
    ssse3,  //!< the inequalities in vector arithmetic, 16 pixels at a time (x86-64 with SSSE3)
    avx2,   //!< the same arithmetic, 32 pixels at a time (x86-64 with AVX2)
};
//! Whether this CPU can run `kernel`.
bool classify_kernel_available(ClassifyKernel kernel);
//! Makes classify() use `kernel` (the default is the fastest the CPU has);
//! false, and nothing changed, if the CPU cannot run it. For the tests and
//! the benchmarks: the kernels differ only in speed.
bool select_classify_kernel(ClassifyKernel kernel);
ClassifyKernel selected_classify_kernel();

//! Pixels of each class in one frame.
struct ClassCounts {
    int red;
    int green;
    int blue;
};

//! Where classify() writes. A view with pixels == nullptr is not written;
//! every other view must have the frame's size. Masks hold 0 or 1 (image.hpp).
struct ClassifyOutputs {
    GrayView tape_mask{nullptr, 0, 0, 0};    //!< 1 where red or green: section 4.2's binary image
    GrayView blue_mask{nullptr, 0, 0, 0};    //!< 1 where blue: section 5.3.3's binary image
    GrayView class_image{nullptr, 0, 0, 0};  //!< the class bits (kClassRed, kClassGreen, kClassBlue)
};

//! One pass over the frame: the requested masks and the counts of all three
//! classes (counted whether or not a mask is requested).
ClassCounts classify(ConstRgbView frame, const ClassifyOutputs& outputs);

//! The blue mask alone (eq. 5.12: 1 where blue), the same bytes classify()
//! writes into outputs.blue_mask, and the blue pixels' count: for the
//! navigation, which wants neither the tapes nor their counts. With the
//! AVX2 kernel only the blue rule's three tests are made (of the nine).
//! `blue_mask` must have the frame's size.
int classify_blue(ConstRgbView frame, GrayView blue_mask);

//! The thesis' counting conditions for "both tapes in view" (eqs. 4.3-4.4).
struct TapeViewThresholds {
    int min_red_pixels = 200;     //!< R_th
    int min_green_pixels = 200;   //!< G_th
    int ratio_permille = 1300;    //!< RG_th = 1.3, in thousandths so the test stays in integers
};

//! Eq. 4.3: red > R_th and green > G_th; eq. 4.4: 1/RG_th <= red/green <= RG_th.
bool tapes_in_view(const ClassCounts& counts, const TapeViewThresholds& thresholds = TapeViewThresholds{});

}  // namespace vision
}  // namespace app
