// The simulated B21r behind the rFLEX link: see robot_sim.hpp.
#include "robot_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sim {
namespace {

constexpr double kMicrosecondsPerSecond = 1e6;
constexpr double kStep_s = static_cast<double>(kStep_us) / kMicrosecondsPerSecond;
// Half the speed of sound in air at 20 C (343 m/s): the farthest an echo
// can come from within the echo delay is this times the delay.
constexpr double kHalfSpeedOfSound_mps = 171.5;
constexpr uint16_t kMaxEchoCounts = kNoEchoCounts - 1;
// rFLEX battery raw value: volts = raw / 100 + 1.2 on the B21r (fact sheet 3.2).
constexpr double kBatteryOffset_v = 1.2;
constexpr double kBatteryRawPerVolt = 100.0;
// IR sensors (fact sheet 3.2): PL computes range = 4000 * raw^-2 metres and
// keeps 0.1-0.8 m (nearer reads are sent as they are; PL maps them to 0); 6 banks of 4 (8 reading slots per bank, 4 used).
constexpr double kIrA = 4000.0;
constexpr double kIrMaxRange_m = 0.8;
constexpr double kIrHeight_m = 0.45;
constexpr double kIrHalfAngle_rad = 5.0 * kRadiansPerDegree;
constexpr int kIrBanks = 6;
constexpr int kIrPerBank = 4;
constexpr size_t kIrBank_bytes = 13;
constexpr uint8_t kIrReserved = 0x80;  // the reserved byte as seen on robots (fact sheet 3.2)
// Seed streams (derive_seed), one per noise source.
constexpr uint64_t kSlipStream = 1;
constexpr uint64_t kFaultStream = 2;
constexpr uint64_t kSonarStream = 3;
// Sonar banks and slots (fact sheet 4.2): body banks 0-5 of 4, base 6-13 of 3.
constexpr int kBodySlots = 4;
constexpr int kBaseSlots = 3;
constexpr int kFirstBaseBank = 6;
constexpr uint8_t kSonarIdPerBank = 16;
constexpr uint8_t kSonarRunId = 4;  // the id every driver uses for SONAR_RUN (fact sheet 2)
constexpr uint8_t kModeOn = 2;
constexpr uint8_t kModeOff = 0;

bool in_unit(double p) { return p >= 0.0 && p <= 1.0; }

using rflex::get_u32;
using rflex::put_u16;
using rflex::put_u32;

}  // namespace

