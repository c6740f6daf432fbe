// Fuzz target: self-localization on a camera frame (thesis ch. 3-4: colour
// classes, dilation, Xia's thinning, the top view, the Hough transform, the
// pose equations). Whatever the frame holds, the pipeline answers: a pose
// with finite numbers, or found false with a reason.
//
// The input's first byte picks how the rest becomes a 160x120 frame: even,
// raw RGB bytes (repeated to fill the frame); odd, a mosaic of 8x8 blocks,
// one input byte each, whose low two bits say floor, red tape, green tape or
// blue base (the rest shade it), so that tape-like shapes are a few bytes
// away and the fuzzer reaches the Hough and the pose stages.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hal/assert.hpp"
#include "localization/tape_finder.hpp"
#include "vision/image.hpp"

namespace {

using app::vision::kFrameHeight;
using app::vision::kFrameWidth;
using app::vision::Rgb;

app::localization::TapeFinder g_finder;  // about 0.9 MB: static, as in the firmware
Rgb g_frame[kFrameWidth * kFrameHeight];
bool g_configured = false;

constexpr int kBlock_px = 8;

Rgb block_colour(uint8_t byte) {
    const uint8_t shade = static_cast<uint8_t>(byte & 0xFCu);
    switch (byte & 3u) {
        case 0: return Rgb{static_cast<uint8_t>(120 + shade / 4), static_cast<uint8_t>(110 + shade / 4), 100};  // floor
        case 1: return Rgb{static_cast<uint8_t>(150 + shade / 3), 30, 30};   // red tape
        case 2: return Rgb{30, static_cast<uint8_t>(140 + shade / 3), 40};   // green tape
        default: return Rgb{20, 40, static_cast<uint8_t>(150 + shade / 3)};  // blue base
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (!g_configured) {
        FW_ASSERT(g_finder.configure(app::localization::TapeFinderConfig{}));
        g_configured = true;
    }
    if (size < 2) {
        return 0;
    }
    const uint8_t* body = data + 1;
    const size_t body_size = size - 1;
    if ((data[0] & 1u) == 0) {
        for (size_t p = 0; p < static_cast<size_t>(kFrameWidth * kFrameHeight); ++p) {
            g_frame[p] = Rgb{body[(3 * p) % body_size], body[(3 * p + 1) % body_size], body[(3 * p + 2) % body_size]};
        }
    } else {
        const int blocks_across = kFrameWidth / kBlock_px;
        for (int row = 0; row < kFrameHeight; ++row) {
            for (int col = 0; col < kFrameWidth; ++col) {
                const size_t block = static_cast<size_t>((row / kBlock_px) * blocks_across + col / kBlock_px);
                g_frame[row * kFrameWidth + col] = block_colour(body[block % body_size]);
            }
        }
    }
    const app::vision::ConstRgbView view{g_frame, kFrameWidth, kFrameHeight, kFrameWidth};
    const app::localization::TapeFinderResult result = g_finder.find(view);
    if (result.found) {
        FW_ASSERT(std::isfinite(result.pose.x_m) && std::isfinite(result.pose.y_m) &&
                  std::isfinite(result.pose.theta_rad));
    } else {
        FW_ASSERT(result.reason != nullptr && result.reason[0] != '\0');
    }
    return 0;
}
