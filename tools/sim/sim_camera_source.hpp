//! \file sim_camera_source.hpp
//! The simulated robot's camera as the simulation HAL's frame source: a
//! hal::sim::SimCamera that renders, through CameraRenderer, what the camera
//! on the RobotSim's enclosure sees at its true pose.
//!
//! Wiring (b21r-sim's main):
//!     static sim::SimCameraSource camera_source;
//!     camera_source.init(world, &robot, sim::SimCameraSourceConfig{...}, error, sizeof error);
//!     hal::sim::attach_camera(&camera_source);
//!     hal::sim::set_camera_fps(30);  // optional: 30 is the default
//! before the firmware opens the camera. The HAL takes the picture at the
//! virtual time of the firmware's poll, after the clock has advanced the robot
//! there, so the frame shows the pose at its timestamp: capture() keeps the
//! robot's true pose and the movers' places, and develop() renders them when
//! the firmware reads the frame (a frame it never reads is never rendered;
//! the firmware reads one in three at 30 fps). With sensor noise on, a
//! frame's noise depends on the frames rendered before it, so capture()
//! renders at once, every frame, as before.
//! Without noise, the band helper draws a frame before it is read: from its
//! capture, when the reads' rhythm says it is the next one read, and from
//! earlier still when anticipate() can predict the robot's pose at that
//! capture: from the read of the frame before, when nothing is on its way
//! over the link then. The firmware reads the newest frame at its control
//! cycle, up to a frame period after its capture, and its link streams the
//! velocity commands on a schedule of their own: in the suite's worlds they
//! go out at the tick of the capture, so the frame is begun 100 ms of
//! virtual time before its read (the rest of that control cycle, its vision
//! and plan, and nine light ticks: 55-110 us of the simulator's in the
//! corridor, where a frame takes the helper 60-75 us beside the firmware):
//! after a cycle with a plan the firmware's thread copies the whole frame at
//! its read, after one without it still draws one to three of the top bands
//! (111 of the corridor's 334 frames), where it drew a third of every frame.
//!
//! Memory: init() allocates (the renderer's tables, the movers' places per
//! slot, the buffer a frame is begun ahead into); capture(), develop() and
//! anticipate() never do.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "../../hal/sim/sim_device.hpp"
#include "sim/camera_render.hpp"
#include "sim/mover.hpp"
#include "sim/robot_sim.hpp"
#include "sim/sim_math.hpp"
#include "sim/world.hpp"

namespace sim {

struct SimCameraSourceConfig {
    CameraRenderConfig render;  //!< geometry, samples, light, speckle, seed
    //! Draw the light at init from random_illumination() with the render
    //! seed, instead of render.light (gain 0.6..1.3, offset +-20, ...).
    bool random_light = false;
    //! Per frame, the chance that the capture fails (the HAL skips it and
    //! counts it as error_flagged); 0 = never.
    double failure_rate = 0.0;
};

class SimCameraSource final : public hal::sim::SimCamera {
public:
    //! `robot` must outlive the source. Allocates; false with a message for
    //! an invalid config.
    bool init(const World& world, const RobotSim* robot, const SimCameraSourceConfig& config, char* error,
              size_t error_capacity);

    //! hal::sim::SimCamera: the picture at the robot's true pose now.
    bool capture(uint64_t now_us, int slot, uint8_t* rgb, size_t bytes) override;
    //! hal::sim::SimCamera: the picture the slot's capture took.
    bool develop(int slot, uint8_t* rgb, size_t bytes) override;
    //! A capture and its develop at once: the frame at the robot's true pose now.
    bool render(uint64_t now_us, uint8_t* rgb, size_t bytes);
    //! Called after each advance of the robot's clock (b21r-sim's device),
    //! and by develop() after each read: once the firmware's reads have
    //! shown their rhythm, the frame it will read next is begun, at the
    //! robot's predicted pose, as soon as nothing is on its way over the
    //! link (RobotSim::predict_motion()), up to a control cycle of virtual
    //! time before its capture; predicted again when the host has sent
    //! bytes since (begun again if the motion changed). The capture keeps
    //! it when the pose and the movers' places are bit for bit the predicted
    //! ones, and otherwise begins it at once as before. The same frames
    //! either way: a frame is a function of those alone.
    void anticipate();
    //! Whether anticipate() does anything (the default; for the tests and
    //! the benchmarks).
    void set_anticipation(bool on) { m_anticipation = on; }

