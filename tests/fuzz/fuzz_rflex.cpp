// Fuzz target: the rFLEX byte stream (drivers/rflex). Any bytes off the
// serial line are framed without overrunning a buffer; every frame with a
// good checksum and no 0x1B encodes back to bytes that decode to the same frame; the
// report parsers accept or refuse every frame without reading past its data.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/assert.hpp"
#include "rflex/frame.hpp"
#include "rflex/reports.hpp"

namespace {

// The host's encoder stuffs nothing (the rFLEX's own parser mishandles a
// stuffed 0x1B: ../shared/docs/rflex-protocol.md section 2.1; the commands
// keep their values 0x1B-free instead), so only a frame with no 0x1B in its
// body can go round.
bool escape_free(const drv::rflex::Frame& frame) {
    const uint8_t header[] = {frame.port, frame.id, frame.opcode, frame.length, frame.checksum};
    return std::memchr(header, drv::rflex::kEsc, sizeof header) == nullptr &&
           std::memchr(frame.data, drv::rflex::kEsc, frame.length) == nullptr;
}

void check_round_trip(const drv::rflex::Frame& frame) {
    uint8_t wire[2 * (drv::rflex::kMaxData_bytes + 8) + 8];
    const size_t length =
        drv::rflex::encode_frame(frame.port, frame.id, frame.opcode, frame.data, frame.length, wire, sizeof wire);
    FW_ASSERT(length > 0);
    drv::rflex::FrameDecoder decoder;
    int frames = 0;
    for (size_t k = 0; k < length; ++k) {
        if (decoder.feed(wire[k]) == drv::rflex::FrameDecoder::Event::frame) {
            const drv::rflex::Frame& again = decoder.frame();
            FW_ASSERT(again.checksum_ok && again.port == frame.port && again.id == frame.id &&
                      again.opcode == frame.opcode && again.length == frame.length &&
                      std::memcmp(again.data, frame.data, frame.length) == 0);
            ++frames;
        }
    }
    FW_ASSERT(frames == 1);
}

void parse_every_report(const drv::rflex::Frame& frame) {
    drv::rflex::MotReport mot{};
    drv::rflex::SysStatus sys{};
    drv::rflex::SonarReport sonar{};
    drv::rflex::DioReport dio{};
    drv::rflex::IrReport ir{};
    (void)drv::rflex::parse_mot_report(frame, &mot);
    (void)drv::rflex::parse_sys_status(frame, &sys);
    if (drv::rflex::parse_sonar_report(frame, &sonar)) {
        FW_ASSERT(sonar.count <= drv::rflex::kMaxSonarRecords);
    }
    (void)drv::rflex::parse_dio_report(frame, &dio);
    if (drv::rflex::parse_ir_report(frame, &ir)) {
        FW_ASSERT(ir.banks <= drv::rflex::kMaxIrBlocks);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    drv::rflex::FrameDecoder decoder;
    uint64_t frames = 0;
    for (size_t k = 0; k < size; ++k) {
        if (decoder.feed(data[k]) == drv::rflex::FrameDecoder::Event::frame) {
            ++frames;
            const drv::rflex::Frame& frame = decoder.frame();
            FW_ASSERT(frame.length <= drv::rflex::kMaxData_bytes);
            if (frame.checksum_ok && escape_free(frame)) {
                check_round_trip(frame);
            }
            parse_every_report(frame);
        }
    }
    decoder.finish();
    const drv::rflex::FrameDecoder::Counters& c = decoder.counters();
    FW_ASSERT(c.frames_ok + c.checksum_errors == frames);
    FW_ASSERT(c.garbage_bytes <= size);
    return 0;
}
