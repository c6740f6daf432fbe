// Colour classes, by lookup table or by the inequalities in vector arithmetic: see classify.hpp.
#include "vision/classify.hpp"

#include <cstring>

#include "hal/cpu_features.hpp"

// The SSSE3 and AVX2 kernels (below) are x86-64's; elsewhere only the
// table's runs. (A compiler header, not the operating system's; the build
// has no -mavx2, so each vector function names its own target and the
// binary runs on CPUs without AVX2.)
#if defined(__x86_64__)
#include <immintrin.h>
#define B21R_CLASSIFY_X86 1
#else
#define B21R_CLASSIFY_X86 0
#endif

namespace app {
namespace vision {
namespace {

// 5 bits per channel: 32 levels of 8 grey values each.
constexpr int kBinShift = 3;
constexpr int kBinsPerChannel = 256 >> kBinShift;
constexpr int kBinSize = 1 << kBinShift;
constexpr int kTableSize = kBinsPerChannel * kBinsPerChannel * kBinsPerChannel;

// One inequality a_r R + a_g G + a_b B > c of a class.
struct Inequality {
    int a_r;
    int a_g;
    int a_b;
    int c;
};

// The classes as lists of inequalities, exactly those of classify_pixel().
constexpr Inequality kRed[3] = {{10, -18, 0, 0}, {10, 0, -17, 0}, {1, 0, 0, kMinTapeLevel}};
constexpr Inequality kGreen[3] = {{-13, 10, 0, 0}, {0, 10, -13, 0}, {0, 1, 0, kMinTapeLevel}};
constexpr Inequality kBlue[3] = {{0, 0, 1, kMinBlueLevel}, {-128, 0, 100, 0}, {0, -110, 100, 0}};

// Smallest and largest value of a linear form over the box [lo, lo + 7]^3:
// each term is extreme at one end of its own axis.
constexpr int term_min(int a, int lo) { return a >= 0 ? a * lo : a * (lo + kBinSize - 1); }
constexpr int term_max(int a, int lo) { return a >= 0 ? a * (lo + kBinSize - 1) : a * lo; }

// 1: every colour of the bin satisfies all inequalities; 0: none does (one
// inequality fails on the whole bin); -1: it depends on the colour.
constexpr int bin_in_class(const Inequality (&rules)[3], int r0, int g0, int b0) {
    bool all = true;
    for (const Inequality& q : rules) {
        const int lo = term_min(q.a_r, r0) + term_min(q.a_g, g0) + term_min(q.a_b, b0);
        const int hi = term_max(q.a_r, r0) + term_max(q.a_g, g0) + term_max(q.a_b, b0);
        if (hi <= q.c) {
            return 0;
        }
        if (lo <= q.c) {
            all = false;
        }
    }
    return all ? 1 : -1;
}

struct ClassTable {
    uint8_t bins[kTableSize];
    constexpr ClassTable() : bins() {
        for (int index = 0; index < kTableSize; ++index) {
            const int r0 = (index >> (2 * 5)) << kBinShift;
            const int g0 = ((index >> 5) & (kBinsPerChannel - 1)) << kBinShift;
            const int b0 = (index & (kBinsPerChannel - 1)) << kBinShift;
            const int red = bin_in_class(kRed, r0, g0, b0);
            const int green = bin_in_class(kGreen, r0, g0, b0);
            const int blue = bin_in_class(kBlue, r0, g0, b0);
            uint8_t entry = kClassNone;
            if (red < 0 || green < 0 || blue < 0) {
                entry = kClassMixed;
            } else if (red > 0) {
                entry = kClassRed;
            } else if (green > 0) {
                entry = kClassGreen;
            } else if (blue > 0) {
                entry = kClassBlue;
            }
            bins[index] = entry;
        }
    }
};

constexpr ClassTable kTable{};

inline int table_index(const Rgb& p) {
    return ((p.r >> kBinShift) << 10) | ((p.g >> kBinShift) << 5) | (p.b >> kBinShift);
}

inline uint64_t load8(const uint8_t* p) {
    uint64_t w;
    std::memcpy(&w, p, sizeof w);
    return w;
}
inline void store8(uint8_t* p, uint64_t w) { std::memcpy(p, &w, sizeof w); }

// The table indices of the two pixels whose six bytes open `w` (RGB RGB,
// little-endian): (r >> 3) << 10 | (g >> 3) << 5 | b >> 3, each field cut
// out of the word where it lies (pixel 0 in bits 0-23, pixel 1 in 24-47).
inline uint32_t first_index(uint64_t w) {
    return static_cast<uint32_t>(((w & 0xF8u) << 7) | ((w >> 6) & 0x3E0u) | ((w >> 19) & 0x1Fu));
}
inline uint32_t second_index(uint64_t w) {
    return static_cast<uint32_t>(((w >> 17) & 0x7C00u) | ((w >> 30) & 0x3E0u) | ((w >> 43) & 0x1Fu));
}

// Step 1 of a row (the table's kernel): each pixel's table entry into
// `classes`, then the exact rule for the entries a class boundary cuts
// (kClassMixed; most rows have none, so the second loop rarely runs). Four
// pixels from two 8-byte loads (their twelve bytes and two of the next
// pixel's: the loop stops while a fifth pixel follows, so the loads stay
// inside the row), their four entries stored as one word.
void classify_row_by_table(const Rgb* in, int width, uint8_t* classes) {
    const uint8_t* bytes = reinterpret_cast<const uint8_t*>(in);
    uint32_t any = 0;
    int col = 0;
    for (; col + 5 <= width; col += 4) {
        const uint64_t first_pair = load8(bytes + 3 * col);
        const uint64_t second_pair = load8(bytes + 3 * col + 6);
        const uint32_t entries = static_cast<uint32_t>(kTable.bins[first_index(first_pair)]) |
                                 static_cast<uint32_t>(kTable.bins[second_index(first_pair)]) << 8 |
                                 static_cast<uint32_t>(kTable.bins[first_index(second_pair)]) << 16 |
                                 static_cast<uint32_t>(kTable.bins[second_index(second_pair)]) << 24;
        std::memcpy(classes + col, &entries, sizeof entries);
        any |= entries;
    }
    for (; col < width; ++col) {
        classes[col] = kTable.bins[table_index(in[col])];
        any |= classes[col];
    }
    if (__builtin_expect((any & 0x80808080u) != 0, 0)) {
        for (col = 0; col < width; ++col) {
            if ((classes[col] & kClassMixed) != 0) {
                classes[col] = classify_pixel(in[col]);
            }
        }
    }
}

#if B21R_CLASSIFY_X86
// Step 1 of a row (the SSSE3 kernel): the thesis' inequalities themselves,
// 16 pixels an iteration, about 6 instructions a pixel where the table's
// takes 15 (two thirds of them cutting the table's index out of the bytes).
// The bytes are the same, to the last pixel: the exhaustive tests run every
// colour through every kernel. (The AVX2 kernel, further down, is the same
// steps on 32 pixels.)
// - The 48 bytes of 16 pixels are gathered into one register per channel
//   (pshufb), then interleaved into pairs (r, g), (r, b), (g, b).
// - Each ratio rule is one linear form of a pair, a R + b G > 0 and the
//   like: pmaddubsw multiplies a pair's unsigned bytes by two signed byte
//   coefficients and adds them, exactly, into a 16-bit lane (each form's
//   two coefficients have opposite signs, so |sum| <= 128 * 255 = 32,640,
//   below pmaddubsw's saturation at 32,767). Its sign survives packsswb's
//   saturation to a byte, so 16 pixels' signs are one compare.
// - The brightness floors (R, G > kMinTapeLevel, B > kMinBlueLevel) compare
//   the channel bytes themselves, unsigned by way of a flipped top bit.
// - The classes are exclusive (classify.hpp): the class byte is the OR of
//   the three masks, each ANDed with its bit.

// pshufb's byte picks that gather one channel of 16 packed RGB pixels (48
// bytes, three 16-byte loads) into one register: lane k takes byte 3k + c
// of the 48, which lies in load (3k + c) / 16; in the other two loads the
// lane's pick is 0x80, which pshufb turns into a zero.
struct ChannelGather {
    uint8_t pick[3][3][16];  // [channel][load][lane]
    constexpr ChannelGather() : pick() {
        for (int channel = 0; channel < 3; ++channel) {
            for (int load = 0; load < 3; ++load) {
                for (int lane = 0; lane < 16; ++lane) {
                    const int byte = 3 * lane + channel;
                    pick[channel][load][lane] = static_cast<uint8_t>(byte / 16 == load ? byte % 16 : 0x80);
                }
            }
        }
    }
};
constexpr ChannelGather kGather{};

// The six ratio rules as linear forms first * p + second * q of a channel
// pair (p, q), each > 0 where its rule holds: classify_pixel()'s integers.
// One table for both vector kernels.
enum Form : int {
    kRedOverGreen,
    kRedOverBlue,
    kGreenOverRed,
    kGreenOverBlue,
    kBlueOverRed,
    kBlueOverGreen,
    kFormCount,
};
struct PairForm {
    int first;
    int second;
};
constexpr PairForm kForms[kFormCount] = {
    {10, -18},    // (r, g): eq. 4.1, 10 R > 18 G
    {10, -17},    // (r, b): eq. 4.1, 10 R > 17 B
    {-13, 10},    // (r, g): eq. 4.2, 10 G > 13 R
    {10, -13},    // (g, b): eq. 4.2, 10 G > 13 B
    {-128, 100},  // (r, b): eq. 5.12, 100 B > 128 R
    {-110, 100},  // (g, b): eq. 5.12, 100 B > 110 G
};

// pmaddubsw's sums are exact only if each form's coefficients are signed
// bytes of opposite signs (|sum| <= 128 * 255, below its saturation).
constexpr bool forms_fit_pmaddubsw() {
    for (const PairForm& f : kForms) {
        if (f.first < -128 || f.first > 127 || f.second < -128 || f.second > 127 || (f.first < 0) == (f.second < 0)) {
            return false;
        }
    }
    return true;
}
static_assert(forms_fit_pmaddubsw(), "a ratio rule's coefficients would make pmaddubsw saturate");

// A form's coefficients as one of pmaddubsw's 16-bit pairs: the two's-
// complement bytes, the first in the low one (the pair's first byte).
constexpr short pair_word(Form form) {
    const unsigned first = static_cast<uint8_t>(kForms[form].first);
    const unsigned second = static_cast<uint8_t>(kForms[form].second);
    return static_cast<short>(static_cast<uint16_t>(second << 8 | first));
}

// A form's coefficients repeated for pmaddubsw's eight pairs.
__attribute__((target("ssse3"))) inline __m128i pair_coefficients(Form form) { return _mm_set1_epi16(pair_word(form)); }

// 0xFF in each byte whose pixel's form first * p + second * q is > 0, for
// 16 pixels whose (p, q) pairs are `low` (pixels 0-7) and `high` (8-15).
__attribute__((target("ssse3"), always_inline)) inline __m128i form_positive(__m128i low, __m128i high,
                                                                           __m128i coefficients) {
    const __m128i sums = _mm_packs_epi16(_mm_maddubs_epi16(low, coefficients), _mm_maddubs_epi16(high, coefficients));
    return _mm_cmpgt_epi8(sums, _mm_setzero_si128());
}

// 0xFF in each byte of `channel` above `level` (an unsigned compare).
__attribute__((target("ssse3"), always_inline)) inline __m128i above(__m128i channel, int level) {
    const __m128i flip = _mm_set1_epi8(static_cast<char>(0x80));
    return _mm_cmpgt_epi8(_mm_xor_si128(channel, flip), _mm_set1_epi8(static_cast<char>(level ^ 0x80)));
}

__attribute__((target("ssse3"))) void classify_row_ssse3(const Rgb* in, int width, uint8_t* classes) {
    const uint8_t* bytes = reinterpret_cast<const uint8_t*>(in);
    __m128i pick[3][3];
    for (int channel = 0; channel < 3; ++channel) {
        for (int load = 0; load < 3; ++load) {
            pick[channel][load] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kGather.pick[channel][load]));
        }
    }
    // The forms (kForms: eqs. 4.1, 4.2, 5.12), each > 0 where its rule holds.
    const __m128i red_over_green = pair_coefficients(kRedOverGreen);
    const __m128i red_over_blue = pair_coefficients(kRedOverBlue);
    const __m128i green_over_red = pair_coefficients(kGreenOverRed);
    const __m128i green_over_blue = pair_coefficients(kGreenOverBlue);
    const __m128i blue_over_red = pair_coefficients(kBlueOverRed);
    const __m128i blue_over_green = pair_coefficients(kBlueOverGreen);
    int col = 0;
    for (; col + 16 <= width; col += 16) {
        const __m128i* src = reinterpret_cast<const __m128i*>(bytes + 3 * col);
        const __m128i load[3] = {_mm_loadu_si128(src), _mm_loadu_si128(src + 1), _mm_loadu_si128(src + 2)};
        __m128i channel[3];
        for (int c = 0; c < 3; ++c) {
            channel[c] = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(load[0], pick[c][0]),
                                                   _mm_shuffle_epi8(load[1], pick[c][1])),
                                      _mm_shuffle_epi8(load[2], pick[c][2]));
        }
        const __m128i r = channel[0], g = channel[1], b = channel[2];
        const __m128i rg_low = _mm_unpacklo_epi8(r, g), rg_high = _mm_unpackhi_epi8(r, g);
        const __m128i rb_low = _mm_unpacklo_epi8(r, b), rb_high = _mm_unpackhi_epi8(r, b);
        const __m128i gb_low = _mm_unpacklo_epi8(g, b), gb_high = _mm_unpackhi_epi8(g, b);
        const __m128i red = _mm_and_si128(_mm_and_si128(above(r, kMinTapeLevel),
                                                        form_positive(rg_low, rg_high, red_over_green)),
                                          form_positive(rb_low, rb_high, red_over_blue));
        const __m128i green = _mm_and_si128(_mm_and_si128(above(g, kMinTapeLevel),
                                                          form_positive(rg_low, rg_high, green_over_red)),
                                            form_positive(gb_low, gb_high, green_over_blue));
        const __m128i blue = _mm_and_si128(_mm_and_si128(above(b, kMinBlueLevel),
                                                         form_positive(rb_low, rb_high, blue_over_red)),
                                           form_positive(gb_low, gb_high, blue_over_green));
        const __m128i class_bits =
            _mm_or_si128(_mm_or_si128(_mm_and_si128(red, _mm_set1_epi8(kClassRed)),
                                      _mm_and_si128(green, _mm_set1_epi8(kClassGreen))),
                         _mm_and_si128(blue, _mm_set1_epi8(kClassBlue)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(classes + col), class_bits);
    }
    for (; col < width; ++col) {
        classes[col] = classify_pixel(in[col]);
    }
}