bool RobotSim::init(const World& world, const SimConfig& config, char* error, size_t error_capacity) {
    auto fail = [&](const char* what) {
        if (error != nullptr && error_capacity > 0) {
            std::snprintf(error, error_capacity, "%s", what);
        }
        return false;
    };
    const FaultConfig& f = config.faults;
    if (!in_unit(f.drop_rate) || !in_unit(f.corrupt_rate) || !in_unit(f.garbage_rate) ||
        !in_unit(config.sonar_misreading_rate)) {
        return fail("sim config: a rate is outside 0..1");
    }
    if (f.stall_after_s >= 0.0 && !(f.stall_for_s >= 0.0)) {
        return fail("sim config: stall_for_s must be >= 0");
    }
    if (!(config.sonar_cone_deg > 0.0 && config.sonar_cone_deg < 180.0)) {
        return fail("sim config: sonar_cone_deg must be in (0, 180)");
    }
    if (!(config.sonar_min_range_m >= 0.0 && config.sonar_min_range_m < config.sonar_max_range_m)) {
        return fail("sim config: need 0 <= sonar_min_range_m < sonar_max_range_m");
    }
    if (!(config.robot_radius_m > 0.0) || !(config.body_ring_radius_m > 0.0) || !(config.base_ring_radius_m > 0.0)) {
        return fail("sim config: radii must be > 0");
    }
    const DriveConfig& d = config.drive;
    if (!(d.max_speed_mps > 0.0 && d.max_accel_mps2 > 0.0 && d.max_omega_radps > 0.0 && d.max_alpha_radps2 > 0.0 &&
          d.default_accel_mps2 > 0.0 && d.default_alpha_radps2 > 0.0 && d.counts_per_m > 0.0 &&
          d.counts_per_rad > 0.0)) {
        return fail("sim config: drive limits and conversion factors must be > 0");
    }
    if (d.slip_trans_m_per_sqrt_m < 0.0 || d.slip_rot_rad_per_sqrt_rad < 0.0 || d.slip_drift_rad_per_sqrt_m < 0.0) {
        return fail("sim config: slip noise must be >= 0");
    }
    m_config = config;
    m_geometry.init(world);
    m_nearest.forget();
    m_movers = world.movers;
    m_mover_travelled_m.assign(m_movers.size(), 0.0);
    m_mover_at.clear();
    m_mover_lengths.clear();
    for (const Mover& mover : m_movers) {
        m_mover_lengths.push_back(sim::mover_lengths(mover));
        m_mover_at.push_back(sim::mover_position(mover, m_mover_lengths.back(), 0.0));
    }
    const WorldPose& start = world.start;
    const Clearance at_start = m_geometry.nearest(start.x_m, start.y_m, 1e9);
    if (at_start.found && at_start.distance_m < config.robot_radius_m) {
        char text[160];
        std::snprintf(text, sizeof text, "start (%g, %g) is within the robot's radius %g m of an obstacle",
                      start.x_m, start.y_m, config.robot_radius_m);
        return fail(text);
    }
    m_drive.init(config.drive, start.x_m, start.y_m, start.theta_rad, derive_seed(config.seed, kSlipStream));
    m_base_heading = start.theta_rad;  // at power-on the enclosure is aligned with the base
    m_faults.init(config.faults, derive_seed(config.seed, kFaultStream));
    m_sonar_rng.seed(derive_seed(config.seed, kSonarStream));
    m_decoder.reset();
    for (int i = 0; i < kRingSonars; ++i) {
        const double step = 15.0 * kRadiansPerDegree * i;  // 15 deg apart, decreasing with the index
        m_sonar_mounts[i] = SensorMount{config.body_ring_radius_m,
                                        config.body_ring_start_deg * kRadiansPerDegree - step,
                                        config.body_ring_height_m};
        m_sonar_mounts[kRingSonars + i] = SensorMount{
            config.base_ring_radius_m, config.base_ring_start_deg * kRadiansPerDegree - step,
            config.base_ring_height_m};
    }
    for (int i = 0; i < kIrSensors; ++i) {
        m_ir_mounts[i] = SensorMount{config.body_ring_radius_m,
                                     config.body_ring_start_deg * kRadiansPerDegree - 15.0 * kRadiansPerDegree * i,
                                     kIrHeight_m};
    }
    m_sonar_cone = ConeParams{0.5 * config.sonar_cone_deg * kRadiansPerDegree, config.sonar_min_range_m,
                              config.sonar_max_range_m, config.sonar_smooth_max_incidence_deg * kRadiansPerDegree,
                              false, true};
    m_ir_cone = ConeParams{kIrHalfAngle_rad, 0.0, kIrMaxRange_m, kPi, true, false};
    m_sonar_trig = cone_trig(m_sonar_cone);
    m_ir_trig = cone_trig(m_ir_cone);
    m_reach_m = std::max(config.body_ring_radius_m, config.base_ring_radius_m) + config.sonar_max_range_m + 0.01;

    m_started = false;
    m_origin_us = m_time_us = 0;
    m_rx_credit = m_tx_credit = 0.0;
    m_rx_written = m_rx_read = 0;
    m_tx_written = m_tx_ready = m_tx_read = 0;
    m_id = 0;
    m_odometry_period_us = m_odometry_mask = 0;
    m_odometry_next_us = 0;
    m_dio_on = m_sonar_on = m_ir_on = false;
    m_echo_delay_us = 30000;
    m_ping_delay_us = m_set_delay_us = 0;
    m_sonar_group = 0;
    m_sonar_next_us = m_ir_next_us = 0;
    m_last_set_dir_us = 0;
    m_watchdog_armed = false;
    m_torque[0] = m_torque[1] = 0;
    m_accel_counts[0] = m_accel_counts[1] = 0;
    m_home_turns = static_cast<long long>(std::floor(config.home_offset_rad / kTwoPi));
    std::fill(m_bump, m_bump + kBodyPanels + kBasePanels, uint8_t{0});
    m_pressed = false;
    m_contact_x_m = m_contact_y_m = m_contact_height_m = 0.0;
    m_collisions = 0;
    m_struck = 0;
    m_clearance = at_start.found ? at_start.distance_m - config.robot_radius_m : 1e9;
    m_min_clearance = m_clearance;
    m_counters = DeviceCounters{};
    return true;
}

void RobotSim::host_to_robot(const uint8_t* bytes, size_t length) {
    for (size_t i = 0; i < length; ++i) {
        if (m_rx_written - m_rx_read >= kLinkRing_bytes) {
            m_counters.rx_overflow_bytes += static_cast<uint32_t>(length - i);
            return;
        }
        m_rx[m_rx_written++ % kLinkRing_bytes] = bytes[i];
    }
}

