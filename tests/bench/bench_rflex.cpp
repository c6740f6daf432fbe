// Benchmark of the rFLEX decoder: one second of the robot's typical traffic
// (odometry pairs, sonar and DIO reports at 10 Hz), decoded byte by byte.
#include <cstddef>
#include <cstdint>

#include "bench.hpp"
#include "rflex/commands.hpp"
#include "rflex/frame.hpp"

namespace {

constexpr size_t kStream_bytes = 4096;
uint8_t g_stream[kStream_bytes];
size_t g_stream_length = 0;
volatile uint32_t g_frames;

void append(const uint8_t* bytes, size_t n) {
    for (size_t i = 0; i < n && g_stream_length < kStream_bytes; ++i) {
        g_stream[g_stream_length++] = bytes[i];
    }
}

void build_stream() {
    g_stream_length = 0;
    uint8_t frame[drv::rflex::kMaxFrame_bytes];
    uint8_t mot[25] = {};
    uint8_t sonar[8 + 3 * 8] = {};
    uint8_t dio[7] = {};
    while (g_stream_length + 200 < kStream_bytes) {
        mot[8] = 0;
        append(frame, drv::rflex::encode_frame(2, 0, 33, mot, sizeof mot, frame, sizeof frame));
        mot[8] = 1;
        append(frame, drv::rflex::encode_frame(2, 0, 33, mot, sizeof mot, frame, sizeof frame));
        append(frame, drv::rflex::encode_frame(4, 0, 2, sonar, sizeof sonar, frame, sizeof frame));
        append(frame, drv::rflex::encode_frame(5, 0, 1, dio, sizeof dio, frame, sizeof frame));
    }
}

void bench_decode() {
    build_stream();
    static drv::rflex::FrameDecoder decoder;
    const double ns_per_stream = bench::median_ns_per_call(15, 200, [] {
        uint32_t frames = 0;
        for (size_t i = 0; i < g_stream_length; ++i) {
            if (decoder.feed(g_stream[i]) == drv::rflex::FrameDecoder::Event::frame) {
                ++frames;
            }
        }
        g_frames = frames;
    });
    bench::report("rflex decoder, per byte (ns)", ns_per_stream / static_cast<double>(g_stream_length), "ns");
}

}  // namespace

B21R_BENCHMARK("rflex/decode", bench_decode);
