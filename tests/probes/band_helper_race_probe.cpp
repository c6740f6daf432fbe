// Built with -fsanitize=thread by tests/shell/band_helper_races.sh: the
// simulated camera's band helper (CameraRenderer::start_band_helper()) and
// the calling thread draw frames of a world with movers, while the movers
// move, against a renderer without the helper; then again with the helper
// slowed (the caller takes its bands back). Half the frames are begun and
// then finished (CameraRenderer::begin_frame()), half of those begun into
// another buffer and redirected before they are finished (as a frame begun
// ahead of its capture is), and a third of the steps also begin a frame that
// is left unfinished (by the frame after it).
// ThreadSanitizer reports any data race between the two threads; the frames
// must be the same bytes.
// Exit status: 0 when every frame matched, 1 otherwise (a race report makes
// the sanitizer's own exit status 66).
#include <cstdio>
#include <cstring>

#include "sim/camera_render.hpp"
#include "sim/world.hpp"
#include "vision/image.hpp"

namespace {

app::vision::FrameImage g_shared;
app::vision::FrameImage g_alone;
app::vision::FrameImage g_left;  // the frames begun and left

// hal::panic_at, which FW_ASSERT calls: the probe links no HAL.
}  // namespace

namespace hal {
[[noreturn]] void panic_at(const char* file, int line, const char* message) {
    std::fprintf(stderr, "band_helper_race_probe: %s:%d: %s\n", file, line, message);
    __builtin_trap();
}
}  // namespace hal

int main(int argc, char** argv) {
    const char* path = argc > 1 ? argv[1] : "tools/worlds/scenarios/mover_crossing.world";
    sim::World world;
    sim::WorldError world_error;
    if (!sim::load_world_file(path, &world, &world_error)) {
        std::fprintf(stderr, "band_helper_race_probe: cannot load %s\n", path);
        return 2;
    }
    sim::CameraRenderer shared;
    sim::CameraRenderer alone;
    char error[128] = {};
    if (!shared.init(world, sim::CameraRenderConfig{}, error, sizeof error) ||
        !alone.init(world, sim::CameraRenderConfig{}, error, sizeof error)) {
        std::fprintf(stderr, "band_helper_race_probe: %s\n", error);
        return 2;
    }
    if (!shared.start_band_helper()) {
        std::printf("a single CPU: no band helper, nothing to check\n");
        return 0;
    }
    int differing = 0;
    constexpr int kFrames = 300;
    for (int i = 0; i < kFrames; ++i) {
        for (size_t k = 0; k < shared.mover_count(); ++k) {
            shared.set_mover_position(k, 2.0 + 0.01 * i, 2.0 + 0.005 * static_cast<double>(k));
            alone.set_mover_position(k, 2.0 + 0.01 * i, 2.0 + 0.005 * static_cast<double>(k));
        }
        if (i == kFrames / 2) {
            shared.delay_helper_bands(2000);  // from here on the caller takes bands back (2 ms a band)
        }
        const double x = 1.0 + 0.01 * i;
        const double heading = 0.02 * i;
        if (i % 3 == 1) {
            // A frame begun into a buffer of its own and never finished:
            // the frame after it leaves it.
            (void)shared.begin_frame(x + 0.5, 1.0, heading + 0.4, g_left.view());
        }
        if (i % 2 == 0) {
            // Begun (leaving any frame begun before), then finished; every
            // other one begun into g_left and redirected to g_shared first.
            const bool redirected = i % 4 == 0;
            const uint64_t ticket = shared.begin_frame(x, 1.5, heading, redirected ? g_left.view() : g_shared.view());
            const bool finished =
                (!redirected || shared.redirect_frame(ticket, g_shared.view())) && shared.finish_frame(ticket);
            if (!finished) {
                shared.render(x, 1.5, heading, g_shared.view());  // no helper after all
            }
        } else {
            shared.render(x, 1.5, heading, g_shared.view());
        }
        alone.render(x, 1.5, heading, g_alone.view());
        differing += std::memcmp(g_shared.pixels, g_alone.pixels, sizeof g_shared.pixels) != 0 ? 1 : 0;
    }
    std::printf("%d of %d frames differ; the helper drew %u bands, %u were taken back\n", differing, kFrames,
                shared.helper_bands(), shared.helper_bands_taken_back());
    return differing == 0 && shared.helper_bands() > 0 && shared.helper_bands_taken_back() > 0 ? 0 : 1;
}