size_t RobotSim::robot_to_host(uint8_t* dst, size_t max_bytes) {
    size_t n = 0;
    while (n < max_bytes && m_tx_read < m_tx_ready) {
        dst[n++] = m_tx[m_tx_read++ % kLinkRing_bytes];
    }
    return n;
}

void RobotSim::advance_to(uint64_t now_us) {
    if (!m_started) {
        m_started = true;
        m_origin_us = now_us;
        return;
    }
    if (now_us < m_origin_us) {
        return;  // time never runs backwards
    }
    const uint64_t target_us = now_us - m_origin_us;
    while (m_time_us + kStep_us <= target_us) {
        step();
    }
}

Pose RobotSim::true_pose() const { return Pose{m_drive.x_m(), m_drive.y_m(), m_drive.heading_rad()}; }

namespace {

// The watchdog at a step's time: no MOT_AXIS_SET_DIR for watchdog_s halts
// a drive still moving or told to, once per silence. True when it halted.
bool watchdog_step(const SimConfig& config, uint64_t time_us, uint64_t last_set_dir_us, bool* armed,
                   SynchroDrive* drive) {
    const uint64_t watchdog_us = static_cast<uint64_t>(config.watchdog_s * kMicrosecondsPerSecond);
    if (!(config.watchdog_s > 0.0 && *armed && time_us - last_set_dir_us >= watchdog_us)) {
        return false;
    }
    *armed = false;  // once per silence
    if (drive->target_speed_mps() != 0.0 || drive->target_omega_radps() != 0.0 || drive->speed_mps() != 0.0 ||
        drive->omega_radps() != 0.0) {
        drive->halt();
        return true;
    }
    return false;
}

// A mover's travel after the physics step that ends at time_us, into
// *next_m; false while it still waits on its first waypoint (its delay).
bool travel_after_step(const Mover& mover, uint64_t time_us, double travelled_m, double* next_m) {
    if (static_cast<double>(time_us) / kMicrosecondsPerSecond <= mover.delay_s) {
        return false;
    }
    *next_m = travelled_m + mover.speed_mps * kStep_s;
    return true;
}

}  // namespace

// step()'s motion alone, on copies: the watchdog, the movers' travel and
// the drive's plan and commit, in step()'s order and by its rules
// (watchdog_step(), travel_after_step(): a mover's travel summed a step at
// a time).
bool RobotSim::predict_motion(uint64_t at_us, Pose* pose, MoverPoint* movers) const {
    if (!m_started || at_us <= m_time_us || m_rx_read != m_rx_written) {
        return false;
    }
    SynchroDrive drive = m_drive;
    bool watchdog_armed = m_watchdog_armed;
    for (uint64_t time_us = m_time_us + kStep_us; time_us <= at_us; time_us += kStep_us) {
        (void)watchdog_step(m_config, time_us, m_last_set_dir_us, &watchdog_armed, &drive);
        drive.commit(drive.plan(kStep_s), false);
    }
    for (size_t k = 0; k < m_movers.size(); ++k) {
        const Mover& mover = m_movers[k];
        double travelled = m_mover_travelled_m[k];
        bool moved = false;
        for (uint64_t time_us = m_time_us + kStep_us; time_us <= at_us; time_us += kStep_us) {
            moved = travel_after_step(mover, time_us, travelled, &travelled) || moved;
        }
        movers[k] = moved ? sim::mover_position(mover, m_mover_lengths[k], travelled) : m_mover_at[k];
    }
    *pose = Pose{drive.x_m(), drive.y_m(), drive.heading_rad()};
    return true;
}

bool RobotSim::hang_up_due() const { return m_started && m_faults.hang_up_due(m_time_us); }

DeviceCounters RobotSim::counters() const {
    DeviceCounters c = m_counters;
    c.garbage_bytes = m_decoder.garbage_bytes();
    c.faults = m_faults.counters();
    return c;
}

// ---- the physics step ------------------------------------------------------------

