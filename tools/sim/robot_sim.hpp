//! \file robot_sim.hpp
//! The simulated B21r: what sits behind the rFLEX serial link. Used
//! in-process by b21r-sim (behind the simulation HAL's serial port, on a
//! virtual clock) and by b21r-robot (on a pseudo-terminal, in real time).
//!
//! The caller moves bytes and time: host_to_robot() gives it what the host
//! wrote, advance_to() simulates up to a time, robot_to_host() takes what the
//! robot sent. Inside, a fixed 1 ms physics step (kStep_us) runs the synchro
//! drive, the collision test and bump panels, the command decoder, the
//! watchdog and the report streams, so results do not depend on how the
//! caller slices time.
//!
//! Memory: init() allocates (obstacle geometry); host_to_robot, robot_to_host
//! and advance_to never do. The byte streams are fixed rings of
//! kLinkRing_bytes each way; overflow drops (a whole frame outbound, bytes
//! inbound) and counts.
//!
//! Model choices (see also geometry.hpp, synchro_drive.hpp, faults.hpp):
//! * Link: 115200 8N1 by default, 11520 bytes/s each way; 0 = unlimited.
//! * Sonar firing: each of the 14 sonar boards fires one transducer at a
//!   time, all boards in parallel. Group k (k = 0..3) is slot k of every
//!   bank: 6 body sonars 60 deg apart, plus (k < 3) 8 base sonars 45 deg
//!   apart. A group listens for the commanded echo delay (30 ms), then its
//!   SONAR_REPORT goes out (3-byte records, id = 16 x bank + slot, range in
//!   counts = metres x 1476); then the ping delay, and after group 3 the set
//!   delay. A full sweep of 48 takes 4 x 30 ms = 120 ms.
//! * Range limits: 0.2-4 m; nearer echoes read 0.2 m (ring-down blanking);
//!   none beyond min(4 m, sound's round trip in the echo delay: 343/2 m/s x
//!   delay) reads kNoEchoCounts = 32766, the value CARMEN treats as no echo
//!   (fact sheet 3.2).
//! * Rings: body ring r = 0.25 m at 0.75 m above the floor, sonar 0 at
//!   172.5 deg from the heading (PL's cfg); base ring r = 0.26 m at 0.30 m,
//!   sonar 0 at 240 deg from the base's heading (PL); 15 deg apart, angles
//!   decreasing with the index (fact sheet 4.2).
//! * Bumps: the robot is a 0.26 m disc. A move that would enter an obstacle
//!   is refused (the wheels stall, no distance is counted) and presses the
//!   base panel at the contact's bearing from the base (0x46 + j, panels
//!   45 deg wide centred at 157.5 - 45 j deg) and, for an obstacle at least
//!   kBodyBumpHeight_m tall, the body panel at its bearing from the heading
//!   (0x40 + i, 60 deg wide centred at 150 - 60 i deg). Zone z (bit z of the
//!   data) is the z-th quarter of the panel, clockwise. A panel stays
//!   pressed until the clearance exceeds kBumpRelease_m. A DIO_REPORT goes
//!   out on every change (press, zone change, release with data 0).
//! * Movers (world.hpp's obstacles that move): each advances along its path
//!   at its speed every physics step, on the virtual clock, before the
//!   robot's own move; the sonar, the IR, the camera (sim_camera_source.hpp)
//!   and the collision test see it where it is in that step. A mover never
//!   passes through the robot: a step that would bring it within the
//!   robot's radius is not taken, and it waits there, pressing the bump
//!   panel at the contact, until the robot has moved off its way (movers
//!   ignore the other obstacles and each other: the world's author keeps
//!   their ways clear). Blame: a contact that begins while the robot
//!   translates (faster than kStandingSpeed_mps) is one of collisions(),
//!   whoever moved into whom, since a moving robot must keep clear of what
//!   it can see coming; a mover that runs into a robot standing still
//!   (turning on the spot included: a round synchro-drive body sweeps
//!   nothing) is counted in struck(), not as the robot's collision.
//! * Home index: a DIO_REPORT at 0x31 (data 1) whenever the enclosure's
//!   twist relative to the base crosses a multiple of 360 deg (home = the
//!   power-on alignment plus config.home_offset_rad).
//! * Watchdog: no MOT_AXIS_SET_DIR for watchdog_s (1.0 s, like CARMEN's host
//!   timeout; the real interval is unknown, fact sheet 5) halts both axes at
//!   the maximum deceleration, once per silence.
//! * Brake: engaged at power-on; while engaged the robot does not move and
//!   setting it drops the targets. MOT_SET_DEFAULTS does not release it.
//! * IR: 24 sensors on the enclosure (the body sonar angles, 0.45 m high),
//!   0.1-0.8 m, raw = sqrt(4000 / range) (the inverse of PL's conversion),
//!   0 for nothing seen; glass is transparent to them. One IR_REPORT of 6
//!   banks every 100 ms while IR is on.
//! * Timestamps in reports: milliseconds since power-on (the unit is unknown,
//!   fact sheet 3.2; no driver uses them). Report ids count up per frame.
#pragma once

