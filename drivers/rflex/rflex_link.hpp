//! \file rflex_link.hpp
//! The host side of the rFLEX link: start-up, polling, velocity streaming,
//! reports into state, health, safety stops and shutdown.
//!
//! Calling rate: poll() once per 10 ms superloop tick. Reads and writes only
//! through hal/serial.hpp; time comes in as now_us arguments. Never blocks.
//! Memory: everything inside the object (about 2.5 KB + 48 sonar readings);
//! declare it static. Not reentrant (single-threaded firmware).
//!
//! Pacing (fact sheet section 5: the robot loses commands when flooded; PL
//! waits for 10 ms of line silence after each frame): at most ONE frame
//! enters the TX ring per poll(), and never sooner than min_frame_gap_us
//! (5 ms) after the previous one, so with 10 ms ticks there is one frame per
//! tick and 7-10 ms of silence after each (a 30-byte frame takes 2.6 ms at
//! 115200 baud). Per tick the slot goes, in order, to: the rotation half of
//! a velocity pair already begun; a due velocity pair (translation first);
//! the next queued command; a due SYS_STATUS request. Velocity frames are
//! built when sent, from the latest command, so a stop never waits behind
//! old velocities. So the pair goes out at 10 Hz (translation at t, rotation
//! at t + 10 ms) and SYS_STATUS at 1 Hz.
//!
//! Health: initializing (after begin, until the start-up sequence is out and
//! both an odometry pair and a sonar report arrived after it), ok, stale (the
//! last odometry pair is older than stale_after_us = 300 ms, or the last
//! sonar report older than sonar_stale_after_us), down (hang-up or serial
//! error; stays down until begin() again). Leaving ok zeroes the command,
//! sends zeros, and re-sends the start-up sequence (re-initialisation, again
//! every reinit_retry_us while the robot stays silent). Stale ends only when
//! the re-init has gone out AND fresh reports arrived after it. Commands
//! given while not ok are ignored (zero is sent), so motion resumes only on
//! a new command after recovery.
//!
//! Bumps: a DIO report of a pressed zone stops at once (zero pair next tick),
//! names the panel in stop_reason(), and positive v is refused while any
//! zone is pressed; v <= 0 and turning are allowed (backing away).
//!
//! estop(): zero pair next tick, then BRAKE_SET; commands are refused until
//! clear_estop() (which queues BRAKE_RELEASE). A re-init during estop sends
//! BRAKE_SET in place of BRAKE_RELEASE.
//!
//! TX: a static ring of kTxRing_bytes. A write that would block (or a short
//! write) keeps the bytes for the next poll. A frame that does not fit in the
//! ring is dropped whole and counted (velocity and status frames; queued
//! commands wait in the queue instead). A full command queue drops the new
//! command, counted.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/serial.hpp"
#include "rflex/b21r_model.hpp"
#include "rflex/commands.hpp"
#include "rflex/frame.hpp"
#include "rflex/reports.hpp"

