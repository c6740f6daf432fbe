// The rFLEX device-side frame codec: see rflex_device_codec.hpp.
#include "rflex_device_codec.hpp"

namespace sim {
namespace rflex {

uint8_t checksum(const uint8_t* bytes, size_t length) {
    uint8_t x = 0;
    for (size_t i = 0; i < length; ++i) {
        x = static_cast<uint8_t>(x ^ bytes[i]);
    }
    return x;
}

void FrameDecoder::reset() {
    m_state = State::idle;
    m_length = 0;
    m_garbage_bytes = 0;
}

DecodeResult FrameDecoder::finish() {
    m_state = State::idle;
    const size_t length = m_length;
    m_length = 0;
    // Header + checksum at least, and LEN must account for exactly the rest.
    if (length < kHeader_bytes + 1 || static_cast<size_t>(m_body[3]) != length - kHeader_bytes - 1) {
        return DecodeResult::bad_length;
    }
    if (checksum(m_body, length - 1) != m_body[length - 1]) {
        return DecodeResult::bad_checksum;
    }
    m_frame.port = m_body[0];
    m_frame.id = m_body[1];
    m_frame.opcode = m_body[2];
    m_frame.length = m_body[3];
    for (size_t i = 0; i < m_frame.length; ++i) {
        m_frame.data[i] = m_body[kHeader_bytes + i];
    }
    return DecodeResult::frame;
}

DecodeResult FrameDecoder::push(uint8_t byte) {
    switch (m_state) {
        case State::idle:
            if (byte == kEsc) {
                m_state = State::got_esc;
            } else {
                ++m_garbage_bytes;
            }
            return DecodeResult::none;
        case State::got_esc:
            if (byte == kStx) {
                m_state = State::in_body;
                m_length = 0;
            } else if (byte != kEsc) {  // ESC ESC STX still syncs (fact sheet 2.1 (1))
                m_garbage_bytes += 2;
                m_state = State::idle;
            } else {
                ++m_garbage_bytes;
            }
            return DecodeResult::none;
        case State::in_body:
            if (byte == kEsc) {
                m_state = State::body_esc;
                return DecodeResult::none;
            }
            if (m_length == kMaxBody_bytes) {
                m_state = State::idle;  // longer than any frame can be: lost sync
                m_length = 0;
                return DecodeResult::bad_framing;
            }
            m_body[m_length++] = byte;
            return DecodeResult::none;
        case State::body_esc:
            if (byte == kNul) {  // a stuffed data 0x1B
                if (m_length == kMaxBody_bytes) {
                    m_state = State::idle;
                    m_length = 0;
                    return DecodeResult::bad_framing;
                }
                m_body[m_length++] = kEsc;
                m_state = State::in_body;
                return DecodeResult::none;
            }
            if (byte == kSoh) {  // dropped with its ESC, as the ROS reader does
                m_state = State::in_body;
                return DecodeResult::none;
            }
            if (byte == kEtx) {
                return finish();
            }
            if (byte == kStx) {  // a new frame began before this one ended
                m_state = State::in_body;
                m_length = 0;
                return DecodeResult::bad_framing;
            }
            m_state = State::idle;
            m_length = 0;
            return DecodeResult::bad_framing;
    }
    return DecodeResult::none;
}

size_t encode_frame(const Frame& frame, uint8_t* out, size_t capacity) {
    uint8_t body[kMaxBody_bytes];
    body[0] = frame.port;
    body[1] = frame.id;
    body[2] = frame.opcode;
    body[3] = frame.length;
    for (size_t i = 0; i < frame.length; ++i) {
        body[kHeader_bytes + i] = frame.data[i];
    }
    const size_t body_length = kHeader_bytes + frame.length;
    body[body_length] = checksum(body, body_length);
    size_t n = 0;
    auto put = [&](uint8_t b) {
        if (n < capacity) {
            out[n] = b;
        }
        ++n;
    };
    put(kEsc);
    put(kStx);
    for (size_t i = 0; i <= body_length; ++i) {
        put(body[i]);
        if (body[i] == kEsc) {
            put(kNul);
        }
    }
    put(kEsc);
    put(kEtx);
    return n <= capacity ? n : 0;
}

}  // namespace rflex
}  // namespace sim