#include <cstddef>
#include <cstdint>

#include <vector>

#include "faults.hpp"
#include "geometry.hpp"
#include "mover.hpp"
#include "rflex_device_codec.hpp"
#include "synchro_drive.hpp"
#include "world.hpp"

namespace sim {

constexpr uint64_t kStep_us = 1000;            //!< the fixed physics step
constexpr size_t kLinkRing_bytes = 8192;       //!< each way: ~0.7 s of a saturated 115200 link
constexpr uint16_t kNoEchoCounts = 32766;      //!< CARMEN's "no echo" (fact sheet 3.2)
constexpr double kSonarCountsPerM = 1476.0;    //!< fact sheet 4.1
constexpr int kRingSonars = 24;
constexpr int kSonars = 2 * kRingSonars;       //!< index 0-23 body ring, 24-47 base ring
constexpr int kSonarGroups = 4;
constexpr int kBodyPanels = 6;
constexpr int kBasePanels = 8;
constexpr uint8_t kFirstBodyPanelAddress = 0x40;
constexpr uint8_t kFirstBasePanelAddress = 0x46;
constexpr uint8_t kHeadingHomeAddress = 0x31;  //!< fact sheet 3.2 (49)
constexpr double kBodyBumpHeight_m = 0.5;      //!< obstacles this tall also touch the enclosure's panels
constexpr double kBumpRelease_m = 0.002;       //!< panel travel: released beyond this clearance
constexpr int kIrSensors = 24;
constexpr uint64_t kIrPeriod_us = 100000;
//! Slower than this the robot is standing still when a mover meets it (robot_sim.hpp's blame rule).
constexpr double kStandingSpeed_mps = 0.001;

struct SimConfig {
    uint64_t seed = 1;
    DriveConfig drive;
    double robot_radius_m = 0.26;          //!< the base skirt (fact sheet 4.3)
    //! Enclosure heading minus the home switch position, at power-on.
    double home_offset_rad = 0.0;
    // Sonar.
    double sonar_cone_deg = 15.0;          //!< full cone angle
    double sonar_min_range_m = 0.2;
    double sonar_max_range_m = 4.0;
    double sonar_smooth_max_incidence_deg = 30.0;
    double sonar_misreading_rate = 0.002;  //!< per reading: a random range instead (crosstalk, noise)
    double body_ring_height_m = 0.75;
    double base_ring_height_m = 0.30;
    double body_ring_radius_m = 0.25;
    double base_ring_radius_m = 0.26;
    double body_ring_start_deg = 172.5;
    double base_ring_start_deg = 240.0;
    // rFLEX.
    double watchdog_s = 1.0;               //!< <= 0: no watchdog
    double battery_v = 24.0;
    uint32_t link_bytes_per_s = 11520;     //!< 115200 baud, 10 bits a byte; 0 = unlimited
    FaultConfig faults;
};

struct Pose {
    double x_m;
    double y_m;
    double theta_rad;  //!< heading of the enclosure
};

struct DeviceCounters {
    // Decoding.
    uint32_t frames_ok;
    uint32_t frames_malformed;  //!< the sum of the five below
    uint32_t bad_checksum;
    uint32_t bad_length;        //!< LEN wrong for the bytes, or for the opcode
    uint32_t bad_framing;
    uint32_t unknown_command;   //!< a port/opcode the simulated rFLEX does not implement
    uint32_t bad_argument;      //!< e.g. an axis other than 0/1, a direction other than 0/1, a sonar mode other than 0/2
    uint32_t garbage_bytes;     //!< bytes outside any frame
    uint32_t rx_overflow_bytes;
    // Commands executed.
    uint32_t set_dir;
    uint32_t set_pos;
    uint32_t brake_set;
    uint32_t brake_release;
    uint32_t set_defaults;
    uint32_t odometry_req;
    uint32_t dio_req;
    uint32_t sonar_run;
    uint32_t ir_run;
    uint32_t sys_status_req;
    uint32_t joystick_req;
    uint32_t sonar_run_unexpected_id;  //!< SONAR_RUN with an id other than 4 (executed anyway)
    // Reports.
    uint32_t reports_sent;      //!< frames queued for the host (after faults)
    uint32_t mot_reports;
    uint32_t sys_reports;
    uint32_t dio_reports;
    uint32_t sonar_reports;
    uint32_t ir_reports;
    uint32_t joystick_reports;
    uint32_t tx_overflow_frames;
    uint32_t watchdog_halts;
    FaultCounters faults;
};

class RobotSim {
   public:
    //! Builds the robot in `world` at its start pose. Allocates; false (with
    //! a message) for an invalid config or a start inside an obstacle.
    bool init(const World& world, const SimConfig& config, char* error, size_t error_capacity);
    //! Bytes the host wrote to the link (decoded at the line's rate).
    void host_to_robot(const uint8_t* bytes, size_t length);
    //! Bytes the robot sent since the last call (at most max_bytes).
    size_t robot_to_host(uint8_t* dst, size_t max_bytes);
    //! Simulates up to now_us (monotonic; the first call sets the origin).
    void advance_to(uint64_t now_us);

