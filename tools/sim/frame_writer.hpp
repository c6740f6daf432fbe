//! \file frame_writer.hpp
//! b21r-robot --frames DIR: the simulated camera's frames as PPM files, for
//! the firmware's ppm:DIR camera (hal/linux/camera_ppm.cpp, whose naming
//! contract this follows): each frame is written as DIR/frame-%06u.ppm.tmp
//! (a name the reader ignores), then renamed to DIR/frame-%06u.ppm (atomic
//! within a directory: the reader never sees a partial file). P6, 160x120,
//! maxval 255. Sequence numbers count from 1 at the configured rate of
//! real time; only the newest `keep` files are kept (frame n - keep is
//! removed when frame n is in place).
//!
//! Wiring (tools/b21r_robot/main.cpp, after robot.init):
//!     static sim::FrameWriter frames;
//!     if (options.frames_dir != nullptr &&
//!         !frames.init(options.frames_dir, world, &robot, sim::FrameWriterConfig{}, error, sizeof error)) {
//!         fprintf(stderr, "b21r-robot: --frames: %s\n", error); return kExitUsageError;
//!     }
//! and in the 1 ms loop, after robot.advance_to(t):
//!     if (options.frames_dir != nullptr) frames.poll(t_us - start_us);
//! poll() renders and writes at most one frame a call, only when one is due
//! (about 0.3-0.6 ms and a 57.6 kB write, 30 times a second).
//!
//! Limits: names have six digits, so after frame 999999 (9.25 hours at
//! 30 fps) poll() stops writing (counted in `stopped`). Start with an empty
//! DIR: the reader takes the greatest name, so stale frames with higher
//! numbers from an earlier run would shadow the new ones.
//! Memory: init() allocates (the renderer's tables); poll() does not, apart
//! from what the C library's stdio does for fopen.
#pragma once

#include <cstddef>
#include <cstdint>

#include "sim/camera_render.hpp"
#include "sim/robot_sim.hpp"
#include "sim/world.hpp"

namespace sim {

struct FrameWriterConfig {
    CameraRenderConfig render;  //!< the camera's geometry, light and noise
    uint32_t fps = 30;          //!< frames a second of the caller's time base (1..1000)
    uint32_t keep = 64;         //!< newest files kept (>= 2: the reader may be reading one while the next lands)
};

struct FrameWriterCounters {
    uint32_t written;   //!< frames in place
    uint32_t skipped;   //!< due frames not written because poll() came late (only the newest is written)
    uint32_t errors;    //!< frames whose write or rename failed (see error_text())
    uint32_t removed;   //!< old frames removed to keep `keep`
    uint32_t stopped;   //!< due frames not written because the six digits ran out
};

class FrameWriter {
public:
    //! `dir` must exist and be writable (checked with a hidden probe file);
    //! `robot` must outlive the writer. The path is copied. Allocates.
    bool init(const char* dir, const World& world, const RobotSim* robot, const FrameWriterConfig& config,
              char* error, size_t error_capacity);
    //! Writes the frame due at now_us (monotonic, e.g. microseconds since
    //! start), if any. The first frame is due at the first call. Returns true
    //! when a frame was written by this call.
    bool poll(uint64_t now_us);

    FrameWriterCounters counters() const { return m_counters; }
    //! The last failure in words, "" when none.
    const char* error_text() const { return m_error; }
    uint32_t last_sequence() const { return m_sequence; }
    CameraRenderer& renderer() { return m_renderer; }

    static constexpr uint32_t kMaxSequence = 999999;  //!< frame-%06u

private:
    bool write_frame(uint32_t sequence);
    void name_of(uint32_t sequence, bool temporary, char* out, size_t capacity) const;

    static constexpr size_t kPathBytes = 1024;
    static constexpr size_t kFrameBytes = 160u * 120u * 3u;
    static constexpr size_t kFileBytes = kFrameBytes + 64u;  //!< "P6\n160 120\n255\n" and room to spare

    char m_dir[kPathBytes] = {};
    const RobotSim* m_robot = nullptr;
    CameraRenderer m_renderer;
    uint32_t m_fps = 30;
    uint32_t m_keep = 64;
    bool m_started = false;
    uint64_t m_origin_us = 0;
    uint64_t m_last_due = 0;   //!< frame periods since the origin, of the last frame handled
    uint32_t m_sequence = 0;   //!< the last sequence number written
    FrameWriterCounters m_counters = {};
    char m_error[kPathBytes + 160] = {};  //!< a path and the reason
    uint8_t m_rgb[kFrameBytes] = {};
    uint8_t m_file[kFileBytes] = {};
};

}  // namespace sim
