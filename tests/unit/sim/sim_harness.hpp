// Test helpers for the simulated B21r: hand-built host frames, a world
// builder, and a RobotSim wrapper that runs time and collects the robot's
// frames. The frames the robot sends are split with the simulator's own
// decoder (its encoder is checked separately against hand-computed bytes).
#pragma once

#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/rflex_device_codec.hpp"
#include "sim/robot_sim.hpp"
#include "sim/world.hpp"

namespace simtest {

using Bytes = std::vector<uint8_t>;

inline Bytes hex(const char* text) {
    Bytes out;
    unsigned value = 0;
    int digits = 0;
    for (const char* p = text; *p != '\0'; ++p) {
        const char c = *p;
        int v = -1;
        if (c >= '0' && c <= '9') v = c - '0';
        if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
        if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
        if (v < 0) continue;
        value = value * 16 + static_cast<unsigned>(v);
        if (++digits == 2) {
            out.push_back(static_cast<uint8_t>(value));
            value = 0;
            digits = 0;
        }
    }
    return out;
}

inline void put32(Bytes& b, uint32_t v) {
    b.push_back(static_cast<uint8_t>(v >> 24));
    b.push_back(static_cast<uint8_t>(v >> 16));
    b.push_back(static_cast<uint8_t>(v >> 8));
    b.push_back(static_cast<uint8_t>(v));
}

// A host frame built by hand (no stuffing, as the drivers send).
inline Bytes host_frame(uint8_t port, uint8_t id, uint8_t opcode, const Bytes& data) {
    // push_back, not an initializer list + insert: GCC 12 warns falsely
    // (-Warray-bounds) on that pattern.
    Bytes f;
    f.reserve(data.size() + 9);
    f.push_back(0x1B);
    f.push_back(0x02);
    f.push_back(port);
    f.push_back(id);
    f.push_back(opcode);
    f.push_back(static_cast<uint8_t>(data.size()));
    for (uint8_t b : data) f.push_back(b);
    uint8_t x = 0;
    for (size_t i = 2; i < f.size(); ++i) x = static_cast<uint8_t>(x ^ f[i]);
    f.push_back(x);
    f.push_back(0x1B);
    f.push_back(0x03);
    return f;
}

// The same frame with every 0x1B between STX and ETX stuffed as 1B 00.
inline Bytes stuffed(const Bytes& frame) {
    Bytes out(frame.begin(), frame.begin() + 2);
    for (size_t i = 2; i + 2 < frame.size(); ++i) {
        out.push_back(frame[i]);
        if (frame[i] == 0x1B) out.push_back(0x00);
    }
    out.push_back(0x1B);
    out.push_back(0x03);
    return out;
}

inline Bytes set_dir(uint8_t axis, long long signed_velocity, uint32_t accel, uint32_t torque = 30000) {
    Bytes d = {axis};
    put32(d, static_cast<uint32_t>(signed_velocity < 0 ? -signed_velocity : signed_velocity));
    put32(d, accel);
    put32(d, torque);
    d.push_back(signed_velocity >= 0 ? 1 : 0);
    return host_frame(2, 0, 7, d);
}
inline Bytes odometry_req(uint32_t period_us, uint32_t mask) {
    Bytes d;
    put32(d, period_us);
    put32(d, mask);
    return host_frame(2, 0, 34, d);
}
inline Bytes dio_req(uint32_t period_us) {
    Bytes d;
    put32(d, period_us);
    return host_frame(5, 0, 0, d);
}
inline Bytes sonar_run(bool on, uint32_t echo_us = 30000) {
    Bytes d;
    put32(d, on ? echo_us : 0);
    put32(d, 0);
    put32(d, 0);
    d.push_back(on ? 2 : 0);
    return host_frame(4, 4, 0, d);
}
inline Bytes brake_release() { return host_frame(2, 0, 12, {}); }
inline Bytes brake_set() { return host_frame(2, 0, 11, {}); }
inline Bytes sys_status_req() { return host_frame(1, 0, 1, {}); }

struct Decoded {
    sim::rflex::Frame frame;
    uint64_t time_us;  // when it was read
    uint32_t u32(size_t at) const { return sim::rflex::get_u32(frame.data + at); }
    uint16_t u16(size_t at) const { return sim::rflex::get_u16(frame.data + at); }
};

// A world with the given items after a prologue: room 0..size, start pose.
inline sim::World world_from(const std::string& items, double x = 3.0, double y = 3.0, double theta_deg = 0.0,
                             double size = 6.0) {
    char head[160];
    std::snprintf(head, sizeof head, "world v1\nbounds 0 0 %g %g\nstart %g %g %g\n", size, size, x, y, theta_deg);
    const std::string text = head + items;
    sim::World w;
    sim::WorldError e;
    const bool ok = sim::parse_world_text("test.world", text.c_str(), text.size(), nullptr, &w, &e);
    CHECK_TRUE_TEXT(ok, e.message);
    return w;
}

// A config without noise or line-rate limits, so tests see exact values.
inline sim::SimConfig quiet_config() {
    sim::SimConfig c;
    c.sonar_misreading_rate = 0.0;
    c.link_bytes_per_s = 0;
    return c;
}

struct Harness {
    sim::RobotSim robot;
    uint64_t now_us = 0;
    std::vector<Decoded> frames;
    Bytes raw;  // every byte received
    sim::rflex::FrameDecoder decoder;
    uint32_t bad_frames = 0;

    explicit Harness(const sim::World& world, const sim::SimConfig& config = quiet_config()) {
        char error[200] = "";
        CHECK_TRUE_TEXT(robot.init(world, config, error, sizeof error), error);
        robot.advance_to(now_us);  // the origin
    }
    void send(const Bytes& b) { robot.host_to_robot(b.data(), b.size()); }
    void run_us(uint64_t duration_us, uint64_t slice_us = 1000) {
        const uint64_t end = now_us + duration_us;
        while (now_us < end) {
            now_us = std::min(end, now_us + slice_us);
            robot.advance_to(now_us);
            drain();
        }
    }
    void run_s(double seconds) { run_us(static_cast<uint64_t>(std::llround(seconds * 1e6))); }
    void drain() {
        uint8_t buffer[512];
        size_t n;
        while ((n = robot.robot_to_host(buffer, sizeof buffer)) > 0) {
            for (size_t i = 0; i < n; ++i) {
                raw.push_back(buffer[i]);
                const sim::rflex::DecodeResult r = decoder.push(buffer[i]);
                if (r == sim::rflex::DecodeResult::frame) {
                    frames.push_back(Decoded{decoder.frame(), now_us});
                } else if (r != sim::rflex::DecodeResult::none) {
                    ++bad_frames;
                }
            }
        }
    }
    std::vector<Decoded> of(uint8_t port, uint8_t opcode) const {
        std::vector<Decoded> out;
        for (const Decoded& d : frames) {
            if (d.frame.port == port && d.frame.opcode == opcode) out.push_back(d);
        }
        return out;
    }
};

}  // namespace simtest