    CameraRenderer& renderer() { return m_renderer; }
    uint32_t frames_captured() const { return m_captures; }
    uint32_t frames_rendered() const { return m_frames; }
    //! Frames whose drawing began at their capture (the band helper's head
    //! start), and of those the ones read, so finished then (tests).
    uint32_t frames_begun() const { return m_begun; }
    uint32_t frames_begun_and_read() const { return m_begun_read; }
    //! Frames anticipate() began (a frame begun again counts again), and of
    //! those the ones their capture kept (tests).
    uint32_t frames_anticipated() const { return m_anticipated; }
    uint32_t frames_anticipated_and_kept() const { return m_anticipated_kept; }
    //! Poses anticipate() predicted (tests: a prediction again after bytes
    //! that left the motion as it was begins nothing).
    uint32_t poses_predicted() const { return m_predictions; }

private:
    // What a capture took: enough to render its frame later.
    struct Exposure {
        Pose pose;
        bool pending;  // taken, not rendered yet
        uint32_t capture;  // its number among the captures (m_captures)
        uint64_t ticket;   // begun at the capture (CameraRenderer::begin_frame), or 0
        const uint8_t* begun_into;  // the buffer it was begun into
        uint64_t captured_at_us;    // the robot's clock at the capture (RobotSim::sim_time_us())
    };
    // The captured frame in `exposure` is the anticipated one, as predicted:
    // it takes over that frame (into rgb). False: begin it as before.
    bool keep_anticipated(Exposure* exposure, size_t slot, uint8_t* rgb);
    // Whether the capture numbered `capture` is likely to be read: the
    // firmware reads a frame a control cycle (the newest), and the reads
    // come at a steady number of captures apart.
    bool likely_read(uint32_t capture) const;
    bool render_exposure(int slot, uint8_t* rgb, size_t bytes);
    // The renderer's movers at `places` (mover_count() of them).
    void place_movers(const MoverPoint* places);

    const RobotSim* m_robot = nullptr;
    CameraRenderer m_renderer;
    double m_failure_rate = 0.0;
    Rng m_failure_rng;
    Exposure m_exposures[hal::sim::kSimCameraSlots] = {};
    std::vector<MoverPoint> m_mover_places;  // per slot, the movers in the world's order
    uint32_t m_captures = 0;
    uint32_t m_frames = 0;
    uint32_t m_last_read_capture = 0;  // the capture number of the last frame read (0: none)
    uint32_t m_read_interval = 0;      // captures between the last two frames read (0: not known)
    uint32_t m_begun = 0;              // frames begun at their capture
    uint32_t m_begun_read = 0;         // ... and finished when read
    // anticipate()'s: the capture times (the robot's clock) of the last
    // frame read and the read before's distance from it (0: not known).
    uint64_t m_last_read_at_us = 0;
    uint64_t m_read_period_us = 0;
    bool m_anticipation = true;
    uint64_t m_anticipated_ticket = 0;  // the frame begun ahead of its capture, or 0
    uint64_t m_anticipated_at_us = 0;   // its capture time
    Pose m_anticipated_pose{};
    std::vector<MoverPoint> m_anticipated_movers;  // its movers' places
    uint64_t m_anticipated_host_bytes = 0;  // RobotSim::host_bytes_taken() at its prediction
    std::vector<MoverPoint> m_predicted_movers;    // scratch: a prediction's movers
    // The buffer it is begun into: never written (the capture redirects it),
    // nor touched (its pages' first touches would cost the run ~0.2 ms).
    std::unique_ptr<uint8_t[]> m_anticipated_frame;
    uint32_t m_anticipated = 0;
    uint32_t m_anticipated_kept = 0;
    uint32_t m_predictions = 0;
};

//! Puts the renderer's movers where the robot's simulation has them now.
void sync_movers(CameraRenderer* renderer, const RobotSim& robot);

//! Renders the frame the robot's camera sees now into a caller's rgb24
//! buffer (160 x 120 x 3 bytes, no padding); false when it is too small.
bool render_robot_view(CameraRenderer* renderer, const Pose& pose, uint8_t* rgb, size_t bytes);

}  // namespace sim