// Step 1 of a row (the AVX2 kernel): the SSSE3 kernel's steps on 32 pixels
// an iteration, the same forms (kForms), picks (kGather) and compares.
// AVX2's vpshufb, vpunpck*, vpmaddubsw and vpacksswb each work within a
// 128-bit half of the register, so pixels 0-15 go in the low half and 16-31
// in the high: each half then holds exactly what one SSSE3 iteration's
// register would, and the lane-wise unpacks and packs keep the pixel order,
// so the 32 class bytes store in order. The helpers are written out again
// for 256 bits rather than one template over the register width: a
// function's target cannot depend on a template parameter, and GCC does not
// inline target("avx2") code into a function compiled without it.

// The three 256-bit loads of 32 pixels (96 bytes): load k holds the SSSE3
// kernel's load k of pixels 0-15 in its low half and of pixels 16-31 (48
// bytes on) in its high.
__attribute__((target("avx2"), always_inline)) inline __m256i load_halves(const __m128i* low, const __m128i* high) {
    return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(low)), _mm_loadu_si128(high), 1);
}

__attribute__((target("avx2"))) inline __m256i pair_coefficients_avx2(Form form) {
    return _mm256_set1_epi16(pair_word(form));
}

// form_positive() for 32 pixels: `low` holds the pairs of pixels 0-7 and
// 16-23, `high` those of 8-15 and 24-31 (the lane-wise unpacks' halves).
__attribute__((target("avx2"), always_inline)) inline __m256i form_positive_avx2(__m256i low, __m256i high,
                                                                               __m256i coefficients) {
    const __m256i sums =
        _mm256_packs_epi16(_mm256_maddubs_epi16(low, coefficients), _mm256_maddubs_epi16(high, coefficients));
    return _mm256_cmpgt_epi8(sums, _mm256_setzero_si256());
}

