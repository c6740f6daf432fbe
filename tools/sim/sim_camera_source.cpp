// The simulated robot's camera as the simulation HAL's frame source: see
// sim_camera_source.hpp.
#include "sim/sim_camera_source.hpp"

#include <cstdio>

#include "vision/image.hpp"

namespace sim {
namespace {

constexpr uint64_t kLightStream = 3;    // derive_seed streams: the random light,
constexpr uint64_t kFailureStream = 4;  // and the capture failures

}  // namespace

void sync_movers(CameraRenderer* renderer, const RobotSim& robot) {
    for (size_t k = 0; k < robot.mover_count(); ++k) {
        const MoverPoint at = robot.mover_position(k);
        renderer->set_mover_position(k, at.x_m, at.y_m);
    }
}

bool render_robot_view(CameraRenderer* renderer, const Pose& pose, uint8_t* rgb, size_t bytes) {
    constexpr size_t kFrameBytes =
        static_cast<size_t>(app::vision::kFrameWidth) * static_cast<size_t>(app::vision::kFrameHeight) * 3u;
    if (rgb == nullptr || bytes < kFrameBytes) {
        return false;
    }
    // Rgb is three packed bytes (image.hpp's static_assert): the rgb24
    // buffer is an array of them.
    const app::vision::RgbView view{reinterpret_cast<app::vision::Rgb*>(rgb), app::vision::kFrameWidth,
                                    app::vision::kFrameHeight, app::vision::kFrameWidth};
    renderer->render(pose.x_m, pose.y_m, pose.theta_rad, view);
    return true;
}

bool SimCameraSource::init(const World& world, const RobotSim* robot, const SimCameraSourceConfig& config,
                           char* error, size_t error_capacity) {
    if (robot == nullptr) {
        if (error != nullptr && error_capacity > 0) {
            std::snprintf(error, error_capacity, "camera: no robot");
        }
        return false;
    }
    if (!(config.failure_rate >= 0.0 && config.failure_rate <= 1.0)) {
        if (error != nullptr && error_capacity > 0) {
            std::snprintf(error, error_capacity, "camera: failure_rate out of range (0..1)");
        }
        return false;
    }
    CameraRenderConfig render_config = config.render;
    if (config.random_light) {
        Rng light_rng(derive_seed(config.render.seed, kLightStream));
        render_config.light = random_illumination(&light_rng);
    }
    if (!m_renderer.init(world, render_config, error, error_capacity)) {
        return false;
    }
    m_robot = robot;
    m_mover_places.assign(static_cast<size_t>(hal::sim::kSimCameraSlots) * robot->mover_count(), MoverPoint{0.0, 0.0});
    for (Exposure& exposure : m_exposures) {
        exposure = Exposure{Pose{}, false};
    }
    m_captures = 0;
    m_failure_rate = config.failure_rate;
    m_failure_rng.seed(derive_seed(config.render.seed, kFailureStream));
    m_frames = 0;
    return true;
}

bool SimCameraSource::capture(uint64_t, int slot, uint8_t* rgb, size_t bytes) {
    if (m_robot == nullptr || slot < 0 || slot >= hal::sim::kSimCameraSlots) {
        return false;
    }
    if (m_failure_rng.chance(m_failure_rate)) {
        return false;
    }
    ++m_captures;
    Exposure& exposure = m_exposures[slot];
    exposure.pose = m_robot->true_pose();
    const size_t movers = m_robot->mover_count();
    for (size_t k = 0; k < movers; ++k) {
        m_mover_places[static_cast<size_t>(slot) * movers + k] = m_robot->mover_position(k);
    }
    exposure.pending = true;
    // Noise: the stream's draws must come in the order of the captures.
    return m_renderer.draws_noise() ? render_exposure(slot, rgb, bytes) : true;
}

bool SimCameraSource::develop(int slot, uint8_t* rgb, size_t bytes) {
    if (slot < 0 || slot >= hal::sim::kSimCameraSlots) {
        return false;
    }
    return !m_exposures[slot].pending || render_exposure(slot, rgb, bytes);
}

bool SimCameraSource::render(uint64_t now_us, uint8_t* rgb, size_t bytes) {
    return capture(now_us, 0, rgb, bytes) && develop(0, rgb, bytes);
}

bool SimCameraSource::render_exposure(int slot, uint8_t* rgb, size_t bytes) {
    Exposure& exposure = m_exposures[slot];
    const size_t movers = m_robot->mover_count();
    for (size_t k = 0; k < movers; ++k) {
        const MoverPoint at = m_mover_places[static_cast<size_t>(slot) * movers + k];
        m_renderer.set_mover_position(k, at.x_m, at.y_m);
    }
    if (!render_robot_view(&m_renderer, exposure.pose, rgb, bytes)) {
        return false;
    }
    exposure.pending = false;
    ++m_frames;
    return true;
}

}  // namespace sim
