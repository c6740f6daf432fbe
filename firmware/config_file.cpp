// The --config file format: see config_file.hpp.
#include "config_file.hpp"

#include <cstdio>
#include <cstring>

namespace fw {
namespace {

constexpr size_t kMaxLine_chars = 256;
constexpr size_t kMaxKey_chars = 64;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// `what` is a format with one %s for `detail`.
ConfigError error_at(const char* file_name, unsigned line, const char* what, const char* detail) {
    ConfigError error{true, line, {}};
    char text[128];
    (void)std::snprintf(text, sizeof text, what, detail);
    (void)std::snprintf(error.message, sizeof error.message, "%s:%u: %s", file_name, line, text);
    return error;
}

}  // namespace

ConfigError parse_config_text(const char* file_name, const char* text, size_t length) {
    unsigned line_number = 0;
    size_t position = 0;
    while (position < length) {
        ++line_number;
        size_t end = position;
        while (end < length && text[end] != '\n') {
            ++end;
        }
        if (end - position > kMaxLine_chars) {
            return error_at(file_name, line_number, "line too long (over %s characters)", "256");
        }
        // Trim the comment and the surrounding blanks.
        size_t first = position;
        size_t last = end;
        for (size_t i = position; i < end; ++i) {
            if (text[i] == '#') {
                last = i;
                break;
            }
        }
        while (first < last && is_space(text[first])) {
            ++first;
        }
        while (last > first && is_space(text[last - 1])) {
            --last;
        }
        position = end + 1;
        if (first == last) {
            continue;
        }
        size_t key_end = first;
        while (key_end < last && text[key_end] != '=' && !is_space(text[key_end])) {
            ++key_end;
        }
        char key[kMaxKey_chars + 1] = {};
        const size_t key_length = key_end - first < kMaxKey_chars ? key_end - first : kMaxKey_chars;
        std::memcpy(key, text + first, key_length);
        size_t equals = key_end;
        while (equals < last && is_space(text[equals])) {
            ++equals;
        }
        if (equals >= last || text[equals] != '=') {
            return error_at(file_name, line_number, "expected 'key = value' after '%s'", key);
        }
        // No parameter exists yet, so every key is unknown (see the header).
        return error_at(file_name, line_number, "unknown key '%s'", key);
    }
    return ConfigError{false, 0, {}};
}

}  // namespace fw