// above() for 32 bytes.
__attribute__((target("avx2"), always_inline)) inline __m256i above_avx2(__m256i channel, int level) {
    const __m256i flip = _mm256_set1_epi8(static_cast<char>(0x80));
    return _mm256_cmpgt_epi8(_mm256_xor_si256(channel, flip), _mm256_set1_epi8(static_cast<char>(level ^ 0x80)));
}

// kGather's picks in both halves of a register, for channels_avx2().
struct Avx2Picks {
    __m256i pick[3][3];
};
__attribute__((target("avx2"), always_inline)) inline Avx2Picks avx2_picks() {
    Avx2Picks picks;
    for (int channel = 0; channel < 3; ++channel) {
        for (int load = 0; load < 3; ++load) {
            const __m128i p = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kGather.pick[channel][load]));
            picks.pick[channel][load] = _mm256_broadcastsi128_si256(p);
        }
    }
    return picks;
}

// The R, G and B bytes of the 32 pixels at `pixels` (96 bytes), each
// channel in pixel order (see load_halves()).
__attribute__((target("avx2"), always_inline)) inline void channels_avx2(const uint8_t* pixels,
                                                                        const Avx2Picks& picks, __m256i* channel) {
    const __m128i* src = reinterpret_cast<const __m128i*>(pixels);
    const __m256i load[3] = {load_halves(src, src + 3), load_halves(src + 1, src + 4), load_halves(src + 2, src + 5)};
    for (int c = 0; c < 3; ++c) {
        channel[c] = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(load[0], picks.pick[c][0]),
                                                     _mm256_shuffle_epi8(load[1], picks.pick[c][1])),
                                     _mm256_shuffle_epi8(load[2], picks.pick[c][2]));
    }
}

