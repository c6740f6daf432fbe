// Colour classes by lookup table: see classify.hpp.
#include "vision/classify.hpp"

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

inline uint8_t class_of(const Rgb& p) {
    const uint8_t entry = kTable.bins[table_index(p)];
    return __builtin_expect((entry & kClassMixed) != 0, 0) ? classify_pixel(p) : entry;
}

// The three counts packed in one word per row: red in bits 0-9, green in
// 10-19, blue in 20-29 (a row has at most kMaxWidth = 640 < 1024 pixels).
inline uint32_t packed_increment(uint8_t c) {
    return static_cast<uint32_t>((c & kClassRed) | ((c & kClassGreen) << 9) | ((c & kClassBlue) << 18));
}
constexpr uint32_t kPackedField = 0x3FF;

// The pass, specialised on which outputs are wanted so the inner loop has
// no per-pixel test of that.
template <bool kTape, bool kBlue, bool kClasses>
ClassCounts classify_pass(ConstRgbView frame, const ClassifyOutputs& out) {
    // Counters in registers: no store-to-load chain through memory per pixel.
    FW_ASSERT(frame.width <= kMaxWidth);
    int red = 0;
    int green = 0;
    int blue_count = 0;
    for (int row = 0; row < frame.height; ++row) {
        const Rgb* in = frame.row_pointer(row);
        uint8_t* tape = kTape ? out.tape_mask.row_pointer(row) : nullptr;
        uint8_t* blue = kBlue ? out.blue_mask.row_pointer(row) : nullptr;
        uint8_t* classes = kClasses ? out.class_image.row_pointer(row) : nullptr;
        uint32_t packed = 0;
        for (int col = 0; col < frame.width; ++col) {
            const uint8_t c = class_of(in[col]);
            packed += packed_increment(c);
            if (kTape) {
                tape[col] = static_cast<uint8_t>((c | (c >> 1)) & 1);
            }
            if (kBlue) {
                blue[col] = static_cast<uint8_t>(c >> 2);
            }
            if (kClasses) {
                classes[col] = c;
            }
        }
        red += static_cast<int>(packed & kPackedField);
        green += static_cast<int>((packed >> 10) & kPackedField);
        blue_count += static_cast<int>((packed >> 20) & kPackedField);
    }
    return ClassCounts{red, green, blue_count};
}

void check_output(const GrayView& view, const ConstRgbView& frame) {
    FW_ASSERT(view.pixels == nullptr || view.same_size(frame.width, frame.height));
}

}  // namespace

uint8_t class_table_entry(Rgb p) { return kTable.bins[table_index(p)]; }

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
