// The smoothed-image threshold: see threshold.hpp.
#include "vision/threshold.hpp"

#include <cstdint>

#include "vision/filters.hpp"

namespace app {
namespace vision {

void threshold_smoothed(ConstGrayView original, ConstGrayView smoothed, int offset, GrayView out) {
    FW_ASSERT(smoothed.same_size(original.width, original.height) && out.same_size(original.width, original.height));
    for (int row = 0; row < original.height; ++row) {
        const uint8_t* o = original.row_pointer(row);
        const uint8_t* s = smoothed.row_pointer(row);
        uint8_t* t = out.row_pointer(row);
        for (int col = 0; col < original.width; ++col) {
            t[col] = o[col] <= s[col] + offset ? 1 : 0;  // eq. 2.13
        }
    }
}

void threshold_against_mean(ConstGrayView original, int offset, GrayView scratch, GrayView out) {
    mean3x3(original, scratch);
    threshold_smoothed(original, as_const(scratch), offset, out);
}

}  // namespace vision
}  // namespace app