// Eq. 5.12 for 32 pixels: 0xFF where B is above its level and over both
// ratios (the (r, b) and (g, b) pairs' unpacks as form_positive_avx2() takes them).
__attribute__((target("avx2"), always_inline)) inline __m256i blue_rule_avx2(__m256i b, __m256i rb_low, __m256i rb_high,
                                                                           __m256i gb_low, __m256i gb_high) {
    return _mm256_and_si256(
        _mm256_and_si256(above_avx2(b, kMinBlueLevel),
                         form_positive_avx2(rb_low, rb_high, pair_coefficients_avx2(kBlueOverRed))),
        form_positive_avx2(gb_low, gb_high, pair_coefficients_avx2(kBlueOverGreen)));
}

__attribute__((target("avx2"))) void classify_row_avx2(const Rgb* in, int width, uint8_t* classes) {
    const uint8_t* bytes = reinterpret_cast<const uint8_t*>(in);
    const Avx2Picks picks = avx2_picks();
    // The forms (kForms: eqs. 4.1, 4.2, 5.12), each > 0 where its rule holds.
    const __m256i red_over_green = pair_coefficients_avx2(kRedOverGreen);
    const __m256i red_over_blue = pair_coefficients_avx2(kRedOverBlue);
    const __m256i green_over_red = pair_coefficients_avx2(kGreenOverRed);
    const __m256i green_over_blue = pair_coefficients_avx2(kGreenOverBlue);
    int col = 0;
    for (; col + 32 <= width; col += 32) {
        __m256i channel[3];
        channels_avx2(bytes + 3 * col, picks, channel);
        const __m256i r = channel[0], g = channel[1], b = channel[2];
        const __m256i rg_low = _mm256_unpacklo_epi8(r, g), rg_high = _mm256_unpackhi_epi8(r, g);
        const __m256i rb_low = _mm256_unpacklo_epi8(r, b), rb_high = _mm256_unpackhi_epi8(r, b);
        const __m256i gb_low = _mm256_unpacklo_epi8(g, b), gb_high = _mm256_unpackhi_epi8(g, b);
        const __m256i red = _mm256_and_si256(_mm256_and_si256(above_avx2(r, kMinTapeLevel),
                                                              form_positive_avx2(rg_low, rg_high, red_over_green)),
                                             form_positive_avx2(rb_low, rb_high, red_over_blue));
        const __m256i green = _mm256_and_si256(_mm256_and_si256(above_avx2(g, kMinTapeLevel),
                                                                form_positive_avx2(rg_low, rg_high, green_over_red)),
                                               form_positive_avx2(gb_low, gb_high, green_over_blue));
        const __m256i blue = blue_rule_avx2(b, rb_low, rb_high, gb_low, gb_high);
        const __m256i class_bits =
            _mm256_or_si256(_mm256_or_si256(_mm256_and_si256(red, _mm256_set1_epi8(kClassRed)),
                                            _mm256_and_si256(green, _mm256_set1_epi8(kClassGreen))),
                            _mm256_and_si256(blue, _mm256_set1_epi8(kClassBlue)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(classes + col), class_bits);
    }
    // The last 0-31 pixels (none in a 160- or 640-pixel row): the SSSE3
    // kernel's 16-pixel step where 16 remain, classify_pixel() for the rest.
    if (col < width) {
        classify_row_ssse3(in + col, width - col, classes + col);
    }
}

#endif

// The kernel classify() uses: chosen once, from what the CPU has (the
// fastest: AVX2, SSSE3, the table), before main(); select_classify_kernel()
// changes it for the tests and the bench.
ClassifyKernel g_kernel = hal::cpu_has_avx2()    ? ClassifyKernel::avx2
                          : hal::cpu_has_ssse3() ? ClassifyKernel::ssse3
                                                 : ClassifyKernel::table;

inline void classify_row(const Rgb* in, int width, uint8_t* classes) {
#if B21R_CLASSIFY_X86
    if (g_kernel == ClassifyKernel::avx2) {
        classify_row_avx2(in, width, classes);
        return;
    }
    if (g_kernel == ClassifyKernel::ssse3) {
        classify_row_ssse3(in, width, classes);
        return;
    }
#endif
    classify_row_by_table(in, width, classes);
}

// The sum of the eight byte lanes of `lanes` (each at most 80: a row's words).
inline int lane_sum(uint64_t lanes) {
    const uint64_t pairs = (lanes & 0x00FF00FF00FF00FFull) + ((lanes >> 8) & 0x00FF00FF00FF00FFull);
    return static_cast<int>((pairs * 0x0001000100010001ull) >> 48);
}

constexpr uint64_t kLowBits = 0x0101010101010101ull;

#if B21R_CLASSIFY_X86
__attribute__((target("avx2"))) inline int sum_of_lanes_avx2(__m256i sums) {
    alignas(32) uint64_t lanes[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), sums);
    return static_cast<int>(lanes[0] + lanes[1] + lanes[2] + lanes[3]);
}

