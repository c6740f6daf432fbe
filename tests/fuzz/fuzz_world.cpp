// Fuzz target: the world file parser (CONTRACTS section 4 and the mover
// item). Any text either parses to a world or is refused with one
// "FILE:LINE: ..." message naming the file; nothing crashes, reads out of
// bounds or overflows.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hal/assert.hpp"
#include "sim/world.hpp"

namespace {
sim::World g_world;  // large: static, as in b21r-sim
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    sim::WorldError error{};
    // A directory that does not exist: a `grid` item's image cannot be read,
    // which must be an error like any other.
    const bool parsed = sim::parse_world_text("fuzz.world", reinterpret_cast<const char*>(data), size,
                                              "/nonexistent-b21r-fuzz", &g_world, &error);
    if (!parsed) {
        FW_ASSERT(std::strncmp(error.message, "fuzz.world", 10) == 0);
        FW_ASSERT(std::memchr(error.message, '\0', sizeof error.message) != nullptr);
    }
    return 0;
}