void RobotSim::step() {
    m_time_us += kStep_us;
    decode_input();

    if (watchdog_step(m_config, m_time_us, m_last_set_dir_us, &m_watchdog_armed, &m_drive)) {
        ++m_counters.watchdog_halts;
    }

    // The movers first, against the robot where it is; then the robot's
    // move, against the movers where they are now.
    const bool standing = std::fabs(m_drive.speed_mps()) < kStandingSpeed_mps;
    Clearance mover_contact{0.0, 0.0, 0.0, 0.0, false};
    const bool held_up = !m_movers.empty() && move_movers(&mover_contact);
    const DriveStep planned = m_drive.plan(kStep_s);
    const bool moves = planned.new_x_m != m_drive.x_m() || planned.new_y_m != m_drive.y_m();
    bool blocked = false;
    Clearance contact{0.0, 0.0, 0.0, 0.0, false};
    // Exact only where it matters: below the smallest clearance so far
    // (for min_clearance_m) and near contact (for the bump panels).
    const double cap_m = m_config.robot_radius_m + std::max(m_min_clearance, 2.0 * kBumpRelease_m);
    if (moves) {
        contact = m_movers.empty() ? m_nearest.nearest(m_geometry, planned.new_x_m, planned.new_y_m, cap_m)
                                   : nearest_with_movers(m_geometry, &m_nearest, planned.new_x_m, planned.new_y_m, cap_m);
        blocked = contact.found && contact.distance_m < m_config.robot_radius_m;
        if (!blocked) {
            m_clearance = contact.found ? contact.distance_m - m_config.robot_radius_m : cap_m;
            m_min_clearance = std::min(m_min_clearance, m_clearance);
        }
    } else if (!m_movers.empty()) {
        // The world moved round a robot that did not.
        contact = nearest_with_movers(m_geometry, &m_nearest, m_drive.x_m(), m_drive.y_m(), cap_m);
        m_clearance = contact.found ? contact.distance_m - m_config.robot_radius_m : cap_m;
        m_min_clearance = std::min(m_min_clearance, m_clearance);
    }
    m_drive.commit(planned, blocked);
    if (held_up && !blocked) {
        update_bumps(true, mover_contact, standing);  // a mover pressed against the robot
    } else if (moves || m_pressed || !m_movers.empty()) {
        update_bumps(blocked, contact, false);
    }
    const long long turns = static_cast<long long>(std::floor((m_drive.twist_rad() + m_config.home_offset_rad) / kTwoPi));
    if (turns != m_home_turns) {
        m_home_turns = turns;
        if (m_dio_on) {
            send_dio(kHeadingHomeAddress, 1);
        }
    }

    if (m_odometry_period_us != 0 && m_time_us >= m_odometry_next_us) {
        for (int axis = 0; axis < 2; ++axis) {
            if ((m_odometry_mask & (1u << axis)) != 0) {
                send_mot_report(axis);
            }
        }
        m_odometry_next_us += m_odometry_period_us;
        if (m_odometry_next_us <= m_time_us) {
            m_odometry_next_us = m_time_us + m_odometry_period_us;
        }
    }
    if (m_sonar_on && m_time_us >= m_sonar_next_us) {
        fire_sonar_group();
    }
    if (m_ir_on && m_time_us >= m_ir_next_us) {
        send_ir_report();
        m_ir_next_us += kIrPeriod_us;
    }

    // The outgoing line drains at its byte rate; an idle line banks nothing.
    if (m_config.link_bytes_per_s == 0) {
        m_tx_ready = m_tx_written;
    } else if (m_tx_ready < m_tx_written) {
        m_tx_credit += static_cast<double>(m_config.link_bytes_per_s) * kStep_s;
        const uint64_t n = std::min(static_cast<uint64_t>(m_tx_credit), m_tx_written - m_tx_ready);
        m_tx_ready += n;
        m_tx_credit -= static_cast<double>(n);
        if (m_tx_ready == m_tx_written) {
            m_tx_credit = 0.0;
        }
    }
}

void RobotSim::decode_input() {
    uint64_t budget = m_rx_written - m_rx_read;
    if (m_config.link_bytes_per_s != 0 && budget > 0) {
        m_rx_credit += static_cast<double>(m_config.link_bytes_per_s) * kStep_s;
        budget = std::min(budget, static_cast<uint64_t>(m_rx_credit));
        m_rx_credit -= static_cast<double>(budget);
    }
    if (m_rx_read + budget == m_rx_written) {
        m_rx_credit = 0.0;
    }
    for (uint64_t i = 0; i < budget; ++i) {
        const uint8_t byte = m_rx[m_rx_read++ % kLinkRing_bytes];
        switch (m_decoder.push(byte)) {
            case rflex::DecodeResult::none: break;
            case rflex::DecodeResult::frame:
                ++m_counters.frames_ok;
                execute(m_decoder.frame());
                break;
            case rflex::DecodeResult::bad_checksum: malformed(&m_counters.bad_checksum); break;
            case rflex::DecodeResult::bad_length: malformed(&m_counters.bad_length); break;
            case rflex::DecodeResult::bad_framing: malformed(&m_counters.bad_framing); break;
        }
    }
}