// Step 2 of a row (below) 32 class bytes at a time, beside the AVX2 kernel:
// the same bits, masks and counts (psadbw sums each eight bytes of 0/1 bits
// into a 64-bit lane). Adds the counts of the columns it takes; returns the
// first column it left for the 8-byte steps and the tail.
template <bool kTape, bool kBlue>
__attribute__((target("avx2"))) int split_classes_avx2(const uint8_t* classes, int width, uint8_t* tape,
                                                       uint8_t* blue, ClassCounts* counts) {
    const __m256i low_bits = _mm256_set1_epi8(1);
    const __m256i zero = _mm256_setzero_si256();
    __m256i red_sums = zero;
    __m256i green_sums = zero;
    __m256i blue_sums = zero;
    int col = 0;
    for (; col + 32 <= width; col += 32) {
        const __m256i c = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(classes + col));
        // (16-bit shifts: a byte's bits come from itself, its neighbour's
        // shifted in land above bit 5, and the masks keep bit 0 only.)
        const __m256i green_bits = _mm256_and_si256(_mm256_srli_epi16(c, 1), low_bits);
        const __m256i blue_bits = _mm256_and_si256(_mm256_srli_epi16(c, 2), low_bits);
        const __m256i red_bits = _mm256_and_si256(c, low_bits);
        red_sums = _mm256_add_epi64(red_sums, _mm256_sad_epu8(red_bits, zero));
        green_sums = _mm256_add_epi64(green_sums, _mm256_sad_epu8(green_bits, zero));
        blue_sums = _mm256_add_epi64(blue_sums, _mm256_sad_epu8(blue_bits, zero));
        if (kTape) {
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(tape + col), _mm256_or_si256(red_bits, green_bits));
        }
        if (kBlue) {
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(blue + col), blue_bits);
        }
    }
    counts->red += sum_of_lanes_avx2(red_sums);
    counts->green += sum_of_lanes_avx2(green_sums);
    counts->blue += sum_of_lanes_avx2(blue_sums);
    return col;
}

