// The simulated robot's camera as the simulation HAL's frame source: see
// sim_camera_source.hpp.
#include "sim/sim_camera_source.hpp"

#include <cstdio>
#include <cstring>

#include "vision/image.hpp"

namespace sim {
namespace {

constexpr uint64_t kLightStream = 3;    // derive_seed streams: the random light,
constexpr uint64_t kFailureStream = 4;  // and the capture failures

constexpr size_t kFrameBytes =
    static_cast<size_t>(app::vision::kFrameWidth) * static_cast<size_t>(app::vision::kFrameHeight) * 3u;

// Rgb is three packed bytes (image.hpp's static_assert): an rgb24 frame
// buffer is an array of them.
app::vision::RgbView frame_view(uint8_t* rgb) {
    return app::vision::RgbView{reinterpret_cast<app::vision::Rgb*>(rgb), app::vision::kFrameWidth,
                                app::vision::kFrameHeight, app::vision::kFrameWidth};
}

// Bit for bit: a frame is a function of the doubles themselves (a -0.0
// and a 0.0 compare equal, and their sines differ in sign).
bool same_bits(const double& a, const double& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_pose(const Pose& a, const Pose& b) {
    return same_bits(a.x_m, b.x_m) && same_bits(a.y_m, b.y_m) && same_bits(a.theta_rad, b.theta_rad);
}

bool same_places(const MoverPoint* a, const MoverPoint* b, size_t count) {
    for (size_t k = 0; k < count; ++k) {
        if (!same_bits(a[k].x_m, b[k].x_m) || !same_bits(a[k].y_m, b[k].y_m)) {
            return false;
        }
    }
    return true;
}

}  // namespace

void sync_movers(CameraRenderer* renderer, const RobotSim& robot) {
    for (size_t k = 0; k < robot.mover_count(); ++k) {
        const MoverPoint at = robot.mover_position(k);
        renderer->set_mover_position(k, at.x_m, at.y_m);
    }
}

bool render_robot_view(CameraRenderer* renderer, const Pose& pose, uint8_t* rgb, size_t bytes) {
    if (rgb == nullptr || bytes < kFrameBytes) {
        return false;
    }
    renderer->render(pose.x_m, pose.y_m, pose.theta_rad, frame_view(rgb));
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
        exposure = Exposure{Pose{}, false, 0, 0, nullptr, 0};
    }
    m_anticipated_movers.assign(robot->mover_count(), MoverPoint{0.0, 0.0});
    m_predicted_movers.assign(robot->mover_count(), MoverPoint{0.0, 0.0});
    if (m_anticipated_frame == nullptr) {
        m_anticipated_frame.reset(new uint8_t[kFrameBytes]);  // (not value-initialised: see the header)
    }
    m_last_read_at_us = 0;
    m_read_period_us = 0;
    m_anticipated_ticket = 0;
    m_anticipated_at_us = 0;
    m_anticipated_host_bytes = 0;
    m_anticipated = 0;
    m_anticipated_kept = 0;
    m_predictions = 0;
    m_captures = 0;
    m_last_read_capture = 0;
    m_read_interval = 0;
    m_begun = 0;
    m_begun_read = 0;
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
    exposure.capture = m_captures;
    exposure.ticket = 0;
    exposure.captured_at_us = m_robot->sim_time_us();
    // Noise: the stream's draws must come in the order of the captures.
    if (m_renderer.draws_noise()) {
        return render_exposure(slot, rgb, bytes);
    }
    if (bytes >= kFrameBytes && keep_anticipated(&exposure, static_cast<size_t>(slot), rgb)) {
        return true;
    }
    // A frame the firmware will likely read: the band helper starts on it
    // now, while the firmware goes on to its read (up to a frame period of
    // virtual time, tens of microseconds of the simulator's, later). Only
    // the likely ones: a frame begun costs its caller the frame's setup
    // (the culling of the shapes), and two frames of three are given back
    // unread. The movers are placed where they are now first (as a frame
    // rendered at its read places them where they were at its capture;
    // placing one leaves an open frame, so another frame rendered before
    // this one is read leaves this one to be rendered at its read too).
    if (bytes >= kFrameBytes && likely_read(m_captures)) {
        place_movers(m_mover_places.data() + static_cast<size_t>(slot) * movers);
        exposure.ticket = m_renderer.begin_frame(exposure.pose.x_m, exposure.pose.y_m, exposure.pose.theta_rad,
                                                 frame_view(rgb));
        exposure.begun_into = rgb;
        m_begun += exposure.ticket != 0 ? 1u : 0u;
    }
    return true;
}

bool SimCameraSource::keep_anticipated(Exposure* exposure, size_t slot, uint8_t* rgb) {
    if (m_anticipated_ticket == 0 || exposure->captured_at_us != m_anticipated_at_us) {
        return false;
    }
    const uint64_t ticket = m_anticipated_ticket;
    m_anticipated_ticket = 0;
    const size_t movers = m_robot->mover_count();
    const MoverPoint* places = m_mover_places.data() + slot * movers;
    const Pose& pose = exposure->pose;
    if (!same_pose(pose, m_anticipated_pose) || !same_places(places, m_anticipated_movers.data(), movers)) {
        return false;
    }
    if (!m_renderer.redirect_frame(ticket, frame_view(rgb))) {
        return false;  // left since (another frame drawn, a mover moved in the renderer)
    }
    exposure->ticket = ticket;
    exposure->begun_into = rgb;
    ++m_begun;
    ++m_anticipated_kept;
    return true;
}

void SimCameraSource::anticipate() {
    if (!m_anticipation || m_robot == nullptr || m_read_period_us == 0 || m_renderer.draws_noise() ||
        !m_renderer.band_helper_running()) {
        return;
    }
    const uint64_t at_us = m_last_read_at_us + m_read_period_us;
    if (at_us <= m_robot->sim_time_us()) {
        return;  // due
    }
    const uint64_t host_bytes = m_robot->host_bytes_taken();
    const bool begun = at_us == m_anticipated_at_us;
    if (begun && host_bytes == m_anticipated_host_bytes) {
        return;  // begun, and nothing has come over the link since
    }
    Pose pose{};
    if (!m_robot->predict_motion(at_us, &pose, m_predicted_movers.data())) {
        return;  // bytes on their way: the next advance tries again
    }
    m_anticipated_host_bytes = host_bytes;
    ++m_predictions;
    if (begun && m_anticipated_ticket != 0 && same_pose(pose, m_anticipated_pose) &&
        same_places(m_predicted_movers.data(), m_anticipated_movers.data(), m_predicted_movers.size())) {
        return;  // the bytes did not change the motion (a status request): the frame begun stands
    }
    m_anticipated_movers.swap(m_predicted_movers);
    place_movers(m_anticipated_movers.data());
    m_anticipated_ticket =
        m_renderer.begin_frame(pose.x_m, pose.y_m, pose.theta_rad, frame_view(m_anticipated_frame.get()));
    m_anticipated_at_us = at_us;
    m_anticipated_pose = pose;
    m_anticipated += m_anticipated_ticket != 0 ? 1u : 0u;
}

void SimCameraSource::place_movers(const MoverPoint* places) {
    for (size_t k = 0; k < m_robot->mover_count(); ++k) {
        m_renderer.set_mover_position(k, places[k].x_m, places[k].y_m);
    }
}

bool SimCameraSource::likely_read(uint32_t capture) const {
    return m_read_interval > 0 && capture == m_last_read_capture + m_read_interval;
}

bool SimCameraSource::develop(int slot, uint8_t* rgb, size_t bytes) {
    if (slot < 0 || slot >= hal::sim::kSimCameraSlots) {
        return false;
    }
    Exposure& exposure = m_exposures[slot];
    if (!exposure.pending) {
        return true;
    }
    if (exposure.capture > m_last_read_capture) {
        m_read_interval = m_last_read_capture > 0 ? exposure.capture - m_last_read_capture : 0;
        m_read_period_us = m_last_read_capture > 0 ? exposure.captured_at_us - m_last_read_at_us : 0;
        m_last_read_capture = exposure.capture;
        m_last_read_at_us = exposure.captured_at_us;
    }
    bool drawn = false;
    if (exposure.ticket != 0 && exposure.begun_into == rgb && m_renderer.finish_frame(exposure.ticket)) {
        exposure.pending = false;
        ++m_begun_read;
        ++m_frames;
        drawn = true;
    }
    exposure.ticket = 0;
    drawn = drawn || render_exposure(slot, rgb, bytes);
    // The next frame read begun now, not at the next advance: the helper
    // draws it through the rest of the firmware's control cycle as well.
    if (drawn) {
        anticipate();
    }
    return drawn;
}

bool SimCameraSource::render(uint64_t now_us, uint8_t* rgb, size_t bytes) {
    return capture(now_us, 0, rgb, bytes) && develop(0, rgb, bytes);
}

bool SimCameraSource::render_exposure(int slot, uint8_t* rgb, size_t bytes) {
    Exposure& exposure = m_exposures[slot];
    place_movers(m_mover_places.data() + static_cast<size_t>(slot) * m_robot->mover_count());
    if (!render_robot_view(&m_renderer, exposure.pose, rgb, bytes)) {
        return false;
    }
    exposure.pending = false;
    ++m_frames;
    return true;
}

}  // namespace sim