namespace drv {
namespace rflex {

struct LinkConfig {
    B21rModel model;
    //! Report streams: 100000 us in every reference driver (section 5, units [unsure]).
    uint32_t odometry_period_us = 100000;
    uint32_t dio_period_us = 100000;
    //! Sonar timing (section 4.2): echo 30000 us, ping 0, set 0.
    uint32_t sonar_echo_delay_us = 30000;
    uint32_t sonar_ping_delay_us = 0;
    uint32_t sonar_set_delay_us = 0;
    //! Translational acceleration of every velocity command: PL's B21r cfg 0.5 m/s^2.
    double trans_accel_mps2 = 0.5;
    //! Start-up SET_DIR accelerations: PL's rflex_initialize (0.5 m/s^2, 0.017 rad/s^2).
    double init_trans_accel_mps2 = 0.5;
    double init_rot_accel_radps2 = 0.017;
    //! Commands are clamped to these. Not from the fact sheet: the B21r's
    //! drive tops out around 1 m/s; rotation limited to a quarter turn per second.
    double max_v_mps = 1.0;
    double max_omega_radps = kPi / 2.0;
    //! Section 8: release the brake at start-up (CA does; PL on request).
    bool release_brake_at_start = true;
    //! Section 5: the velocity pair at a steady 10 Hz.
    uint32_t velocity_period_us = 100000;
    //! SYS_STATUS request rate (section 5: 0.1-1 Hz; ROS warns that more overwhelms it).
    uint32_t status_period_us = 1000000;
    //! See the pacing rule in the file header.
    uint32_t min_frame_gap_us = 5000;
    //! Odometry older than this: stale (three missed 100 ms reports).
    uint32_t stale_after_us = 300000;
    //! The ages are sampled by the 10 ms poll, whose wake-up jitters on a
    //! real kernel: a poll landing up to this much before the limit still
    //! counts as the poll at the limit, so the zero goes out within 300 ms of
    //! the last report rather than one tick later. Well under a tick, so a
    //! poll a whole tick early (290 ms) never trips it.
    uint32_t stale_poll_tolerance_us = 5000;
    //! Sonar reports older than this: stale too (the robot must not drive
    //! blind). Generous because a full sweep's rate is undocumented; 0 turns
    //! the sonar check off.
    uint32_t sonar_stale_after_us = 2000000;
    //! While stale and silent, the start-up sequence is sent again this often.
    uint32_t reinit_retry_us = 1000000;
    //! shutdown_done() becomes true after this even if the port never drains.
    uint32_t shutdown_timeout_us = 1000000;
    //! A step between two odometry pairs larger than this is a counter reset
    //! or corruption, not motion (ROS discards > 50 m): re-referenced, counted.
    //! 5 m is 50 steps' worth at 1 m/s, so a stale gap of a few seconds still
    //! integrates; a bearing step beyond half a turn has no defined direction.
    double max_odometry_step_m = 5.0;
    double max_odometry_step_rad = kPi;
};

enum class Health : uint8_t { initializing, ok, stale, down, };
const char* health_name(Health health);

struct Odometry {
    double x_m;          //!< in the odometry frame: the pose at the first report
    double y_m;
    double theta_rad;    //!< integrated bearing, (-pi, pi]
    double v_mps;        //!< from the translation report's velocity
    double omega_radps;  //!< from the rotation report's velocity
    int32_t distance_counts;  //!< last raw axis 0 position
    int32_t bearing_counts;   //!< last raw axis 1 position (for the base ring's twist)
    bool valid;          //!< a reference is set and the link is not stale or down
    uint64_t stamp_us;   //!< when the last pair was integrated
};

struct SonarReading {
    double range_m;
    uint16_t raw;
    bool valid;         //!< inside the model's band and an echo
    uint64_t stamp_us;  //!< when it arrived (0: never)
};

struct IrReading {
    double range_m;  //!< PL's conversion; 0 when no reading
    uint8_t raw;
    uint64_t stamp_us;
};

struct Bumps {
    uint16_t pressed_panels;          //!< bit p = panel p (DIO address 0x40 + p) has a zone pressed
    uint8_t zones[kBumpPanels];       //!< per panel, bit z = zone z pressed
};

struct LinkCounters {
    uint32_t frames_rx;         //!< good frames received
    uint32_t frames_tx;         //!< frames put into the TX ring
    uint32_t checksum_errors;
    uint64_t garbage_bytes;
    uint32_t truncated_frames;
    uint32_t oversized_frames;
    uint32_t unknown_frames;    //!< good frames nobody parses (or too short for their opcode)
    uint32_t unknown_sonar_ids;
    uint32_t nudges;            //!< fields moved to keep 0x1B off the wire
    uint32_t stale_events;
    uint32_t reinits;           //!< start-up sequences queued (begin included)
    uint32_t tx_would_block;    //!< writes that took less than offered
    uint32_t tx_dropped_frames; //!< frames that found the TX ring full
    uint32_t tx_queue_drops;    //!< commands that found the queue full
    uint32_t serial_errors;     //!< hang-ups and errors
    uint32_t odometry_jumps;    //!< implausible steps discarded
    uint32_t home_events;       //!< DIO 0x31 (heading home index) events
    uint32_t bump_events;       //!< a panel going from released to pressed
};

class RflexLink {
public:
    static constexpr size_t kTxRing_bytes = 256;      //!< two start-up sequences (120 bytes each)
    static constexpr size_t kCommandQueue_frames = 16;  //!< start-up 7 + shutdown 8, with room
    //! Bytes drained per poll: 10 ms at 115200 baud is 115; 1024 lets a
    //! backlog clear quickly while bounding the work (a few microseconds).
    static constexpr size_t kMaxRxPerPoll_bytes = 1024;
    static constexpr size_t kStopReason_chars = 64;

    explicit RflexLink(const LinkConfig& config);

    //! Takes the (open) port and queues the start-up sequence (section 8):
    //! odometry stream (mask 3) -> DIO stream -> MOT_SET_DEFAULTS -> SET_DIR
    //! per axis -> BRAKE_RELEASE -> SONAR_RUN on. Health becomes initializing.
    //! Call again after reopening a port that went down.
    void begin(hal::SerialPort port, uint64_t now_us);

    //! One tick: drain received bytes (bounded), update state and health,
    //! send at most one frame (pacing above) and flush the TX ring.
    void poll(uint64_t now_us);