// classify_row_avx2()'s blue rule alone (eq. 5.12: B above its level and
// over both ratios), as 0/1 mask bytes: the same loads, picks, forms and
// compares for it, without the tapes' six. Returns the row's blue pixels.
__attribute__((target("avx2"))) int blue_row_avx2(const Rgb* in, int width, uint8_t* blue_mask) {
    const uint8_t* bytes = reinterpret_cast<const uint8_t*>(in);
    const Avx2Picks picks = avx2_picks();
    const __m256i one = _mm256_set1_epi8(1);
    __m256i sums = _mm256_setzero_si256();
    int col = 0;
    for (; col + 32 <= width; col += 32) {
        __m256i channel[3];
        channels_avx2(bytes + 3 * col, picks, channel);
        const __m256i r = channel[0], g = channel[1], b = channel[2];
        const __m256i rb_low = _mm256_unpacklo_epi8(r, b), rb_high = _mm256_unpackhi_epi8(r, b);
        const __m256i gb_low = _mm256_unpacklo_epi8(g, b), gb_high = _mm256_unpackhi_epi8(g, b);
        const __m256i blue = blue_rule_avx2(b, rb_low, rb_high, gb_low, gb_high);
        const __m256i bits = _mm256_and_si256(blue, one);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(blue_mask + col), bits);
        sums = _mm256_add_epi64(sums, _mm256_sad_epu8(bits, _mm256_setzero_si256()));
    }
    int count = sum_of_lanes_avx2(sums);
    // The last 0-31 pixels (none in a 160- or 640-pixel row): the exact
    // rule, which every kernel keeps (the tests take every colour through each).
    for (; col < width; ++col) {
        const uint8_t bit = static_cast<uint8_t>(classify_pixel(in[col]) == kClassBlue ? 1 : 0);
        blue_mask[col] = bit;
        count += bit;
    }
    return count;
}

