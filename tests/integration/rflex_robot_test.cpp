// The real rFLEX driver, through the Linux serial HAL, against b21r-robot on
// a pseudo-terminal, in real time (issue 3's acceptance): the start-up, a
// drive of 1 m and a turn of 90 degrees with odometry checked against the
// simulator's truth, a stall of the robot's reports, 1 % corrupted frames,
// and rflex-dump on the captured traffic.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "hal/clock.hpp"
#include "hal/serial.hpp"
#include "rflex/rflex_link.hpp"
#include "support/child_process.hpp"
#include "support/run_command.hpp"

namespace {

using drv::rflex::Health;

constexpr double kPi = 3.14159265358979323846;
constexpr uint64_t kTick_us = 10000;  // the firmware's base tick

struct TruthPose {
    double t_s = 0, x_m = 0, y_m = 0, theta_deg = 0;
    bool valid = false;
};

TruthPose read_truth(const std::string& path, bool first) {
    std::ifstream in(path);
    std::string line;
    TruthPose pose;
    while (std::getline(in, line)) {
        TruthPose p;
        std::istringstream fields(line);
        if (fields >> p.t_s >> p.x_m >> p.y_m >> p.theta_deg) {
            p.valid = true;
            pose = p;
            if (first) break;
        }
    }
    return pose;
}

double wrap_deg(double deg) {
    while (deg > 180.0) deg -= 360.0;
    while (deg <= -180.0) deg += 360.0;
    return deg;
}

// One b21r-robot and the driver talking to it.
struct Session {
    support::ChildProcess robot;
    std::string truth_path;
    std::string capture_prefix;
    hal::SerialPort port = hal::kNoSerialPort;
    drv::rflex::RflexLink link{drv::rflex::LinkConfig{}};
    uint64_t next_tick_us = 0;

    std::string pty;

    explicit Session(const std::vector<std::string>& extra_flags) {
        char truth[] = "/tmp/b21r-truth-XXXXXX";
        close(mkstemp(truth));
        truth_path = truth;
        capture_prefix = truth_path + ".capture";
        std::vector<std::string> argv = {support::bin_path("b21r-robot"), "tools/worlds/empty.world", "--truth",
                                         truth_path, "--capture", capture_prefix};
        argv.insert(argv.end(), extra_flags.begin(), extra_flags.end());
        CHECK_TRUE(robot.start(argv, truth_path + ".stderr"));
        CHECK_TRUE_TEXT(robot.read_line(&pty, 5000), "b21r-robot printed no pty path");
        CHECK_TRUE(hal::serial_open(pty.c_str(), hal::SerialConfig{}, &port).status == hal::Status::ok);
        next_tick_us = hal::clock_now_us();
        link.begin(port, next_tick_us);
    }
    ~Session() {
        hal::serial_close(port);
        robot.stop(SIGTERM, 3000);
        for (const char* suffix : {"", ".stderr", ".capture.to_host", ".capture.from_host"}) {
            unlink((truth_path + suffix).c_str());
        }
    }
    // One 10 ms tick of the firmware's loop, in real time.
    void tick() {
        next_tick_us += kTick_us;
        hal::clock_sleep_until_us(next_tick_us);
        link.poll(hal::clock_now_us());
    }
    // Ticks until `done` or the time runs out; returns whether `done` came.
    template <typename Done>
    bool run_until(double limit_s, Done done) {
        const auto ticks = static_cast<int>(limit_s * 1e6 / kTick_us);
        for (int i = 0; i < ticks; ++i) {
            tick();
            if (done()) return true;
        }
        return false;
    }
    void run_for(double seconds) {
        (void)run_until(seconds, [] { return false; });
    }
    bool wait_ok(double limit_s) {
        return run_until(limit_s, [this] { return link.health() == Health::ok && link.odometry().valid; });
    }
    // Drives until the odometry has gone `distance_m` from where it is.
    bool drive(double v_mps, double distance_m, double limit_s) {
        const double x0 = link.odometry().x_m;
        const double y0 = link.odometry().y_m;
        return run_until(limit_s, [&] {
            link.command_velocity(v_mps, 0.0);
            return std::hypot(link.odometry().x_m - x0, link.odometry().y_m - y0) >= distance_m;
        });
    }
    // Turns until the odometry heading has changed by `angle_rad`.
    bool turn(double omega_radps, double angle_rad, double limit_s) {
        const double theta0 = link.odometry().theta_rad;
        return run_until(limit_s, [&] {
            link.command_velocity(0.0, omega_radps);
            double turned = link.odometry().theta_rad - theta0;
            while (turned < -kPi) turned += 2 * kPi;
            while (turned > kPi) turned -= 2 * kPi;
            return std::fabs(turned) >= angle_rad;
        });
    }
    // Stops and waits until both the robot and its odometry are still.
    void stop_and_settle() {
        link.stop();
        (void)run_until(5.0, [this] {
            return std::fabs(link.odometry().v_mps) < 1e-4 && std::fabs(link.odometry().omega_radps) < 1e-4;
        });
        run_for(0.3);  // a few more reports and truth lines at rest
    }
};

}  // namespace

