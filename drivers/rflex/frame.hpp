//! \file frame.hpp
//! rFLEX frames: the encoder and a byte-at-a-time streaming decoder.
//!
//! Wire layout (fact sheet section 2):
//!   ESC STX | PORT ID OPCODE LEN | DATA (LEN bytes) | CHECKSUM | ESC ETX
//! CHECKSUM is the XOR of PORT .. the last DATA byte. Multi-byte fields are
//! big-endian (put_u32/get_u32 below).
//!
//! Receive (section 2.1, as the ROS reader does): inside a frame ESC NUL is a
//! data byte 0x1B, ESC SOH is dropped, ESC ETX ends the frame. The decoder
//! also knows the frame's length from LEN, so it can tell a truncated frame
//! (ESC ETX too early) from an oversized one (no ESC ETX where LEN says it
//! must be). ESC STX anywhere starts a new frame, so a broken frame never
//! swallows the good one after it. Any other byte after an ESC inside a frame
//! is a framing error: the frame is dropped (counted as truncated) and the
//! byte is looked at again as a possible start.
//!
//! Send: the encoder copies bytes raw, as every reference driver does; the
//! command layer (commands.hpp) guarantees there is no 0x1B to copy.
//!
//! Memory: the decoder owns one frame body (260 bytes) and a Frame (~262
//! bytes); nothing else. Calling rate: once per received byte.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rflex/protocol.hpp"

namespace drv {
namespace rflex {

//! One decoded frame.
struct Frame {
    uint8_t port;
    uint8_t id;
    uint8_t opcode;
    uint8_t length;                //!< LEN: bytes of data
    uint8_t data[kMaxData_bytes];  //!< un-stuffed DATA
    uint8_t checksum;              //!< as received
    bool checksum_ok;              //!< checksum == XOR of PORT .. DATA
};

//! XOR of port, id, opcode, the length byte and `length` data bytes (section 2).
uint8_t frame_checksum(uint8_t port, uint8_t id, uint8_t opcode, const uint8_t* data, size_t length);

//! Writes ESC STX PORT ID OPCODE LEN DATA CHECKSUM ESC ETX into `out`, with
//! no escaping. Returns the frame's size (length + 9), or 0 when `length`
//! exceeds 255 or `capacity` is too small (nothing is written then).
size_t encode_frame(uint8_t port, uint8_t id, uint8_t opcode, const uint8_t* data, size_t length, uint8_t* out,
                    size_t capacity);

//! Big-endian field access (section 2, "Endianness").
void put_u16(uint8_t* at, uint16_t value);
void put_u32(uint8_t* at, uint32_t value);
uint16_t get_u16(const uint8_t* at);
uint32_t get_u32(const uint8_t* at);
//! A 32-bit field read as two's-complement signed (odometry counts go negative).
int32_t get_s32(const uint8_t* at);

class FrameDecoder {
public:
    enum class Event : uint8_t {
        none,   //!< keep feeding
        frame,  //!< frame() holds a complete frame (check its checksum_ok)
    };

    struct Counters {
        uint32_t frames_ok;         //!< complete frames with a good checksum
        uint32_t checksum_errors;   //!< complete frames with a bad checksum
        uint32_t truncated_frames;  //!< ended (ESC ETX, ESC STX, a bad escape, end of input) before LEN said
        uint32_t oversized_frames;  //!< no ESC ETX where LEN said the frame ends
        uint64_t garbage_bytes;     //!< wire bytes that were not part of a complete frame
    };

    FrameDecoder();

    //! Feeds one received byte.
    Event feed(uint8_t byte);

    //! The last complete frame; valid until the next feed().
    const Frame& frame() const { return m_frame; }

    //! End of input: a frame in progress becomes garbage (counted truncated).
    void finish();

    //! Garbage bytes seen since the last call (for tools that report runs of
    //! garbage between frames). After Event::frame, they all precede that frame.
    uint32_t take_garbage_bytes();

    const Counters& counters() const { return m_counters; }

    //! Forgets a frame in progress (its bytes are not counted); keeps the counters.
    void reset_state();

private:
    //! PORT ID OPCODE LEN + 255 data + CHECKSUM.
    static constexpr size_t kMaxBody_bytes = kHeaderFields_bytes + kMaxData_bytes + 1;

    enum class State : uint8_t {
        hunt,      //!< looking for ESC
        hunt_esc,  //!< ESC seen, looking for STX
        body,      //!< inside a frame
        body_esc,  //!< inside a frame, after an ESC
        end,       //!< every body byte is in; ESC ETX must follow
        end_esc,   //!< ESC seen where the end was expected
    };

    // One step of the state machine; sets *again when `byte` must be looked
    // at once more from the hunt state (after a frame was dropped).
    Event step(uint8_t byte, bool* again);
    void start_frame();
    void append(uint8_t byte);
    void drop_frame(uint32_t* counter, uint32_t garbage);
    Event complete();
    void add_garbage(uint32_t bytes);

    State m_state;
    uint8_t m_body[kMaxBody_bytes];
    size_t m_body_bytes;      //!< un-stuffed body bytes so far
    size_t m_expected_bytes;  //!< body size LEN + 5, known once LEN is in (0 before)
    uint32_t m_raw_bytes;     //!< wire bytes of the frame in progress, from its ESC STX
    uint32_t m_garbage_untaken;
    Frame m_frame;
    Counters m_counters;
};

}  // namespace rflex
}  // namespace drv
