// Fuzz target: the --config file parser (firmware/parameters.cpp). A refused
// file changes nothing (its message names the file and line); an accepted one
// prints back (config_writer) to a text that loads to the same parameters.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "config_writer.hpp"
#include "hal/assert.hpp"
#include "parameters.hpp"

namespace {

constexpr size_t kText_bytes = 64 * 1024;
char g_before[kText_bytes];
char g_after[kText_bytes];
char g_reloaded[kText_bytes];

// Every parameter as the config file would say it, one line each.
size_t print_all(const fw::Parameters& parameters, char* out, size_t capacity) {
    size_t count = 0;
    const fw::ParamSpec* table = fw::parameter_table(&count);
    size_t used = 0;
    for (size_t k = 0; k < count; ++k) {
        used += fw::format_config_entry(parameters, table[k], out + used, capacity - used);
        FW_ASSERT(used < capacity);
    }
    out[used] = '\0';
    return used;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size > kText_bytes) {
        return 0;  // the loader refuses files over 64 KiB before parsing
    }
    fw::Parameters parameters;
    const size_t before = print_all(parameters, g_before, sizeof g_before);
    const fw::ConfigLoadError error =
        fw::apply_config_text(&parameters, "fuzz.conf", reinterpret_cast<const char*>(data), size);
    const size_t after = print_all(parameters, g_after, sizeof g_after);
    if (error.failed) {
        FW_ASSERT(std::strncmp(error.message, "fuzz.conf:", 10) == 0);
        FW_ASSERT(before == after && std::memcmp(g_before, g_after, before) == 0);  // nothing half-applied
        return 0;
    }
    fw::Parameters reloaded;
    const fw::ConfigLoadError again = fw::apply_config_text(&reloaded, "printed.conf", g_after, after);
    FW_ASSERT(!again.failed);
    const size_t printed = print_all(reloaded, g_reloaded, sizeof g_reloaded);
    FW_ASSERT(printed == after && std::memcmp(g_after, g_reloaded, after) == 0);
    return 0;
}