// ---- commands (fact sheet 3.1) -------------------------------------------------------

void RobotSim::execute(const rflex::Frame& frame) {
    using namespace rflex;
    const uint8_t* d = frame.data;
    // A frame with a good checksum but a length wrong for its opcode is
    // malformed after all: it moves from frames_ok to bad_length.
    auto need = [&](uint8_t length) {
        if (frame.length == length) {
            return true;
        }
        --m_counters.frames_ok;
        malformed(&m_counters.bad_length);
        return false;
    };
    auto bad_argument = [&]() {
        --m_counters.frames_ok;
        malformed(&m_counters.bad_argument);
    };
    auto unknown = [&]() {
        --m_counters.frames_ok;
        malformed(&m_counters.unknown_command);
    };
    const double cpm = m_config.drive.counts_per_m;
    const double cpr = m_config.drive.counts_per_rad;
    switch (frame.port) {
        case kSysPort:
            if (frame.opcode == kSysStatus) {
                if (need(0)) {
                    ++m_counters.sys_status_req;
                    send_sys_status();
                }
                return;
            }
            unknown();
            return;
        case kMotPort:
            switch (frame.opcode) {
                case kMotAxisSetDir: {
                    // axis u8, |velocity| u32, acceleration u32, torque u32, direction u8
                    if (!need(14)) {
                        return;
                    }
                    const uint8_t axis = d[0];
                    const uint8_t direction = d[13];
                    if (axis > 1 || direction > 1) {
                        bad_argument();
                        return;
                    }
                    const double speed = static_cast<double>(get_u32(d + 1)) * (direction == 1 ? 1.0 : -1.0);
                    const double accel = static_cast<double>(get_u32(d + 5));
                    m_accel_counts[axis] = get_u32(d + 5);
                    m_torque[axis] = get_u32(d + 9);
                    if (axis == 0) {
                        m_drive.command_translation(speed / cpm, accel / cpm);
                    } else {
                        m_drive.command_rotation(speed / cpr, accel / cpr);
                    }
                    ++m_counters.set_dir;
                    m_last_set_dir_us = m_time_us;
                    m_watchdog_armed = true;
                    return;
                }
                case kMotAxisSetPos: {
                    // axis u8, velocity u32, acceleration u32, torque u32, position u32 (CA's reset)
                    if (!need(17)) {
                        return;
                    }
                    if (d[0] > 1) {
                        bad_argument();
                        return;
                    }
                    m_drive.set_counts(d[0], static_cast<int32_t>(get_u32(d + 13)));
                    ++m_counters.set_pos;
                    return;
                }
                case kMotSetDefaults:
                    if (need(0)) {
                        m_drive.set_defaults();
                        m_accel_counts[0] = static_cast<uint32_t>(m_config.drive.default_accel_mps2 * cpm);
                        m_accel_counts[1] = static_cast<uint32_t>(m_config.drive.default_alpha_radps2 * cpr);
                        ++m_counters.set_defaults;
                    }
                    return;
                case kMotBrakeSet:
                    if (need(0)) {
                        m_drive.set_braked(true);
                        ++m_counters.brake_set;
                    }
                    return;
                case kMotBrakeRelease:
                    if (need(0)) {
                        m_drive.set_braked(false);
                        ++m_counters.brake_release;
                    }
                    return;
                case kMotSystemReportReq: {
                    // period u32 (microseconds, fact sheet 5), axis mask u32
                    if (!need(8)) {
                        return;
                    }
                    const uint32_t period_us = get_u32(d);
                    m_odometry_mask = get_u32(d + 4);
                    // Faster than the physics step would only repeat the same state.
                    m_odometry_period_us = period_us == 0 ? 0 : std::max<uint32_t>(period_us, kStep_us);
                    m_odometry_next_us = m_time_us + m_odometry_period_us;
                    ++m_counters.odometry_req;
                    return;
                }
                default: unknown(); return;
            }
        case kJstkPort:
            if (frame.opcode == kJstkGetState && need(0)) {
                ++m_counters.joystick_req;
                uint8_t data[13] = {};  // timestamp, X, Y, buttons: a joystick at rest
                put_u32(data, timestamp_ms());
                send(kJstkPort, kJstkGetState, data, sizeof data);
                ++m_counters.joystick_reports;
            } else if (frame.opcode != kJstkGetState) {
                unknown();
            }
            return;
        case kSonarPort:
            if (frame.opcode != kSonarRun) {
                unknown();
                return;
            }
            // echo delay u32, ping delay u32, set delay u32, mode u8 (2 on, 0 off)
            if (!need(13)) {
                return;
            }
            if (d[12] != kModeOn && d[12] != kModeOff) {
                bad_argument();
                return;
            }
            if (frame.id != kSonarRunId) {
                ++m_counters.sonar_run_unexpected_id;
            }
            ++m_counters.sonar_run;
            m_sonar_on = d[12] == kModeOn;
            if (m_sonar_on) {
                // An echo window shorter than the step cannot be simulated.
                m_echo_delay_us = std::max<uint32_t>(get_u32(d), kStep_us);
                m_ping_delay_us = get_u32(d + 4);
                m_set_delay_us = get_u32(d + 8);
                m_sonar_cone.max_range_m = std::min(
                    m_config.sonar_max_range_m,
                    kHalfSpeedOfSound_mps * static_cast<double>(m_echo_delay_us) / kMicrosecondsPerSecond);
                m_sonar_group = 0;
                m_sonar_next_us = m_time_us + m_echo_delay_us;
            }
            return;
        case kDioPort:
            if (frame.opcode != kDioReportsReq) {
                unknown();
                return;
            }
            if (need(4)) {
                // The period paces nothing here: DIO reports are events, sent
                // when a panel or the home switch changes. 0 turns them off.
                m_dio_on = get_u32(d) != 0;
                ++m_counters.dio_req;
            }
            return;
        case kIrPort:
            if (frame.opcode != kIrRun) {
                unknown();
                return;
            }
            if (!need(21)) {
                return;
            }
            if (d[20] != kModeOn && d[20] != kModeOff) {
                bad_argument();
                return;
            }
            ++m_counters.ir_run;
            m_ir_on = d[20] == kModeOn;
            m_ir_next_us = m_time_us + kIrPeriod_us;
            return;
        default: unknown(); return;
    }
}