    Pose true_pose() const;
    //! The pose and the movers' centres (mover_count() of them, into
    //! `movers`; null where there are none) at virtual time at_us (since
    //! power-on, as sim_time_us()), if nothing more comes over the link,
    //! nothing stops the robot's translation and no mover is held up by the
    //! robot: advance_to()'s physics steps with those three assumed, so
    //! where they hold, bit for bit what true_pose() and mover_position()
    //! will say then. False (nothing written) while bytes from the host
    //! wait to be decoded (a command may change the motion) or when at_us is
    //! not ahead. The simulated camera draws the frame it expects to be read
    //! next before its capture, and checks there that it was right
    //! (SimCameraSource::anticipate()).
    bool predict_motion(uint64_t at_us, Pose* pose, MoverPoint* movers) const;
    //! Bytes taken from the host since init() (host_to_robot(), those that
    //! fitted the link's ring): a prediction made before the count last
    //! changed may have missed a command.
    uint64_t host_bytes_taken() const { return m_rx_written; }
    double base_heading_rad() const { return m_base_heading; }
    uint32_t collisions() const { return m_collisions; }
    //! Contacts a mover began with the robot standing still (not collisions()).
    uint32_t struck() const { return m_struck; }
    size_t mover_count() const { return m_movers.size(); }
    //! Mover k's centre now.
    MoverPoint mover_position(size_t k) const { return m_mover_at[k]; }
    double min_clearance_m() const { return m_min_clearance; }
    bool hang_up_due() const;
    DeviceCounters counters() const;

    // Extras for tests and tools.
    uint64_t sim_time_us() const { return m_time_us; }
    bool braked() const { return m_drive.braked(); }
    const SynchroDrive& drive() const { return m_drive; }
    //! Panel zone masks now: [0..5] body 0x40.., [6..13] base 0x46...
    uint8_t bump_mask(int panel) const { return m_bump[panel]; }
    //! Ranges of all 48 sonars for the current pose (metres; < 0: no echo),
    //! without noise: the model behind the reports (and the benchmark).
    void sweep(double* ranges_m);
    //! One sonar's reading in counts as a report would carry it.
    uint16_t sonar_counts(int sonar_index);
    //! The rFLEX id of a sonar (fact sheet 4.2).
    static uint8_t sonar_id(int sonar_index);
    const Geometry& geometry() const { return m_geometry; }

