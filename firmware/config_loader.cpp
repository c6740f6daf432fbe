// Loading the --config file: see config_loader.hpp.
#include "config_loader.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "hal/static_memory.hpp"

namespace fw {
namespace {

// The largest config file read whole (the parameter table is a few hundred
// lines at most).
constexpr size_t kConfigFileMax_bytes = 64 * 1024;

FW_STATIC char g_config_text[kConfigFileMax_bytes + 1];
static_assert(sizeof g_config_text <= hal::kPoolBudget_bytes / 16, "the config buffer is meant to be a small share of the pools");

}  // namespace

bool load_config_file(const char* program, const char* path, Parameters* parameters) {
    std::FILE* file = std::fopen(path, "rb");
    if (file == nullptr) {
        std::fprintf(stderr, "%s: --config %s: cannot open: %s\n", program, path, std::strerror(errno));
        return false;
    }
    const size_t length = std::fread(g_config_text, 1, kConfigFileMax_bytes + 1, file);
    const bool read_failed = std::ferror(file) != 0;
    std::fclose(file);
    if (read_failed) {
        std::fprintf(stderr, "%s: --config %s: read error\n", program, path);
        return false;
    }
    if (length > kConfigFileMax_bytes) {
        std::fprintf(stderr, "%s: --config %s: larger than %lu bytes\n", program, path,
                     static_cast<unsigned long>(kConfigFileMax_bytes));
        return false;
    }
    const ConfigLoadError error = apply_config_text(parameters, path, g_config_text, length);
    if (error.failed) {
        std::fprintf(stderr, "%s: %s\n", program, error.message);
        return false;
    }
    return true;
}

}  // namespace fw