// ---- reports (fact sheet 3.2) --------------------------------------------------------

void RobotSim::send(uint8_t port, uint8_t opcode, const uint8_t* data, uint8_t length) {
    rflex::Frame frame;
    frame.port = port;
    frame.id = m_id++;  // the rFLEX numbers its packets (fact sheet 2)
    frame.opcode = opcode;
    frame.length = length;
    for (size_t i = 0; i < length; ++i) {
        frame.data[i] = data[i];
    }
    uint8_t wire[rflex::kMaxWireFrame_bytes];
    const size_t encoded = rflex::encode_frame(frame, wire, sizeof wire);
    uint8_t out[rflex::kMaxWireFrame_bytes + kMaxGarbage_bytes];
    const size_t n = m_faults.apply(wire, encoded, m_time_us, out);
    if (n == 0) {
        return;
    }
    if (kLinkRing_bytes - (m_tx_written - m_tx_read) < n) {
        ++m_counters.tx_overflow_frames;  // the host is not reading: drop the whole frame
        return;
    }
    for (size_t i = 0; i < n; ++i) {
        m_tx[m_tx_written++ % kLinkRing_bytes] = out[i];
    }
    if (m_config.link_bytes_per_s == 0) {
        m_tx_ready = m_tx_written;
    }
    ++m_counters.reports_sent;
}

void RobotSim::send_mot_report(int axis) {
    // rv u32, timestamp u32, axis u8, position s32, velocity s32, acceleration u32, torque u32 (LEN 25)
    uint8_t data[25];
    put_u32(data, 0);  // "rv": meaning unknown, no driver reads it
    put_u32(data + 4, timestamp_ms());
    data[8] = static_cast<uint8_t>(axis);
    const int32_t position = axis == 0 ? m_drive.distance_counts() : m_drive.bearing_counts();
    const double velocity = axis == 0 ? m_drive.speed_mps() * m_config.drive.counts_per_m
                                      : m_drive.omega_radps() * m_config.drive.counts_per_rad;
    put_u32(data + 9, static_cast<uint32_t>(position));
    put_u32(data + 13, static_cast<uint32_t>(static_cast<int32_t>(std::lround(velocity))));
    put_u32(data + 17, m_accel_counts[axis]);
    put_u32(data + 21, m_torque[axis]);
    send(rflex::kMotPort, rflex::kMotSystemReport, data, sizeof data);
    ++m_counters.mot_reports;
}