#endif

// The pass, specialised on which outputs are wanted so the inner loops have
// no per-pixel test of that. Step 2 of a row works on its class bytes eight
// at a time: bit 0 of each byte is red, bit 1 green, bit 2 blue, so the tape
// mask is (c | c >> 1) & 1, the blue mask c >> 2 & 1, and the counts are
// sums of those bits (lanes that cannot overflow: a row has at most
// kMaxWidth / 8 = 80 words).
template <bool kTape, bool kBlue, bool kClasses>
ClassCounts classify_pass(ConstRgbView frame, const ClassifyOutputs& out) {
    FW_ASSERT(frame.width <= kMaxWidth);
    uint8_t row_classes[kMaxWidth];  // when the caller wants no class image
    const int width = frame.width;
    int red = 0;
    int green = 0;
    int blue_count = 0;
    for (int row = 0; row < frame.height; ++row) {
        uint8_t* classes = kClasses ? out.class_image.row_pointer(row) : row_classes;
        classify_row(frame.row_pointer(row), width, classes);
        uint8_t* tape = kTape ? out.tape_mask.row_pointer(row) : nullptr;
        uint8_t* blue = kBlue ? out.blue_mask.row_pointer(row) : nullptr;
        uint64_t red_lanes = 0;
        uint64_t green_lanes = 0;
        uint64_t blue_lanes = 0;
        int col = 0;
#if B21R_CLASSIFY_X86
        if (g_kernel == ClassifyKernel::avx2) {
            ClassCounts row_counts{0, 0, 0};
            col = split_classes_avx2<kTape, kBlue>(classes, width, tape, blue, &row_counts);
            red += row_counts.red;
            green += row_counts.green;
            blue_count += row_counts.blue;
        }
#endif
        for (; col + 8 <= width; col += 8) {
            const uint64_t c = load8(classes + col);
            const uint64_t blue_bits = (c >> 2) & kLowBits;
            red_lanes += c & kLowBits;
            green_lanes += (c >> 1) & kLowBits;
            blue_lanes += blue_bits;
            if (kTape) {
                store8(tape + col, (c | (c >> 1)) & kLowBits);
            }
            if (kBlue) {
                store8(blue + col, blue_bits);
            }
        }
        red += lane_sum(red_lanes);
        green += lane_sum(green_lanes);
        blue_count += lane_sum(blue_lanes);
        for (; col < width; ++col) {
            const uint8_t c = classes[col];
            red += c & kClassRed;
            green += (c & kClassGreen) >> 1;
            blue_count += (c & kClassBlue) >> 2;
            if (kTape) {
                tape[col] = static_cast<uint8_t>((c | (c >> 1)) & 1);
            }
            if (kBlue) {
                blue[col] = static_cast<uint8_t>(c >> 2);
            }
        }
    }
    return ClassCounts{red, green, blue_count};
}

