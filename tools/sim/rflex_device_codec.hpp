//! \file rflex_device_codec.hpp
//! The rFLEX controller's side of the frame codec: it decodes what the host
//! sends and encodes what the robot answers (fact sheet sections 2 and 2.1).
//!
//! Written independently of the host driver (drivers/rflex) on purpose: the
//! project's rule is that simulator and driver never share framing code, so
//! one bug cannot hide in both. Tested against the fact sheet's wire bytes.
//!
//! Frame: ESC STX | PORT ID OPCODE LEN DATA[LEN] CHK | ESC ETX, CHK = XOR of
//! PORT..last DATA byte. Multi-byte integers are big-endian.
//!
//! Receive rules (as the ROS reader, fact sheet 2.1 (1)): inside a frame,
//! ESC NUL is a data 0x1B, ESC SOH is dropped, ESC ETX ends the frame, ESC STX
//! restarts (the partial frame is malformed), ESC and anything else makes the
//! frame malformed. Before STX, repeated ESCs are tolerated. A host that sends
//! a raw 0x1B inside its frame therefore usually gets the frame rejected:
//! this is the behaviour behind the drivers' "0x1B velocity" workaround
//! (fact sheet 2.1 (3)).
//!
//! Memory: the decoder holds one frame body (at most 260 bytes); no heap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sim {
namespace rflex {

constexpr uint8_t kEsc = 0x1B;
constexpr uint8_t kStx = 0x02;
constexpr uint8_t kEtx = 0x03;
constexpr uint8_t kNul = 0x00;
constexpr uint8_t kSoh = 0x01;
//! PORT ID OPCODE LEN: the four header bytes before DATA.
constexpr size_t kHeader_bytes = 4;
constexpr size_t kMaxData_bytes = 255;  //!< LEN is one byte
//! Header, data and checksum: what lies between ESC STX and ESC ETX.
constexpr size_t kMaxBody_bytes = kHeader_bytes + kMaxData_bytes + 1;
//! Worst case on the wire: every body byte stuffed, plus the four markers.
constexpr size_t kMaxWireFrame_bytes = 2 * kMaxBody_bytes + 4;

// Ports (fact sheet 3).
constexpr uint8_t kSysPort = 1;
constexpr uint8_t kMotPort = 2;
constexpr uint8_t kJstkPort = 3;
constexpr uint8_t kSonarPort = 4;
constexpr uint8_t kDioPort = 5;
constexpr uint8_t kIrPort = 6;

// Opcodes, per port (fact sheet 3).
constexpr uint8_t kSysLcdDump = 0;
constexpr uint8_t kSysStatus = 1;
constexpr uint8_t kMotAxisSetDir = 7;
constexpr uint8_t kMotAxisSetPos = 8;
constexpr uint8_t kMotSetDefaults = 10;
constexpr uint8_t kMotBrakeSet = 11;
constexpr uint8_t kMotBrakeRelease = 12;
constexpr uint8_t kMotSystemReport = 33;
constexpr uint8_t kMotSystemReportReq = 34;
constexpr uint8_t kJstkGetState = 0;
constexpr uint8_t kSonarRun = 0;
constexpr uint8_t kSonarReport = 2;
constexpr uint8_t kDioReportsReq = 0;
constexpr uint8_t kDioReport = 1;
constexpr uint8_t kIrRun = 0;
constexpr uint8_t kIrReport = 1;

//! A frame as decoded (checksum verified) or to be encoded.
struct Frame {
    uint8_t port;
    uint8_t id;
    uint8_t opcode;
    uint8_t length;  //!< number of DATA bytes
    uint8_t data[kMaxData_bytes];
};

enum class DecodeResult : uint8_t {
    none,          //!< byte consumed, no frame finished
    frame,         //!< a complete frame with a good checksum: see frame()
    bad_checksum,  //!< a complete frame whose XOR is wrong
    bad_length,    //!< LEN disagrees with the bytes between STX and ETX
    bad_framing,   //!< ESC + unexpected byte, a restart mid-frame, or an overlong body
};

//! Byte-at-a-time decoder of host frames.
class FrameDecoder {
   public:
    void reset();
    //! Feeds one byte; returns what it completed.
    DecodeResult push(uint8_t byte);
    //! The last frame for which push returned DecodeResult::frame.
    const Frame& frame() const { return m_frame; }
    //! Bytes seen outside any frame (line noise before an ESC STX).
    uint32_t garbage_bytes() const { return m_garbage_bytes; }

   private:
    enum class State : uint8_t { idle, got_esc, in_body, body_esc, };
    DecodeResult finish();
    State m_state = State::idle;
    uint8_t m_body[kMaxBody_bytes] = {};
    size_t m_length = 0;
    Frame m_frame = {};
    uint32_t m_garbage_bytes = 0;
};

//! XOR of `length` bytes (the rFLEX "CRC", fact sheet 2).
uint8_t checksum(const uint8_t* bytes, size_t length);

//! Encodes a frame as the rFLEX sends it: every 0x1B between STX and ETX
//! (header, data or checksum) is followed by 0x00 (fact sheet 2.1 (2)).
//! \return the number of bytes written, or 0 if `capacity` is too small.
size_t encode_frame(const Frame& frame, uint8_t* out, size_t capacity);

// Big-endian field helpers.
inline void put_u32(uint8_t* p, uint32_t v) {
    p[0] = static_cast<uint8_t>(v >> 24);
    p[1] = static_cast<uint8_t>(v >> 16);
    p[2] = static_cast<uint8_t>(v >> 8);
    p[3] = static_cast<uint8_t>(v);
}
inline void put_u16(uint8_t* p, uint16_t v) {
    p[0] = static_cast<uint8_t>(v >> 8);
    p[1] = static_cast<uint8_t>(v);
}
inline uint32_t get_u32(const uint8_t* p) {
    return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
           (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}
inline uint16_t get_u16(const uint8_t* p) {
    return static_cast<uint16_t>((static_cast<unsigned>(p[0]) << 8) | static_cast<unsigned>(p[1]));
}

}  // namespace rflex
}  // namespace sim