void RobotSim::send_sys_status() {
    // timestamp u32, battery raw u32, brake u8 (LEN 9)
    uint8_t data[9];
    put_u32(data, timestamp_ms());
    const double raw = std::max(0.0, (m_config.battery_v - kBatteryOffset_v) * kBatteryRawPerVolt);
    put_u32(data + 4, static_cast<uint32_t>(std::lround(raw)));
    data[8] = m_drive.braked() ? 1 : 0;
    send(rflex::kSysPort, rflex::kSysStatus, data, sizeof data);
    ++m_counters.sys_reports;
}

void RobotSim::send_dio(uint8_t address, uint16_t value) {
    // timestamp u32, address u8, data u16 (LEN 7)
    uint8_t data[7];
    put_u32(data, timestamp_ms());
    data[4] = address;
    put_u16(data + 5, value);
    send(rflex::kDioPort, rflex::kDioReport, data, sizeof data);
    ++m_counters.dio_reports;
}

uint8_t RobotSim::sonar_id(int sonar_index) {
    if (sonar_index < kRingSonars) {
        return static_cast<uint8_t>(kSonarIdPerBank * (sonar_index / kBodySlots) + sonar_index % kBodySlots);
    }
    const int j = sonar_index - kRingSonars;
    return static_cast<uint8_t>(kSonarIdPerBank * (kFirstBaseBank + j / kBaseSlots) + j % kBaseSlots);
}

double RobotSim::sonar_range_m(int sonar_index, bool with_noise) {
    const double heading = sonar_index < kRingSonars ? m_drive.heading_rad() : m_base_heading;
    if (with_noise && m_sonar_rng.chance(m_config.sonar_misreading_rate)) {
        return m_config.sonar_min_range_m +
               m_sonar_rng.uniform() * (m_sonar_cone.max_range_m - m_config.sonar_min_range_m);
    }
    return m_geometry.cast(m_sonar_mounts[sonar_index], heading, m_sonar_cone, m_sonar_trig);
}

namespace {
uint16_t range_to_counts(double range_m) {
    if (range_m < 0.0) {
        return kNoEchoCounts;
    }
    return static_cast<uint16_t>(std::min<long>(std::lround(range_m * kSonarCountsPerM), kMaxEchoCounts));
}
}  // namespace

uint16_t RobotSim::sonar_counts(int sonar_index) {
    m_geometry.gather(m_drive.x_m(), m_drive.y_m(), m_reach_m);
    return range_to_counts(sonar_range_m(sonar_index, false));
}

void RobotSim::sweep(double* ranges_m) {
    m_geometry.gather(m_drive.x_m(), m_drive.y_m(), m_reach_m);
    for (int i = 0; i < kSonars; ++i) {
        ranges_m[i] = sonar_range_m(i, false);
    }
}

void RobotSim::fire_sonar_group() {
    // retval u32, timestamp u32, then (id u8, range u16) per sonar of the group.
    constexpr size_t kMaxRecords = 6 + 8;
    uint8_t data[8 + 3 * kMaxRecords];
    put_u32(data, 0);
    put_u32(data + 4, timestamp_ms());
    size_t n = 8;
    m_geometry.gather(m_drive.x_m(), m_drive.y_m(), m_reach_m);
    const int k = m_sonar_group;
    auto record = [&](int index) {
        data[n] = sonar_id(index);
        put_u16(data + n + 1, range_to_counts(sonar_range_m(index, true)));
        n += 3;
    };
    for (int bank = 0; bank < kFirstBaseBank; ++bank) {
        record(bank * kBodySlots + k);
    }
    if (k < kBaseSlots) {
        for (int bank = 0; bank < 14 - kFirstBaseBank; ++bank) {
            record(kRingSonars + bank * kBaseSlots + k);
        }
    }
    send(rflex::kSonarPort, rflex::kSonarReport, data, static_cast<uint8_t>(n));
    ++m_counters.sonar_reports;
    m_sonar_group = (k + 1) % kSonarGroups;
    m_sonar_next_us = m_time_us + m_ping_delay_us + m_echo_delay_us + (m_sonar_group == 0 ? m_set_delay_us : 0);
}

void RobotSim::send_ir_report() {
    // banks u8, then per bank: 4 bytes (timestamp), 8 readings, 1 reserved (LEN 79)
    uint8_t data[1 + kIrBanks * kIrBank_bytes] = {};
    data[0] = kIrBanks;
    m_geometry.gather(m_drive.x_m(), m_drive.y_m(), m_config.body_ring_radius_m + kIrMaxRange_m + 0.01);
    for (int bank = 0; bank < kIrBanks; ++bank) {
        uint8_t* b = data + 1 + static_cast<size_t>(bank) * kIrBank_bytes;
        put_u32(b, timestamp_ms());
        for (int j = 0; j < kIrPerBank; ++j) {
            const double r = m_geometry.cast(m_ir_mounts[bank * kIrPerBank + j], m_drive.heading_rad(), m_ir_cone, m_ir_trig);
            uint8_t raw = 0;  // nothing within 0.8 m: no light returns
            if (r >= 0.0) {
                raw = static_cast<uint8_t>(std::min(255.0, std::round(std::sqrt(kIrA / std::max(r, 1e-3)))));
            }
            b[4 + j] = raw;
        }
        b[12] = kIrReserved;
    }
    send(rflex::kIrPort, rflex::kIrReport, data, sizeof data);
    ++m_counters.ir_reports;
}