void check_output(const GrayView& view, const ConstRgbView& frame) {
    FW_ASSERT(view.pixels == nullptr || view.same_size(frame.width, frame.height));
}

}  // namespace

uint8_t class_table_entry(Rgb p) { return kTable.bins[table_index(p)]; }

bool classify_kernel_available(ClassifyKernel kernel) {
    switch (kernel) {
        case ClassifyKernel::table: return true;
        case ClassifyKernel::ssse3: return hal::cpu_has_ssse3();
        // (Its tail is the SSSE3 kernel's; every AVX2 CPU has SSSE3.)
        case ClassifyKernel::avx2: return hal::cpu_has_avx2() && hal::cpu_has_ssse3();
    }
    return false;
}

bool select_classify_kernel(ClassifyKernel kernel) {
    if (!classify_kernel_available(kernel)) {
        return false;
    }
    g_kernel = kernel;
    return true;
}

ClassifyKernel selected_classify_kernel() { return g_kernel; }

ClassCounts classify(ConstRgbView frame, const ClassifyOutputs& outputs) {
    check_output(outputs.tape_mask, frame);
    check_output(outputs.blue_mask, frame);
    check_output(outputs.class_image, frame);
    const int which = (outputs.tape_mask.pixels != nullptr ? 1 : 0) | (outputs.blue_mask.pixels != nullptr ? 2 : 0) |
                      (outputs.class_image.pixels != nullptr ? 4 : 0);
    switch (which) {
        case 0: return classify_pass<false, false, false>(frame, outputs);
        case 1: return classify_pass<true, false, false>(frame, outputs);
        case 2: return classify_pass<false, true, false>(frame, outputs);
        case 3: return classify_pass<true, true, false>(frame, outputs);
        case 4: return classify_pass<false, false, true>(frame, outputs);
        case 5: return classify_pass<true, false, true>(frame, outputs);
        case 6: return classify_pass<false, true, true>(frame, outputs);
        default: return classify_pass<true, true, true>(frame, outputs);
    }
}

int classify_blue(ConstRgbView frame, GrayView blue_mask) {
    FW_ASSERT(frame.width <= kMaxWidth);
    FW_ASSERT(blue_mask.pixels != nullptr && blue_mask.same_size(frame.width, frame.height));
    const int width = frame.width;
    int count = 0;
    for (int row = 0; row < frame.height; ++row) {
        uint8_t* const blue = blue_mask.row_pointer(row);
#if B21R_CLASSIFY_X86
        if (g_kernel == ClassifyKernel::avx2) {
            count += blue_row_avx2(frame.row_pointer(row), width, blue);
            continue;
        }
#endif
        // The other kernels: the row's classes, then their blue bit (classify_pass()'s way).
        uint8_t classes[kMaxWidth];
        classify_row(frame.row_pointer(row), width, classes);
        for (int col = 0; col < width; ++col) {
            blue[col] = static_cast<uint8_t>(classes[col] >> 2);
            count += blue[col];
        }
    }
    return count;
}

bool tapes_in_view(const ClassCounts& counts, const TapeViewThresholds& t) {
    if (counts.red <= t.min_red_pixels || counts.green <= t.min_green_pixels) {
        return false;  // eq. 4.3
    }
    // Eq. 4.4 times 1000 * green: 1000 green / RG_th' <= ..., i.e.
    // 1000 * green <= ratio * red and 1000 * red <= ratio * green.
    const int64_t red = counts.red;
    const int64_t green = counts.green;
    return 1000 * green <= t.ratio_permille * red && 1000 * red <= t.ratio_permille * green;
}

}  // namespace vision
}  // namespace app
