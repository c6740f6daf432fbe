// Fuzz target: the console's line reader (drivers/console), which takes
// whatever a serial terminal sends: lines come out NUL-terminated and no
// longer than the reader holds, whatever the bytes, escapes and erases.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "console/line_reader.hpp"
#include "hal/assert.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    drv::LineReader reader;
    for (size_t k = 0; k < size; ++k) {
        const drv::LineReader::Event event = reader.feed(static_cast<char>(data[k]));
        FW_ASSERT(reader.echo() != nullptr && std::strlen(reader.echo()) <= 3);
        if (event == drv::LineReader::Event::line) {
            const char* line = reader.line();
            const void* end = std::memchr(line, '\0', drv::LineReader::kMaxLine_chars + 1);
            FW_ASSERT(end != nullptr);
            FW_ASSERT(std::strchr(line, '\r') == nullptr && std::strchr(line, '\n') == nullptr);
        }
    }
    return 0;
}
