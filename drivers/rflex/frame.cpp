// rFLEX frames: see frame.hpp and fact sheet sections 2 and 2.1.
#include "rflex/frame.hpp"

#include <cstring>

namespace drv {
namespace rflex {

uint8_t frame_checksum(uint8_t port, uint8_t id, uint8_t opcode, const uint8_t* data, size_t length) {
    uint8_t x = static_cast<uint8_t>(port ^ id ^ opcode ^ static_cast<uint8_t>(length));
    for (size_t i = 0; i < length; ++i) {
        x = static_cast<uint8_t>(x ^ data[i]);
    }
    return x;
}

size_t encode_frame(uint8_t port, uint8_t id, uint8_t opcode, const uint8_t* data, size_t length, uint8_t* out,
                    size_t capacity) {
    const size_t size = length + kFrameOverhead_bytes;
    if (length > kMaxData_bytes || capacity < size) {
        return 0;
    }
    out[0] = kEsc;
    out[1] = kStx;
    out[2] = port;
    out[3] = id;
    out[4] = opcode;
    out[5] = static_cast<uint8_t>(length);
    if (length > 0) {
        std::memcpy(out + 6, data, length);
    }
    out[6 + length] = frame_checksum(port, id, opcode, data, length);
    out[7 + length] = kEsc;
    out[8 + length] = kEtx;
    return size;
}

void put_u16(uint8_t* at, uint16_t value) {
    at[0] = static_cast<uint8_t>(value >> 8);
    at[1] = static_cast<uint8_t>(value);
}

void put_u32(uint8_t* at, uint32_t value) {
    at[0] = static_cast<uint8_t>(value >> 24);
    at[1] = static_cast<uint8_t>(value >> 16);
    at[2] = static_cast<uint8_t>(value >> 8);
    at[3] = static_cast<uint8_t>(value);
}

uint16_t get_u16(const uint8_t* at) { return static_cast<uint16_t>((at[0] << 8) | at[1]); }

uint32_t get_u32(const uint8_t* at) {
    return (static_cast<uint32_t>(at[0]) << 24) | (static_cast<uint32_t>(at[1]) << 16) |
           (static_cast<uint32_t>(at[2]) << 8) | static_cast<uint32_t>(at[3]);
}

int32_t get_s32(const uint8_t* at) { return static_cast<int32_t>(get_u32(at)); }

// ---- the decoder ------------------------------------------------------------------

FrameDecoder::FrameDecoder()
    : m_state(State::hunt),
      m_body{},
      m_body_bytes(0),
      m_expected_bytes(0),
      m_raw_bytes(0),
      m_garbage_untaken(0),
      m_frame{},
      m_counters{} {}

void FrameDecoder::reset_state() {
    m_state = State::hunt;
    m_body_bytes = 0;
    m_expected_bytes = 0;
    m_raw_bytes = 0;
}

void FrameDecoder::add_garbage(uint32_t bytes) {
    m_counters.garbage_bytes += bytes;
    m_garbage_untaken += bytes;
}

uint32_t FrameDecoder::take_garbage_bytes() {
    const uint32_t n = m_garbage_untaken;
    m_garbage_untaken = 0;
    return n;
}

void FrameDecoder::start_frame() {
    m_state = State::body;
    m_body_bytes = 0;
    m_expected_bytes = 0;
    m_raw_bytes = 2;  // ESC STX
}

void FrameDecoder::drop_frame(uint32_t* counter, uint32_t garbage) {
    ++*counter;
    add_garbage(garbage);
    m_state = State::hunt;
}

void FrameDecoder::append(uint8_t byte) {
    // m_body_bytes < m_expected_bytes (or < 4 before LEN is known), so the
    // body never outgrows kMaxBody_bytes: LEN + 5 <= 260.
    m_body[m_body_bytes++] = byte;
    if (m_body_bytes == kHeaderFields_bytes) {
        m_expected_bytes = kHeaderFields_bytes + static_cast<size_t>(m_body[3]) + 1;
    }
    m_state = (m_expected_bytes != 0 && m_body_bytes == m_expected_bytes) ? State::end : State::body;
}

FrameDecoder::Event FrameDecoder::complete() {
    m_state = State::hunt;
    m_frame.port = m_body[0];
    m_frame.id = m_body[1];
    m_frame.opcode = m_body[2];
    m_frame.length = m_body[3];
    std::memcpy(m_frame.data, m_body + kHeaderFields_bytes, m_frame.length);
    m_frame.checksum = m_body[kHeaderFields_bytes + m_frame.length];
    m_frame.checksum_ok =
        m_frame.checksum == frame_checksum(m_frame.port, m_frame.id, m_frame.opcode, m_frame.data, m_frame.length);
    if (m_frame.checksum_ok) {
        ++m_counters.frames_ok;
    } else {
        ++m_counters.checksum_errors;
    }
    return Event::frame;
}

FrameDecoder::Event FrameDecoder::step(uint8_t byte, bool* again) {
    *again = false;
    switch (m_state) {
        case State::hunt:
            if (byte == kEsc) {
                m_state = State::hunt_esc;
            } else {
                add_garbage(1);
            }
            return Event::none;
        case State::hunt_esc:
            if (byte == kStx) {
                start_frame();
            } else if (byte == kEsc) {
                add_garbage(1);  // ESC ESC STX still syncs (ROS): only the first ESC is garbage
            } else {
                add_garbage(2);
                m_state = State::hunt;
            }
            return Event::none;
        case State::body:
            ++m_raw_bytes;
            if (byte == kEsc) {
                m_state = State::body_esc;
            } else {
                append(byte);
            }
            return Event::none;
        case State::body_esc:
            ++m_raw_bytes;
            switch (byte) {
                case kNul: append(kEsc); return Event::none;
                case kSoh: m_state = State::body; return Event::none;
                case kStx:  // another frame starts inside this one: this one is cut short
                    drop_frame(&m_counters.truncated_frames, m_raw_bytes - 2);
                    start_frame();
                    return Event::none;
                case kEtx: drop_frame(&m_counters.truncated_frames, m_raw_bytes); return Event::none;
                default:
                    drop_frame(&m_counters.truncated_frames, m_raw_bytes - 1);
                    *again = true;
                    return Event::none;
            }
        case State::end:
            ++m_raw_bytes;
            if (byte == kEsc) {
                m_state = State::end_esc;
            } else {
                drop_frame(&m_counters.oversized_frames, m_raw_bytes - 1);
                *again = true;
            }
            return Event::none;
        case State::end_esc:
            ++m_raw_bytes;
            switch (byte) {
                case kEtx: return complete();
                case kSoh: m_state = State::end; return Event::none;
                case kStx:
                    drop_frame(&m_counters.oversized_frames, m_raw_bytes - 2);
                    start_frame();
                    return Event::none;
                default:  // ESC NUL would be data past LEN; anything else is no end marker
                    drop_frame(&m_counters.oversized_frames, m_raw_bytes - 1);
                    *again = true;
                    return Event::none;
            }
    }
    return Event::none;
}

FrameDecoder::Event FrameDecoder::feed(uint8_t byte) {
    bool again = false;
    const Event event = step(byte, &again);
    if (again) {
        // The frame was dropped and the state is hunt, where step() never
        // asks again: at most two steps per byte, no recursion.
        return step(byte, &again);
    }
    return event;
}

void FrameDecoder::finish() {
    if (m_state == State::hunt_esc) {
        add_garbage(1);
    } else if (m_state != State::hunt) {
        ++m_counters.truncated_frames;
        add_garbage(m_raw_bytes);
    }
    reset_state();
}

}  // namespace rflex
}  // namespace drv
