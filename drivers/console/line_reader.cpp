// Console line assembly: see line_reader.hpp.
#include "console/line_reader.hpp"

#include <cstring>

namespace drv {
namespace {

constexpr char kBackspace = 0x08;
constexpr char kDelete = 0x7F;
constexpr char kSpace = ' ';
constexpr char kEscape = 0x1B;
// A CSI or SS3 sequence ends with a final byte in 0x40..0x7E (ECMA-48).
constexpr unsigned char kFinalByteFirst = 0x40;
constexpr unsigned char kFinalByteLast = 0x7E;

}  // namespace

LineReader::LineReader()
    : m_buffer{},
      m_line{},
      m_echo_char{},
      m_echo(""),
      m_length(0),
      m_overflowed(false),
      m_last_was_cr(false),
      m_escape(Escape::none) {}

LineReader::Event LineReader::feed(char c) {
    m_echo = "";
    // Arrow and function keys arrive as ESC [ ... or ESC O ...: skip them
    // whole, or their letters would end up in the command.
    if (m_escape == Escape::after_escape) {
        m_escape = (c == '[' || c == 'O') ? Escape::in_sequence : Escape::none;
        return Event::none;
    }
    if (m_escape == Escape::in_sequence) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte >= kFinalByteFirst && byte <= kFinalByteLast) {
            m_escape = Escape::none;
        }
        return Event::none;
    }
    if (c == kEscape) {
        m_escape = Escape::after_escape;
        return Event::none;
    }
    const bool swallow_lf = (c == '\n' && m_last_was_cr);
    m_last_was_cr = (c == '\r');
    if (swallow_lf) {
        return Event::none;
    }
    if (c == '\r' || c == '\n') {
        m_echo = "\r\n";
        const bool overflowed = m_overflowed;
        m_buffer[m_length] = '\0';
        std::memcpy(m_line, m_buffer, m_length + 1);
        m_length = 0;
        m_overflowed = false;
        return overflowed ? Event::overflow : Event::line;
    }
    if (c == kBackspace || c == kDelete) {
        if (m_length > 0 && !m_overflowed) {
            --m_length;
            m_echo = "\b \b";
        }
        return Event::none;
    }
    if (c == '\t') {
        c = kSpace;
    }
    if (static_cast<unsigned char>(c) < 0x20) {
        return Event::none;  // other control characters (a terminal's stray ^C, ^[) carry no command
    }
    if (m_length >= kMaxLine_chars) {
        m_overflowed = true;
        return Event::none;
    }
    m_buffer[m_length++] = c;
    m_echo_char[0] = c;
    m_echo_char[1] = '\0';
    m_echo = m_echo_char;
    return Event::none;
}

}  // namespace drv