TEST_GROUP(RflexAgainstSimulatedRobot){};

TEST(RflexAgainstSimulatedRobot, DrivesOneMetreAndTurnsNinetyDegreesWithOdometryMatchingTheTruth) {
    Session session({});
    CHECK_TRUE_TEXT(session.wait_ok(3.0), "the link did not come up");
    const TruthPose start = read_truth(session.truth_path, true);
    CHECK_TRUE(start.valid);
    CHECK_TRUE(session.drive(0.4, 1.0, 8.0));
    session.stop_and_settle();
    CHECK_TRUE(session.turn(0.6, kPi / 2, 8.0));
    session.stop_and_settle();
    const TruthPose end = read_truth(session.truth_path, false);
    const drv::rflex::Odometry& odometry = session.link.odometry();

    // The truth's displacement, seen in the odometry frame (which starts at
    // the robot's start pose, x along its heading).
    const double c = std::cos(start.theta_deg * kPi / 180.0);
    const double s = std::sin(start.theta_deg * kPi / 180.0);
    const double dx = end.x_m - start.x_m;
    const double dy = end.y_m - start.y_m;
    const double truth_x = c * dx + s * dy;
    const double truth_y = -s * dx + c * dy;
    const double truth_dtheta_deg = wrap_deg(end.theta_deg - start.theta_deg);
    CHECK_TRUE(std::hypot(truth_x, truth_y) > 0.99);        // it really drove a metre
    CHECK_TRUE(std::fabs(truth_dtheta_deg) > 89.0);          // and really turned
    DOUBLES_EQUAL(truth_x, odometry.x_m, 0.01);              // 1 cm
    DOUBLES_EQUAL(truth_y, odometry.y_m, 0.01);
    DOUBLES_EQUAL(truth_dtheta_deg, wrap_deg(odometry.theta_rad * 180.0 / kPi), 1.0);  // 1 degree
    LONGS_EQUAL(0, session.link.counters().checksum_errors);
}

TEST(RflexAgainstSimulatedRobot, CommandsZeroWithin300msOfAStallAndRecoversWhenReportsResume) {
    Session session({"--stall-after", "2.5", "--stall-for", "1.5"});
    CHECK_TRUE(session.wait_ok(2.0));
    // Drive into the stall.
    bool stale = session.run_until(4.0, [&] {
        session.link.command_velocity(0.2, 0.0);
        return session.link.health() == Health::stale;
    });
    CHECK_TRUE_TEXT(stale, "the link never went stale");
    const uint64_t now_us = hal::clock_now_us();
    const uint64_t last_report_us = session.link.odometry().stamp_us;
    const uint64_t silence_us = now_us - last_report_us;
    // 300 ms, plus 5 ms for this process being woken late on a busy machine;
    // a detection one tick late (310 ms) fails.
    CHECK_TRUE_TEXT(silence_us <= 305000, ("stale after " + std::to_string(silence_us) + " us of silence").c_str());
    DOUBLES_EQUAL(0.0, session.link.commanded_v_mps(), 0.0);
    // It stays zero while stale, whatever is asked.
    for (int i = 0; i < 20 && session.link.health() == Health::stale; ++i) {
        session.link.command_velocity(0.2, 0.0);
        session.tick();
        DOUBLES_EQUAL(0.0, session.link.commanded_v_mps(), 0.0);
    }
    // Reports resume after 1.5 s; the link re-initialises and is ok again.
    CHECK_TRUE_TEXT(session.wait_ok(4.0), "the link did not recover");
    CHECK_TRUE(session.link.counters().reinits >= 2);
    const double x_before = session.link.odometry().x_m;
    CHECK_TRUE_TEXT(session.drive(0.2, 0.1, 3.0), "no motion after recovery");
    CHECK_TRUE(session.link.odometry().x_m > x_before);
}

