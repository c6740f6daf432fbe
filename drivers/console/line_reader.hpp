//! \file line_reader.hpp
//! Assembles console input into command lines, the way ordinary serial
//! terminals (picocom, minicom, screen) and pipes send it.
//!
//! A line ends with CR, LF or CR LF (the LF after a CR is swallowed, so CR LF
//! gives one line, not one and an empty one). Backspace (BS, 0x08) and DEL
//! (0x7F, what most terminals send for the backspace key) erase the last
//! character. Escape sequences (arrow and function keys) are skipped whole;
//! other control characters are ignored; a tab counts as a space.
//! A line longer than kMaxLine_chars is discarded up to its end and reported
//! as overflow, so a half-line is never taken for a command.
#pragma once

#include <cstddef>

namespace drv {

class LineReader {
public:
    static constexpr size_t kMaxLine_chars = 160;

    enum class Event {
        none,      //!< keep feeding
        line,      //!< line() holds a complete line (without its ending)
        overflow,  //!< a too-long line ended and was discarded
    };

    LineReader();

    //! Feeds one received character.
    Event feed(char c);

    //! The last complete line, NUL-terminated; valid until the next feed().
    const char* line() const { return m_line; }

    //! What an echoing terminal should show for the last character fed:
    //! the character itself, "\b \b" for an erase, "\r\n" for a line end, or
    //! "" when nothing changed on screen.
    const char* echo() const { return m_echo; }

private:
    char m_buffer[kMaxLine_chars + 1];
    char m_line[kMaxLine_chars + 1];
    char m_echo_char[2];
    const char* m_echo;
    size_t m_length;
    bool m_overflowed;
    bool m_last_was_cr;
    enum class Escape : unsigned char { none, after_escape, in_sequence, };
    Escape m_escape;
};

}  // namespace drv