   private:
    void step();
    void decode_input();
    void execute(const rflex::Frame& frame);
    void send(uint8_t port, uint8_t opcode, const uint8_t* data, uint8_t length);
    void send_mot_report(int axis);
    void send_sys_status();
    void send_dio(uint8_t address, uint16_t data);
    void fire_sonar_group();
    void send_ir_report();
    void update_bumps(bool blocked, const Clearance& contact, bool struck);
    //! Moves every mover one step; true with *contact filled in when one was
    //! held up by the robot.
    bool move_movers(Clearance* contact);
    double sonar_range_m(int sonar_index, bool with_noise);
    void malformed(uint32_t* counter) {
        ++*counter;
        ++m_counters.frames_malformed;
    }
    uint32_t timestamp_ms() const { return static_cast<uint32_t>(m_time_us / 1000u); }

    SimConfig m_config;
    Geometry m_geometry;
    SynchroDrive m_drive;
    FaultInjector m_faults;
    rflex::FrameDecoder m_decoder;
    Rng m_sonar_rng;
    SensorMount m_sonar_mounts[kSonars] = {};
    SensorMount m_ir_mounts[kIrSensors] = {};
    ConeParams m_sonar_cone = {};
    ConeParams m_ir_cone = {};
    ConeTrig m_sonar_trig = {};  // cone_trig() of each (their angles are set once, at init)
    ConeTrig m_ir_trig = {};
    double m_base_heading = 0.0;
    double m_reach_m = 4.5;

    // Time.
    bool m_started = false;
    uint64_t m_origin_us = 0;
    uint64_t m_time_us = 0;  // since power-on (the first advance_to)
    double m_rx_credit = 0.0;
    double m_tx_credit = 0.0;

    // Rings (byte sequence numbers; index = seq % size).
    uint8_t m_rx[kLinkRing_bytes] = {};
    uint64_t m_rx_written = 0, m_rx_read = 0;
    uint8_t m_tx[kLinkRing_bytes] = {};
    uint64_t m_tx_written = 0, m_tx_ready = 0, m_tx_read = 0;
    uint8_t m_id = 0;

    // Streams and state.
    uint32_t m_odometry_period_us = 0;
    uint32_t m_odometry_mask = 0;
    uint64_t m_odometry_next_us = 0;
    bool m_dio_on = false;
    bool m_sonar_on = false;
    uint32_t m_echo_delay_us = 30000, m_ping_delay_us = 0, m_set_delay_us = 0;
    int m_sonar_group = 0;
    uint64_t m_sonar_next_us = 0;
    bool m_ir_on = false;
    uint64_t m_ir_next_us = 0;
    uint64_t m_last_set_dir_us = 0;
    bool m_watchdog_armed = false;
    uint32_t m_torque[2] = {};
    uint32_t m_accel_counts[2] = {};
    long long m_home_turns = 0;

    // Contact.
    uint8_t m_bump[kBodyPanels + kBasePanels] = {};
    bool m_pressed = false;
    double m_contact_x_m = 0.0, m_contact_y_m = 0.0, m_contact_height_m = 0.0;  // while pressed
    uint32_t m_collisions = 0;
    uint32_t m_struck = 0;

    // Movers: the world's, how far each has travelled, and where it is.
    std::vector<Mover> m_movers;
    std::vector<double> m_mover_travelled_m;
    std::vector<MoverPoint> m_mover_at;
    std::vector<MoverLengths> m_mover_lengths;  // mover_lengths() of each, worked out at init
    double m_clearance = 0.0;  // body's clearance now
    double m_min_clearance = 0.0;
    NearestMemo m_nearest;  // the robot's clearance query: the world's without movers, its standing part's with them
    DeviceCounters m_counters = {};
};

}  // namespace sim
