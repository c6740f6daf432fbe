// b21r-robot --frames DIR: see frame_writer.hpp.
#include "sim/frame_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "hal/pnm.hpp"
#include "sim/sim_camera_source.hpp"

namespace sim {
namespace {

constexpr uint64_t kMicrosecondsPerSecond = 1000000;
constexpr uint32_t kMaxFps = 1000;
constexpr uint32_t kMinKeep = 2;  // the file being read and the one landing

void set_text(char* out, size_t capacity, const char* format, const char* a, const char* b) {
    if (out != nullptr && capacity > 0) {
        std::snprintf(out, capacity, format, a, b);
    }
}

}  // namespace

void FrameWriter::name_of(uint32_t sequence, bool temporary, char* out, size_t capacity) const {
    std::snprintf(out, capacity, temporary ? "%s/frame-%06u.ppm.tmp" : "%s/frame-%06u.ppm", m_dir, sequence);
}

bool FrameWriter::init(const char* dir, const World& world, const RobotSim* robot, const FrameWriterConfig& config,
                       char* error, size_t error_capacity) {
    if (dir == nullptr || dir[0] == '\0' || std::strlen(dir) + 32u >= kPathBytes) {
        set_text(error, error_capacity, "frames: %s%s", "the directory name is empty or too long", "");
        return false;
    }
    if (robot == nullptr) {
        set_text(error, error_capacity, "frames: %s%s", "no robot", "");
        return false;
    }
    if (config.fps < 1 || config.fps > kMaxFps || config.keep < kMinKeep) {
        set_text(error, error_capacity, "frames: %s%s", "fps out of range (1..1000) or keep < 2", "");
        return false;
    }
    std::snprintf(m_dir, sizeof m_dir, "%s", dir);
    // Can we write there? A hidden name the reader ignores.
    char probe[kPathBytes + 32];
    std::snprintf(probe, sizeof probe, "%s/.b21r-frames-probe", m_dir);
    std::FILE* f = std::fopen(probe, "wb");
    if (f == nullptr) {
        set_text(error, error_capacity, "frames: cannot write in %s: %s", m_dir, std::strerror(errno));
        return false;
    }
    std::fclose(f);
    std::remove(probe);
    if (!m_renderer.init(world, config.render, error, error_capacity)) {
        return false;
    }
    m_robot = robot;
    m_fps = config.fps;
    m_keep = config.keep;
    m_started = false;
    m_origin_us = 0;
    m_last_due = 0;
    m_sequence = 0;
    m_counters = FrameWriterCounters{};
    m_error[0] = '\0';
    return true;
}

bool FrameWriter::poll(uint64_t now_us) {
    if (m_robot == nullptr) {
        return false;
    }
    if (!m_started) {
        // Frame 1 is due at once; frame n, (n - 1) periods later.
        m_started = true;
        m_origin_us = now_us;
        m_last_due = 0;
        return write_frame(1);
    }
    const uint64_t due = (now_us - m_origin_us) * m_fps / kMicrosecondsPerSecond;
    if (due <= m_last_due) {
        return false;
    }
    m_counters.skipped += static_cast<uint32_t>(due - m_last_due - 1);
    m_last_due = due;
    const uint64_t sequence = due + 1;
    if (sequence > kMaxSequence) {
        ++m_counters.stopped;
        return false;
    }
    return write_frame(static_cast<uint32_t>(sequence));
}

bool FrameWriter::write_frame(uint32_t sequence) {
    sync_movers(&m_renderer, *m_robot);
    if (!render_robot_view(&m_renderer, m_robot->true_pose(), m_rgb, sizeof m_rgb)) {
        ++m_counters.errors;
        return false;
    }
    size_t bytes = 0;
    const hal::pnm::Result encoded =
        hal::pnm::encode(hal::pnm::Format::p6_pixmap_raw, 160, 120, m_rgb, 160u * 3u, m_file, sizeof m_file, &bytes);
    if (encoded.error != hal::pnm::Error::none) {
        std::snprintf(m_error, sizeof m_error, "frames: %s", encoded.message);
        ++m_counters.errors;
        return false;
    }
    char temporary[kPathBytes + 32];
    char final_name[kPathBytes + 32];
    name_of(sequence, true, temporary, sizeof temporary);
    name_of(sequence, false, final_name, sizeof final_name);
    std::FILE* f = std::fopen(temporary, "wb");
    if (f == nullptr) {
        std::snprintf(m_error, sizeof m_error, "frames: cannot create %s: %s", temporary, std::strerror(errno));
        ++m_counters.errors;
        return false;
    }
    const size_t written = std::fwrite(m_file, 1, bytes, f);
    const bool closed = std::fclose(f) == 0;
    if (written != bytes || !closed) {
        std::snprintf(m_error, sizeof m_error, "frames: cannot write %s: %s", temporary, std::strerror(errno));
        std::remove(temporary);
        ++m_counters.errors;
        return false;
    }
    if (std::rename(temporary, final_name) != 0) {
        std::snprintf(m_error, sizeof m_error, "frames: cannot rename %s: %s", temporary, std::strerror(errno));
        std::remove(temporary);
        ++m_counters.errors;
        return false;
    }
    ++m_counters.written;
    // Keep the newest m_keep: remove every older name this writer may have
    // left between the last removal and now (frames skipped were never written).
    if (sequence > m_keep) {
        const uint32_t newest_old = sequence - m_keep;
        const uint32_t oldest_old = m_sequence > m_keep ? m_sequence - m_keep + 1 : 1;
        for (uint32_t old = oldest_old; old <= newest_old; ++old) {
            char old_name[kPathBytes + 32];
            name_of(old, false, old_name, sizeof old_name);
            if (std::remove(old_name) == 0) {
                ++m_counters.removed;
            }
        }
    }
    m_sequence = sequence;
    return true;
}

}  // namespace sim