// ---- movers --------------------------------------------------------------------------

bool RobotSim::move_movers(Clearance* contact) {
    const double x = m_drive.x_m();
    const double y = m_drive.y_m();
    bool held_up = false;
    for (size_t k = 0; k < m_movers.size(); ++k) {
        const Mover& mover = m_movers[k];
        double travelled = 0.0;
        if (!travel_after_step(mover, m_time_us, m_mover_travelled_m[k], &travelled)) {
            continue;  // still waiting on its first waypoint
        }
        const MoverPoint next = sim::mover_position(mover, m_mover_lengths[k], travelled);
        m_geometry.set_mover_position(k, next.x_m, next.y_m);
        // (Measured only when it may be within the robot's radius.)
        if (!m_geometry.mover_surely_beyond(k, x, y, m_config.robot_radius_m) &&
            m_geometry.mover_clearance(k, x, y).distance_m < m_config.robot_radius_m) {
            // It would enter the robot: it stays where it was, touching.
            const MoverPoint& at = m_mover_at[k];
            m_geometry.set_mover_position(k, at.x_m, at.y_m);
            *contact = m_geometry.mover_clearance(k, x, y);
            held_up = true;
            continue;
        }
        m_mover_travelled_m[k] = travelled;
        m_mover_at[k] = next;
    }
    return held_up;
}

// ---- bumps ---------------------------------------------------------------------------

void RobotSim::update_bumps(bool blocked, const Clearance& contact, bool struck) {
    const bool was_pressed = m_pressed;
    if (blocked) {
        m_pressed = true;
        m_contact_x_m = contact.point_x_m;
        m_contact_y_m = contact.point_y_m;
        m_contact_height_m = contact.height_m;
    } else if (m_pressed && contact.found && m_clearance <= kBumpRelease_m) {
        m_contact_x_m = contact.point_x_m;  // sliding along: the contact moves
        m_contact_y_m = contact.point_y_m;
        m_contact_height_m = contact.height_m;
    } else if (m_pressed && m_clearance > kBumpRelease_m) {
        m_pressed = false;
    }
    if (m_pressed && !was_pressed) {
        ++(struck ? m_struck : m_collisions);
    }
    uint8_t masks[kBodyPanels + kBasePanels] = {};
    if (m_pressed) {
        const double bearing = std::atan2(m_contact_y_m - m_drive.y_m(), m_contact_x_m - m_drive.x_m());
        // Panels are numbered clockwise from the rear-left (fact sheet 4.3):
        // u is the clockwise angle from straight behind.
        const double u_base = wrap_positive_rad(kPi - (bearing - m_base_heading));
        const double base_width = kTwoPi / kBasePanels;
        const int j = std::min(kBasePanels - 1, static_cast<int>(u_base / base_width));
        const int zj = std::min(3, static_cast<int>((u_base - j * base_width) / (base_width / 4)));
        masks[kBodyPanels + j] = static_cast<uint8_t>(1u << zj);
        if (m_contact_height_m >= kBodyBumpHeight_m) {
            const double u_body = wrap_positive_rad(kPi - (bearing - m_drive.heading_rad()));
            const double body_width = kTwoPi / kBodyPanels;
            const int i = std::min(kBodyPanels - 1, static_cast<int>(u_body / body_width));
            const int zi = std::min(3, static_cast<int>((u_body - i * body_width) / (body_width / 4)));
            masks[i] = static_cast<uint8_t>(1u << zi);
        }
    }
    for (int p = 0; p < kBodyPanels + kBasePanels; ++p) {
        if (masks[p] != m_bump[p]) {
            m_bump[p] = masks[p];
            if (m_dio_on) {
                send_dio(static_cast<uint8_t>(p < kBodyPanels ? kFirstBodyPanelAddress + p
                                                              : kFirstBasePanelAddress + (p - kBodyPanels)),
                         masks[p]);
            }
        }
    }
}

}  // namespace sim
