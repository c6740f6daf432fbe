// The rFLEX link: see rflex_link.hpp (pacing, health, safety rules) and
// fact sheet sections 5 and 8.
#include "rflex/rflex_link.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "hal/assert.hpp"

namespace drv {
namespace rflex {

const char* health_name(Health health) {
    switch (health) {
        case Health::initializing: return "initializing";
        case Health::ok: return "ok";
        case Health::stale: return "stale";
        case Health::down: return "down";
    }
    return "unknown";
}

namespace {
//! Odometry streams both axes: bit 0 translation, bit 1 rotation (section 3.1).
constexpr uint32_t kBothAxesMask = 3;
constexpr uint8_t kBothAxesSeen = 3;
//! Chunk of one serial_read (on the stack; the total per poll is bounded separately).
constexpr size_t kRxChunk_bytes = 128;
//! Frames in the start-up sequence (section 8).
constexpr size_t kStartupFrames = 7;

double clamp(double value, double limit) {
    if (value > limit) {
        return limit;
    }
    return value < -limit ? -limit : value;
}
}  // namespace

RflexLink::RflexLink(const LinkConfig& config)
    : m_config(config),
      m_port(hal::kNoSerialPort),
      m_begun(false),
      m_health(Health::initializing),
      m_decoder(),
      m_cmd_v_mps(0.0),
      m_cmd_omega_radps(0.0),
      m_estop(false),
      m_velocity_due(false),
      m_rotation_pending(false),
      m_next_velocity_us(0),
      m_status_due(false),
      m_next_status_us(0),
      m_init_done(false),
      m_init_marker_sent(false),
      m_init_done_us(0),
      m_odo_since_init(false),
      m_sonar_since_init(false),
      m_shutting_down(false),
      m_shutdown_marker_sent(false),
      m_shutdown_done(false),
      m_shutdown_start_us(0),
      m_queue{},
      m_queue_head(0),
      m_queue_length(0),
      m_tx{},
      m_tx_head(0),
      m_tx_length(0),
      m_sent_any(false),
      m_last_frame_us(0),
      m_last_odo_us(0),
      m_last_sonar_us(0),
      m_axes_seen(0),
      m_new_distance_counts(0),
      m_new_bearing_counts(0),
      m_odo_reference(false),
      m_odometry{},
      m_sonar{},
      m_ir{},
      m_bumps{},
      m_battery_v(0.0),
      m_brake_engaged(true),  // as ROS: assume braked until the robot says otherwise
      m_last_home_bearing_counts(0),
      m_stop_reason{},
      m_counters{} {
    set_reason("not started");
}

void RflexLink::set_reason(const char* text) { (void)std::snprintf(m_stop_reason, sizeof m_stop_reason, "%s", text); }

const SonarReading& RflexLink::sonar(size_t index) const {
    FW_ASSERT(index < kMaxSonars);
    return m_sonar[index];
}

const IrReading& RflexLink::ir(size_t index) const {
    FW_ASSERT(index < kIrs);
    return m_ir[index];
}

LinkCounters RflexLink::counters() const {
    LinkCounters c = m_counters;
    const FrameDecoder::Counters& d = m_decoder.counters();
    c.frames_rx = d.frames_ok;
    c.checksum_errors = d.checksum_errors;
    c.garbage_bytes = d.garbage_bytes;
    c.truncated_frames = d.truncated_frames;
    c.oversized_frames = d.oversized_frames;
    return c;
}

// ---- start, commands, shutdown ---------------------------------------------------

void RflexLink::begin(hal::SerialPort port, uint64_t now_us) {
    (void)now_us;
    m_port = port;
    m_begun = true;
    m_health = Health::initializing;
    m_decoder.reset_state();
    m_queue_head = 0;
    m_queue_length = 0;
    m_tx_head = 0;
    m_tx_length = 0;
    m_sent_any = false;
    m_shutting_down = false;
    m_shutdown_marker_sent = false;
    m_shutdown_done = false;
    m_cmd_v_mps = 0.0;
    m_cmd_omega_radps = 0.0;
    m_status_due = false;
    m_axes_seen = 0;
    m_odometry.valid = false;
    set_reason("initializing");
    queue_startup();
}

bool RflexLink::enqueue(const CommandFrame& frame, bool ends_sequence) {
    if (m_queue_length == kCommandQueue_frames) {
        ++m_counters.tx_queue_drops;
        return false;
    }
    m_queue[(m_queue_head + m_queue_length) % kCommandQueue_frames] = QueuedCommand{frame, ends_sequence};
    ++m_queue_length;
    return true;
}

void RflexLink::queue_startup() {
    // A re-init must fit whole, or its last frame (which marks the end) could
    // be lost and the link would wait for it forever. What it displaces is
    // superseded by it (it ends with the brake in the state estop asks for).
    if (kCommandQueue_frames - m_queue_length < kStartupFrames) {
        m_counters.tx_queue_drops += static_cast<uint32_t>(m_queue_length);
        m_queue_length = 0;
    }
    m_init_done = false;
    m_init_marker_sent = false;
    m_odo_since_init = false;
    m_sonar_since_init = false;
    m_velocity_due = false;
    m_rotation_pending = false;
    ++m_counters.reinits;
    const B21rModel& model = m_config.model;
    (void)enqueue(encode_odometry_stream(m_config.odometry_period_us, kBothAxesMask), false);
    (void)enqueue(encode_dio_stream(m_config.dio_period_us), false);
    (void)enqueue(encode_motion_defaults(), false);
    // PL rflex_initialize: one SET_DIR per axis, velocity 0, torque 0, direction 0.
    (void)enqueue(encode_set_dir(kAxisTranslation, 0, to_counts(m_config.init_trans_accel_mps2, model.distance_counts_per_m),
                                 0, kDirectionReverse),
                  false);
    (void)enqueue(encode_set_dir(kAxisRotation, 0, to_counts(m_config.init_rot_accel_radps2, model.bearing_counts_per_rad), 0,
                                 kDirectionReverse),
                  false);
    (void)enqueue((m_config.release_brake_at_start && !m_estop) ? encode_brake_release() : encode_brake_set(), false);
    (void)enqueue(encode_sonar_on(m_config.sonar_echo_delay_us, m_config.sonar_ping_delay_us, m_config.sonar_set_delay_us),
                  true);
}

void RflexLink::zero_command_now(const char* reason) {
    m_cmd_v_mps = 0.0;
    m_cmd_omega_radps = 0.0;
    if (m_init_done && !m_shutting_down) {
        // The zero pair takes the next tick's slot, translation first.
        m_velocity_due = true;
        m_rotation_pending = false;
    }
    set_reason(reason);
}

void RflexLink::command_velocity(double v_mps, double omega_radps) {
    if (!m_begun || m_shutting_down || m_estop) {
        return;
    }
    if (m_health != Health::ok) {
        // Stale, initializing or down: zero is sent; the reason already says why.
        m_cmd_v_mps = 0.0;
        m_cmd_omega_radps = 0.0;
        return;
    }
    if (!std::isfinite(v_mps) || !std::isfinite(omega_radps)) {
        zero_command_now("invalid command");
        return;
    }
    v_mps = clamp(v_mps, m_config.max_v_mps);
    omega_radps = clamp(omega_radps, m_config.max_omega_radps);
    if (bumped() && v_mps > 0.0) {
        v_mps = 0.0;
        set_reason("bump: forward refused");
    } else if (v_mps == 0.0 && omega_radps == 0.0) {
        set_reason("stop");
    } else {
        set_reason("-");
    }
    m_cmd_v_mps = v_mps;
    m_cmd_omega_radps = omega_radps;
}

void RflexLink::stop() {
    if (m_begun && !m_shutting_down) {
        zero_command_now("stop");
    }
}

void RflexLink::estop() {
    if (!m_begun || m_shutting_down) {
        return;
    }
    m_estop = true;
    zero_command_now("estop");
    // A BRAKE_RELEASE still queued (start-up) must not undo the brake.
    for (size_t i = 0; i < m_queue_length; ++i) {
        CommandFrame& f = m_queue[(m_queue_head + i) % kCommandQueue_frames].frame;
        if (f.bytes[2] == kMotPort && f.bytes[4] == kMotBrakeRelease) {
            f = encode_brake_set();
        }
    }
    (void)enqueue(encode_brake_set(), false);
}

void RflexLink::clear_estop() {
    if (!m_estop || !m_begun || m_shutting_down) {
        return;
    }
    m_estop = false;
    (void)enqueue(encode_brake_release(), false);
    set_reason("stop");
}

void RflexLink::begin_shutdown(uint64_t now_us) {
    if (!m_begun || m_shutting_down) {
        return;
    }
    m_shutting_down = true;
    m_shutdown_start_us = now_us;
    m_shutdown_marker_sent = false;
    m_cmd_v_mps = 0.0;
    m_cmd_omega_radps = 0.0;
    m_velocity_due = false;
    m_rotation_pending = false;
    m_status_due = false;
    m_queue_length = 0;  // what was queued (a start-up) is moot now
    set_reason("shutdown");
    if (m_health == Health::down) {
        m_shutdown_done = true;
        return;
    }
    const B21rModel& model = m_config.model;
    // Section 8: zero velocity -> sonar off -> IR off -> streams off -> SET_DEFAULTS -> BRAKE_SET.
    (void)enqueue(encode_translation_velocity(model, 0.0, m_config.trans_accel_mps2), false);
    (void)enqueue(encode_rotation_velocity(model, 0.0), false);
    (void)enqueue(encode_sonar_off(), false);
    (void)enqueue(encode_ir_off(), false);
    (void)enqueue(encode_odometry_stream(0, 0), false);
    (void)enqueue(encode_dio_stream(0), false);
    (void)enqueue(encode_motion_defaults(), false);
    (void)enqueue(encode_brake_set(), true);
}

// ---- the tick ---------------------------------------------------------------------

void RflexLink::poll(uint64_t now_us) {
    if (!m_begun) {
        return;
    }
    if (m_health != Health::down) {
        receive(now_us);
    }
    update_health(now_us);
    if (m_health != Health::down) {
        transmit(now_us);
    }
    if (m_shutting_down && !m_shutdown_done &&
        (m_health == Health::down || now_us - m_shutdown_start_us >= m_config.shutdown_timeout_us)) {
        m_shutdown_done = true;
    }
    m_odometry.valid = m_odo_reference && m_health == Health::ok;
}

void RflexLink::go_down(const char* reason) {
    m_health = Health::down;
    ++m_counters.serial_errors;
    m_cmd_v_mps = 0.0;
    m_cmd_omega_radps = 0.0;
    m_velocity_due = false;
    m_rotation_pending = false;
    m_odometry.valid = false;
    set_reason(reason);
}

void RflexLink::receive(uint64_t now_us) {
    uint8_t chunk[kRxChunk_bytes];
    size_t total = 0;
    while (total < kMaxRxPerPoll_bytes) {
        const size_t want = kMaxRxPerPoll_bytes - total < sizeof chunk ? kMaxRxPerPoll_bytes - total : sizeof chunk;
        const hal::IoResult r = hal::serial_read(m_port, chunk, want);
        if (r.status == hal::Status::would_block) {
            return;
        }
        if (r.status != hal::Status::ok) {
            go_down(r.status == hal::Status::hang_up ? "link down: hang-up" : "link down: serial error");
            return;
        }
        if (r.bytes == 0) {
            return;
        }
        total += r.bytes;
        for (size_t i = 0; i < r.bytes; ++i) {
            if (m_decoder.feed(chunk[i]) == FrameDecoder::Event::frame) {
                handle_frame(m_decoder.frame(), now_us);
            }
        }
        if (r.bytes < want) {
            return;  // everything waiting has been read
        }
    }
}

void RflexLink::handle_frame(const Frame& frame, uint64_t now_us) {
    if (!frame.checksum_ok) {
        return;  // counted by the decoder
    }
    if (frame.port == kMotPort && frame.opcode == kMotSystemReport) {
        MotReport r;
        if (parse_mot_report(frame, &r)) {
            handle_mot(r, now_us);
            return;
        }
    } else if (frame.port == kSysPort && frame.opcode == kSysStatus) {
        SysStatus s;
        if (parse_sys_status(frame, &s)) {
            m_battery_v = battery_volts(m_config.model, s.battery_raw);
            m_brake_engaged = s.brake_engaged;
            return;
        }
    } else if (frame.port == kSonarPort && frame.opcode == kSonarReport) {
        SonarReport s;
        if (parse_sonar_report(frame, &s)) {
            handle_sonar(s, now_us);
            return;
        }
    } else if (frame.port == kDioPort && frame.opcode == kDioReport) {
        DioReport d;
        if (parse_dio_report(frame, &d)) {
            handle_dio(d);
            return;
        }
    } else if (frame.port == kIrPort && frame.opcode == kIrReport) {
        IrReport ir;
        if (parse_ir_report(frame, &ir)) {
            handle_ir(ir, now_us);
            return;
        }
    }
    ++m_counters.unknown_frames;
}

void RflexLink::handle_mot(const MotReport& report, uint64_t now_us) {
    const B21rModel& model = m_config.model;
    if (report.axis == kAxisTranslation) {
        m_new_distance_counts = report.position_counts;
        m_odometry.v_mps = static_cast<double>(report.velocity_counts_per_s) / model.distance_counts_per_m;
        m_axes_seen = static_cast<uint8_t>(m_axes_seen | 1u);
    } else if (report.axis == kAxisRotation) {
        m_new_bearing_counts = report.position_counts;
        m_odometry.omega_radps = static_cast<double>(report.velocity_counts_per_s) / model.bearing_counts_per_rad;
        m_axes_seen = static_cast<uint8_t>(m_axes_seen | 2u);
    } else {
        ++m_counters.unknown_frames;  // axes 2 and 3 are unused on the B21r
        return;
    }
    // One pair per period (section 3.2: a frame per axis in the mask); the
    // step is integrated when both axes have reported, so distance and
    // bearing changes of the same period go together.
    if (m_axes_seen == kBothAxesSeen) {
        m_axes_seen = 0;
        integrate(now_us);
    }
}

void RflexLink::integrate(uint64_t now_us) {
    m_last_odo_us = now_us;
    if (m_init_done) {
        m_odo_since_init = true;
    }
    m_odometry.stamp_us = now_us;
    if (!m_odo_reference) {
        // The first pair sets the reference: the odometry frame is the pose here.
        m_odo_reference = true;
        m_odometry.distance_counts = m_new_distance_counts;
        m_odometry.bearing_counts = m_new_bearing_counts;
        return;
    }
    const B21rModel& model = m_config.model;
    // Unsigned differences wrap modulo 2^32, so a counter passing 2^31 gives
    // the right signed step (section 2: the fields are 32-bit two's complement).
    const int32_t d_counts = static_cast<int32_t>(static_cast<uint32_t>(m_new_distance_counts) -
                                                  static_cast<uint32_t>(m_odometry.distance_counts));
    const int32_t b_counts = static_cast<int32_t>(static_cast<uint32_t>(m_new_bearing_counts) -
                                                  static_cast<uint32_t>(m_odometry.bearing_counts));
    m_odometry.distance_counts = m_new_distance_counts;
    m_odometry.bearing_counts = m_new_bearing_counts;
    const double d_m = static_cast<double>(d_counts) / model.distance_counts_per_m;
    const double d_theta_rad = static_cast<double>(b_counts) / model.bearing_counts_per_rad;
    if (std::fabs(d_m) > m_config.max_odometry_step_m || std::fabs(d_theta_rad) > m_config.max_odometry_step_rad) {
        ++m_counters.odometry_jumps;  // re-referenced above; no step taken
        return;
    }
    // Midpoint heading (CA; section 4.3): exact for an arc of constant curvature's chord direction.
    const double mid_rad = m_odometry.theta_rad + 0.5 * d_theta_rad;
    m_odometry.x_m += d_m * std::cos(mid_rad);
    m_odometry.y_m += d_m * std::sin(mid_rad);
    m_odometry.theta_rad = normalize_angle_rad(m_odometry.theta_rad + d_theta_rad);
}

void RflexLink::handle_sonar(const SonarReport& report, uint64_t now_us) {
    m_last_sonar_us = now_us;
    if (m_init_done) {
        m_sonar_since_init = true;
    }
    for (size_t k = 0; k < report.count; ++k) {
        const int index = sonar_index_from_id(m_config.model, report.records[k].id);
        if (index < 0) {
            ++m_counters.unknown_sonar_ids;
            continue;
        }
        const uint16_t raw = report.records[k].range_raw;
        SonarReading& reading = m_sonar[static_cast<size_t>(index)];
        reading.raw = raw;
        reading.range_m = sonar_range_m(m_config.model, raw);
        reading.valid = sonar_range_valid(m_config.model, raw);
        reading.stamp_us = now_us;
    }
}

void RflexLink::handle_dio(const DioReport& report) {
    if (report.address == kHeadingHomeAddress) {
        ++m_counters.home_events;
        m_last_home_bearing_counts = m_new_bearing_counts;
        return;
    }
    const int panel = bump_panel_of_address(report.address);
    if (panel < 0) {
        ++m_counters.unknown_frames;  // PL prints and ignores other addresses
        return;
    }
    const size_t p = static_cast<size_t>(panel);
    const uint8_t zones = bump_zones_of_data(report.data);
    const uint8_t before = m_bumps.zones[p];
    m_bumps.zones[p] = zones;
    const uint16_t bit = static_cast<uint16_t>(1u << p);
    m_bumps.pressed_panels = static_cast<uint16_t>(zones != 0 ? (m_bumps.pressed_panels | bit)
                                                             : (m_bumps.pressed_panels & ~bit));
    if (zones != 0 && before == 0) {
        ++m_counters.bump_events;
        char reason[kStopReason_chars];
        (void)std::snprintf(reason, sizeof reason, "bump: panel %u (0x%02X) zones 0x%X", static_cast<unsigned>(p),
                            static_cast<unsigned>(report.address), static_cast<unsigned>(zones));
        zero_command_now(reason);
    }
}

void RflexLink::handle_ir(const IrReport& report, uint64_t now_us) {
    for (size_t bank = 0; bank < report.banks && bank < kIrBanks; ++bank) {
        for (size_t j = 0; j < kIrPerBank; ++j) {
            IrReading& reading = m_ir[bank * kIrPerBank + j];
            reading.raw = report.readings[bank][j];
            reading.range_m = ir_range_m(m_config.model, reading.raw);
            reading.stamp_us = now_us;
        }
    }
}

// ---- health -------------------------------------------------------------------------

void RflexLink::enter_stale(const char* reason) {
    m_health = Health::stale;
    ++m_counters.stale_events;
    m_cmd_v_mps = 0.0;
    m_cmd_omega_radps = 0.0;
    set_reason(reason);
    queue_startup();
    // Zeros first: the re-init's own SET_DIRs come only after three other frames.
    const B21rModel& model = m_config.model;
    const CommandFrame zero_rotation = encode_rotation_velocity(model, 0.0);
    const CommandFrame zero_translation = encode_translation_velocity(model, 0.0, m_config.trans_accel_mps2);
    if (m_queue_length + 2 <= kCommandQueue_frames) {
        m_queue_head = (m_queue_head + kCommandQueue_frames - 1) % kCommandQueue_frames;
        m_queue[m_queue_head] = QueuedCommand{zero_rotation, false};
        m_queue_head = (m_queue_head + kCommandQueue_frames - 1) % kCommandQueue_frames;
        m_queue[m_queue_head] = QueuedCommand{zero_translation, false};
        m_queue_length += 2;
    }
}

void RflexLink::update_health(uint64_t now_us) {
    if (m_health == Health::down || m_shutting_down || !m_init_done) {
        return;  // while (re)initialising the state stays initializing or stale
    }
    // Each sensor gets a whole window after a (re)init before it counts as silent.
    const uint64_t odo_ref_us = m_last_odo_us > m_init_done_us ? m_last_odo_us : m_init_done_us;
    const uint64_t sonar_ref_us = m_last_sonar_us > m_init_done_us ? m_last_sonar_us : m_init_done_us;
    const bool sonar_checked = m_config.sonar_stale_after_us != 0;
    // The poll that finds a report 300 ms old (give or take the kernel's
    // wake-up jitter, see stale_poll_tolerance_us) already commands zero, so
    // the zero goes out within 300 ms of the last report, not a tick later.
    const uint64_t tolerance_us = m_config.stale_poll_tolerance_us;
    const bool odo_silent = now_us - odo_ref_us + tolerance_us >= m_config.stale_after_us;
    const bool sonar_silent =
        sonar_checked && now_us - sonar_ref_us + tolerance_us >= m_config.sonar_stale_after_us;
    const bool heard = m_odo_since_init && (!sonar_checked || m_sonar_since_init);
    const char* why = odo_silent ? "link stale: no odometry" : "link stale: no sonar";
    switch (m_health) {
        case Health::initializing:
            if (odo_silent || sonar_silent) {
                enter_stale(why);
            } else if (heard) {
                m_health = Health::ok;
                set_reason("idle");
            }
            break;
        case Health::ok:
            if (odo_silent || sonar_silent) {
                enter_stale(why);
            }
            break;
        case Health::stale:
            if (heard && !odo_silent && !sonar_silent) {
                m_health = Health::ok;
                set_reason("stopped: link was stale");
            } else if ((odo_silent || sonar_silent) && now_us - m_init_done_us >= m_config.reinit_retry_us) {
                queue_startup();  // still silent: try again
            }
            break;
        case Health::down: break;
    }
}

// ---- sending --------------------------------------------------------------------------

bool RflexLink::push_tx(const CommandFrame& frame) {
    if (kTxRing_bytes - m_tx_length < frame.length) {
        return false;
    }
    for (size_t i = 0; i < frame.length; ++i) {
        m_tx[(m_tx_head + m_tx_length + i) % kTxRing_bytes] = frame.bytes[i];
    }
    m_tx_length += frame.length;
    ++m_counters.frames_tx;
    count_nudges(frame);
    return true;
}

void RflexLink::flush_tx() {
    // The ring's bytes are at most two contiguous runs.
    for (int run = 0; run < 2 && m_tx_length > 0; ++run) {
        const size_t contiguous = kTxRing_bytes - m_tx_head;
        const size_t chunk = m_tx_length < contiguous ? m_tx_length : contiguous;
        const hal::IoResult r = hal::serial_write(m_port, m_tx + m_tx_head, chunk);
        if (r.status == hal::Status::would_block) {
            ++m_counters.tx_would_block;
            return;
        }
        if (r.status != hal::Status::ok) {
            go_down(r.status == hal::Status::hang_up ? "link down: hang-up" : "link down: serial error");
            return;
        }
        m_tx_head = (m_tx_head + r.bytes) % kTxRing_bytes;
        m_tx_length -= r.bytes;
        if (r.bytes < chunk) {
            ++m_counters.tx_would_block;  // the port took part: the rest waits for the next tick
            return;
        }
    }
}

void RflexLink::transmit(uint64_t now_us) {
    const bool streaming = m_init_done && !m_shutting_down;
    if (streaming) {
        // Absolute schedules, so the rates never drift; after a long gap the
        // schedule restarts instead of bursting.
        if (now_us >= m_next_velocity_us) {
            m_velocity_due = true;
            m_next_velocity_us += m_config.velocity_period_us;
            if (m_next_velocity_us <= now_us) {
                m_next_velocity_us = now_us + m_config.velocity_period_us;
            }
        }
        if (now_us >= m_next_status_us) {
            m_status_due = true;
            m_next_status_us += m_config.status_period_us;
            if (m_next_status_us <= now_us) {
                m_next_status_us = now_us + m_config.status_period_us;
            }
        }
    }
    if (!m_sent_any || now_us - m_last_frame_us >= m_config.min_frame_gap_us) {
        bool used_slot = true;
        if (streaming && m_rotation_pending) {
            m_rotation_pending = false;
            if (!push_tx(encode_rotation_velocity(m_config.model, m_cmd_omega_radps))) {
                ++m_counters.tx_dropped_frames;
            }
        } else if (streaming && m_velocity_due) {
            m_velocity_due = false;
            m_rotation_pending = true;
            if (!push_tx(encode_translation_velocity(m_config.model, m_cmd_v_mps, m_config.trans_accel_mps2))) {
                ++m_counters.tx_dropped_frames;
            }
        } else if (m_queue_length > 0) {
            const QueuedCommand& next = m_queue[m_queue_head];
            if (push_tx(next.frame)) {  // else it waits in the queue for room
                if (next.ends_sequence) {
                    if (m_shutting_down) {
                        m_shutdown_marker_sent = true;
                    } else {
                        m_init_marker_sent = true;
                    }
                }
                m_queue_head = (m_queue_head + 1) % kCommandQueue_frames;
                --m_queue_length;
            } else {
                used_slot = false;
            }
        } else if (streaming && m_status_due) {
            m_status_due = false;
            if (!push_tx(encode_system_status_request())) {
                ++m_counters.tx_dropped_frames;
            }
        } else {
            used_slot = false;
        }
        if (used_slot) {
            m_sent_any = true;
            m_last_frame_us = now_us;
        }
    }
    flush_tx();
    if (m_health == Health::down || m_tx_length != 0) {
        return;
    }
    if (m_init_marker_sent && !m_init_done) {
        m_init_marker_sent = false;
        m_init_done = true;
        m_init_done_us = now_us;
        m_next_velocity_us = now_us + m_config.min_frame_gap_us;  // the first pair in the next tick
        m_next_status_us = now_us + m_config.velocity_period_us;
    }
    if (m_shutdown_marker_sent) {
        m_shutdown_done = true;
    }
}

}  // namespace rflex
}  // namespace drv