    //! Sets the velocity to stream (clamped; refused as described above).
    void command_velocity(double v_mps, double omega_radps);
    //! Zero velocity, sent at the next tick.
    void stop();
    //! Zero velocity and brake; latches until clear_estop().
    void estop();
    //! Queues BRAKE_RELEASE and accepts commands again.
    void clear_estop();

    //! Non-blocking shutdown (section 8): zero velocity -> sonar off -> IR off
    //! -> odometry and DIO streams off -> SET_DEFAULTS -> BRAKE_SET.
    void begin_shutdown(uint64_t now_us);
    //! The shutdown sequence is on the wire (or the link is down, or it timed out).
    bool shutdown_done() const { return m_shutdown_done; }

    Health health() const { return m_health; }
    const Odometry& odometry() const { return m_odometry; }
    const SonarReading& sonar(size_t index) const;  //!< index < kMaxSonars
    const IrReading& ir(size_t index) const;        //!< index < kIrs
    const Bumps& bumps() const { return m_bumps; }
    bool bumped() const { return m_bumps.pressed_panels != 0; }
    double battery_v() const { return m_battery_v; }  //!< 0 until the first SYS_STATUS
    bool brake_engaged() const { return m_brake_engaged; }  //!< as last reported; true until then
    bool estopped() const { return m_estop; }
    //! What the velocity stream sends now.
    double commanded_v_mps() const { return m_cmd_v_mps; }
    double commanded_omega_radps() const { return m_cmd_omega_radps; }
    //! Why the robot is stopped ("-" when it is commanded to move).
    const char* stop_reason() const { return m_stop_reason; }
    //! Bearing counts at the last heading-home (0x31) event.
    int32_t last_home_bearing_counts() const { return m_last_home_bearing_counts; }
    LinkCounters counters() const;
    size_t tx_pending_bytes() const { return m_tx_length; }
    const LinkConfig& config() const { return m_config; }

private:
    struct QueuedCommand {
        CommandFrame frame;
        bool ends_sequence;  //!< last frame of the start-up or shutdown sequence
    };

    void receive(uint64_t now_us);
    void handle_frame(const Frame& frame, uint64_t now_us);
    void handle_mot(const MotReport& report, uint64_t now_us);
    void integrate(uint64_t now_us);
    void handle_sonar(const SonarReport& report, uint64_t now_us);
    void handle_dio(const DioReport& report);
    void handle_ir(const IrReport& report, uint64_t now_us);
    void update_health(uint64_t now_us);
    void enter_stale(const char* reason);
    void go_down(const char* reason);
    void queue_startup();
    bool enqueue(const CommandFrame& frame, bool ends_sequence);
    void transmit(uint64_t now_us);
    bool pick_frame(CommandFrame* frame, bool* ends_sequence);
    bool push_tx(const CommandFrame& frame);
    void flush_tx();
    void zero_command_now(const char* reason);
    void set_reason(const char* text);
    void count_nudges(const CommandFrame& frame) { m_counters.nudges += frame.nudges; }

    LinkConfig m_config;
    hal::SerialPort m_port;
    bool m_begun;
    Health m_health;
    FrameDecoder m_decoder;

    // Command and velocity stream.
    double m_cmd_v_mps;
    double m_cmd_omega_radps;
    bool m_estop;
    bool m_velocity_due;
    bool m_rotation_pending;
    uint64_t m_next_velocity_us;
    bool m_status_due;
    uint64_t m_next_status_us;

    // Start-up / re-init / shutdown sequencing.
    bool m_init_done;
    bool m_init_marker_sent;  //!< the last start-up frame is in the ring
    uint64_t m_init_done_us;
    bool m_odo_since_init;
    bool m_sonar_since_init;
    bool m_shutting_down;
    bool m_shutdown_marker_sent;
    bool m_shutdown_done;
    uint64_t m_shutdown_start_us;

    // Command queue (FIFO of whole frames).
    QueuedCommand m_queue[kCommandQueue_frames];
    size_t m_queue_head;
    size_t m_queue_length;

    // TX ring and pacing.
    uint8_t m_tx[kTxRing_bytes];
    size_t m_tx_head;
    size_t m_tx_length;
    bool m_sent_any;
    uint64_t m_last_frame_us;

    // Reports.
    uint64_t m_last_odo_us;
    uint64_t m_last_sonar_us;
    uint8_t m_axes_seen;  //!< bit per axis reported since the last integration
    int32_t m_new_distance_counts;
    int32_t m_new_bearing_counts;
    bool m_odo_reference;
    Odometry m_odometry;
    SonarReading m_sonar[kMaxSonars];
    IrReading m_ir[kIrs];
    Bumps m_bumps;
    double m_battery_v;
    bool m_brake_engaged;
    int32_t m_last_home_bearing_counts;
    char m_stop_reason[kStopReason_chars];
    LinkCounters m_counters;
};

}  // namespace rflex
}  // namespace drv
