// Console line assembly as serial terminals and pipes send it.
#include <CppUTest/TestHarness.h>

#include <string>
#include <vector>

#include "console/line_reader.hpp"

namespace {

// Feeds `input`; returns the complete lines, with "<overflow>" for a line
// that was too long.
std::vector<std::string> lines_of(drv::LineReader& reader, const std::string& input) {
    std::vector<std::string> lines;
    for (char c : input) {
        const drv::LineReader::Event event = reader.feed(c);
        if (event == drv::LineReader::Event::line) {
            lines.emplace_back(reader.line());
        } else if (event == drv::LineReader::Event::overflow) {
            lines.emplace_back("<overflow>");
        }
    }
    return lines;
}

}  // namespace

TEST_GROUP(LineReader) {
    drv::LineReader reader;
};

TEST(LineReader, EndsALineAtLf) {
    const auto lines = lines_of(reader, "status\n");
    LONGS_EQUAL(1, lines.size());
    STRCMP_EQUAL("status", lines[0].c_str());
}

TEST(LineReader, EndsALineAtCr) {
    const auto lines = lines_of(reader, "status\r");
    LONGS_EQUAL(1, lines.size());
    STRCMP_EQUAL("status", lines[0].c_str());
}

TEST(LineReader, TakesCrLfAsOneLineEnd) {
    const auto lines = lines_of(reader, "help\r\nstats\r\n");
    LONGS_EQUAL(2, lines.size());
    STRCMP_EQUAL("help", lines[0].c_str());
    STRCMP_EQUAL("stats", lines[1].c_str());
}

TEST(LineReader, TakesTwoCrsAsTwoLines) {
    const auto lines = lines_of(reader, "a\r\r");
    LONGS_EQUAL(2, lines.size());
    STRCMP_EQUAL("", lines[1].c_str());
}

TEST(LineReader, TakesLfLfAsALineAndAnEmptyLine) {
    const auto lines = lines_of(reader, "a\n\n");
    LONGS_EQUAL(2, lines.size());
    STRCMP_EQUAL("", lines[1].c_str());
}

TEST(LineReader, BackspaceAndDeleteEraseTheLastCharacter) {
    const auto lines = lines_of(reader, "stast\x08\x7Fts\n");
    STRCMP_EQUAL("stats", lines[0].c_str());
}

TEST(LineReader, BackspaceOnAnEmptyLineDoesNothing) {
    const auto lines = lines_of(reader, "\x7F\x7Fgo\n");
    STRCMP_EQUAL("go", lines[0].c_str());
}

TEST(LineReader, EchoesTypedCharactersErasesAndLineEnds) {
    reader.feed('g');
    STRCMP_EQUAL("g", reader.echo());
    reader.feed('\x7F');
    STRCMP_EQUAL("\b \b", reader.echo());
    reader.feed('\x7F');
    STRCMP_EQUAL("", reader.echo());  // nothing left to erase
    reader.feed('\r');
    STRCMP_EQUAL("\r\n", reader.echo());
}

TEST(LineReader, SkipsArrowKeyEscapeSequences) {
    const auto lines = lines_of(reader, "st\x1b[Aat\x1bOBus\x1b[1;5C\n");
    STRCMP_EQUAL("status", lines[0].c_str());
}

TEST(LineReader, IgnoresOtherControlCharactersAndTurnsTabsIntoSpaces) {
    const auto lines = lines_of(reader, "goal\t1\x01 2\n");
    STRCMP_EQUAL("goal 1 2", lines[0].c_str());
}

TEST(LineReader, DiscardsAnOverlongLineWholeAndReportsIt) {
    const std::string too_long(drv::LineReader::kMaxLine_chars + 1, 'x');
    const auto lines = lines_of(reader, too_long + "\nstop\n");
    LONGS_EQUAL(2, lines.size());
    STRCMP_EQUAL("<overflow>", lines[0].c_str());
    STRCMP_EQUAL("stop", lines[1].c_str());  // the next line is whole again
}

TEST(LineReader, AcceptsALineOfExactlyTheMaximumLength) {
    const std::string longest(drv::LineReader::kMaxLine_chars, 'x');
    const auto lines = lines_of(reader, longest + "\n");
    STRCMP_EQUAL(longest.c_str(), lines[0].c_str());
}