TEST(RflexAgainstSimulatedRobot, KeepsDrivingThroughOnePercentCorruptedFrames) {
    Session session({"--corrupt", "0.01", "--seed", "7"});
    CHECK_TRUE(session.wait_ok(3.0));
    CHECK_TRUE_TEXT(session.drive(0.4, 1.0, 10.0), "the robot did not cover 1 m");
    session.stop_and_settle();
    const drv::rflex::LinkCounters counters = session.link.counters();
    CHECK_TRUE(counters.frames_rx > 100);
    CHECK_TRUE_TEXT(counters.checksum_errors > 0, "no corrupted frame reached the driver: the fault was not on");
}

TEST(RflexAgainstSimulatedRobot, RflexDumpDecodesACapturedSessionWithoutChecksumFailures) {
    Session session({});
    CHECK_TRUE(session.wait_ok(3.0));
    CHECK_TRUE(session.drive(0.3, 0.2, 4.0));
    session.stop_and_settle();
    LONGS_EQUAL(0, session.robot.stop(SIGTERM, 3000));  // closes the capture files
    for (const char* direction : {".to_host", ".from_host"}) {
        std::ifstream in(session.capture_prefix + direction, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        CHECK_TRUE(bytes.size() > 100);
        const support::CommandResult r = support::run_command({support::bin_path("rflex-dump")}, 10000, bytes);
        CHECK_TRUE_TEXT(r.exited && r.exit_code == 0, r.err.c_str());
        CHECK_TRUE(support::contains(r.out, "\"checksum_ok\": true"));
        CHECK_FALSE_TEXT(support::contains(r.out, "\"checksum_ok\": false"), direction);
        // The robot was stopped mid-stream, so the last frame may be cut
        // short; anything else that is not a frame is a failure.
        const std::string all_but_last_line = r.out.substr(0, r.out.rfind('\n', r.out.size() - 2) + 1);
        CHECK_FALSE_TEXT(support::contains(all_but_last_line, "\"garbage\""), direction);
    }
}

TEST(RflexAgainstSimulatedRobot, GoesDownWhenTheRobotHangsUpAndComesBackThroughTheLinkPath) {
    char link_path[] = "/tmp/b21r-link-XXXXXX";
    close(mkstemp(link_path));  // b21r-robot replaces it with its symbolic link
    Session session({"--link", link_path, "--hang-up-after", "1.5", "--reconnect-after", "0.5"});
    CHECK_TRUE(session.wait_ok(3.0));
    CHECK_TRUE_TEXT(session.run_until(3.0, [&] { return session.link.health() == Health::down; }),
                    "the hang-up was not seen");
    // The new pty appears behind the same path; the firmware reopens it as
    // its link task does (once a second) and starts the link again.
    std::string new_pty;
    CHECK_TRUE_TEXT(session.robot.read_line(&new_pty, 3000), "b21r-robot did not reconnect");
    CHECK_TRUE(new_pty != session.pty);
    hal::serial_close(session.port);
    CHECK_TRUE(hal::serial_open(link_path, hal::SerialConfig{}, &session.port).status == hal::Status::ok);
    session.link.begin(session.port, hal::clock_now_us());
    CHECK_TRUE_TEXT(session.wait_ok(3.0), "the link did not come back");
    session.robot.stop(SIGTERM, 3000);
    unlink(link_path);
}
