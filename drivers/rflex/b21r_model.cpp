// The B21r model: see b21r_model.hpp and fact sheet section 4.
#include "rflex/b21r_model.hpp"

#include <cmath>

#include "hal/assert.hpp"

namespace drv {
namespace rflex {

size_t sonar_count(const B21rModel& model) {
    size_t n = 0;
    for (size_t b = 0; b < kSonarBanks; ++b) {
        n += model.sonars_per_bank[b];
    }
    return n < kMaxSonars ? n : kMaxSonars;
}

size_t body_sonar_count(const B21rModel& model) {
    size_t n = 0;
    for (size_t b = 0; b < kSonarBanks && b < model.first_base_bank; ++b) {
        n += model.sonars_per_bank[b];
    }
    return n < kMaxSonars ? n : kMaxSonars;
}

int sonar_index_from_id(const B21rModel& model, uint8_t id) {
    const size_t bank = id / kSonarSlotsPerBank;
    const size_t slot = id % kSonarSlotsPerBank;
    if (bank >= kSonarBanks || slot >= model.sonars_per_bank[bank]) {
        return -1;
    }
    size_t index = slot;
    for (size_t b = 0; b < bank; ++b) {
        index += model.sonars_per_bank[b];
    }
    return index < kMaxSonars ? static_cast<int>(index) : -1;
}

uint8_t sonar_id_from_index(const B21rModel& model, size_t index) {
    size_t first = 0;
    for (size_t b = 0; b < kSonarBanks; ++b) {
        const size_t count = model.sonars_per_bank[b];
        if (index < first + count) {
            return static_cast<uint8_t>(b * kSonarSlotsPerBank + (index - first));
        }
        first += count;
    }
    return 0xFF;
}

bool sonar_is_on_base(const B21rModel& model, size_t index) { return index >= body_sonar_count(model); }

double normalize_angle_rad(double angle_rad) {
    // fmod(x, y) is x itself (exactly, its sign of zero too) when |x| < |y|:
    // called only for angles a turn or more away.
    double a = std::fabs(angle_rad) < 2.0 * kPi ? angle_rad : std::fmod(angle_rad, 2.0 * kPi);
    if (a <= -kPi) {
        a += 2.0 * kPi;
    } else if (a > kPi) {
        a -= 2.0 * kPi;
    }
    return a;
}

double enclosure_twist_rad(const B21rModel& model, int32_t bearing_counts) {
    // Unsigned subtraction wraps modulo 2^32; read back as signed it is the
    // short way round, whatever the counters did.
    const int32_t delta = static_cast<int32_t>(static_cast<uint32_t>(bearing_counts) -
                                               static_cast<uint32_t>(model.home_bearing_counts));
    return normalize_angle_rad(static_cast<double>(delta) / model.bearing_counts_per_rad);
}

SensorPose sonar_pose_in_heading_frame(const B21rModel& model, size_t index, int32_t bearing_counts) {
    FW_ASSERT(index < sonar_count(model));
    const size_t body = body_sonar_count(model);
    double yaw_rad = 0.0;
    double radius_m = 0.0;
    if (index < body) {
        yaw_rad = model.body_ring_start_rad + static_cast<double>(index) * model.ring_step_rad;
        radius_m = model.body_ring_radius_m;
    } else {
        yaw_rad = model.base_ring_start_rad + static_cast<double>(index - body) * model.ring_step_rad -
                  enclosure_twist_rad(model, bearing_counts);
        radius_m = model.base_ring_radius_m;
    }
    yaw_rad = normalize_angle_rad(yaw_rad);
    return SensorPose{radius_m * std::cos(yaw_rad), radius_m * std::sin(yaw_rad), yaw_rad};
}

void SonarPoseCache::reset() {
    for (size_t i = 0; i < kMaxSonars; ++i) {
        m_known[i] = false;
    }
}

SensorPose SonarPoseCache::pose(const B21rModel& model, size_t index, int32_t bearing_counts) {
    FW_ASSERT(index < kMaxSonars);
    if (!m_known[index] || (!m_on_body[index] && m_bearing_counts[index] != bearing_counts)) {
        m_pose[index] = sonar_pose_in_heading_frame(model, index, bearing_counts);
        m_bearing_counts[index] = bearing_counts;
        m_on_body[index] = index < body_sonar_count(model);
        m_known[index] = true;
    }
    return m_pose[index];
}

double bump_panel_angle_in_heading_frame(const B21rModel& model, size_t panel, int32_t bearing_counts) {
    FW_ASSERT(panel < kBumpPanels);
    if (panel < kBodyBumpPanels) {
        return normalize_angle_rad(model.body_panel_start_rad + static_cast<double>(panel) * model.body_panel_step_rad);
    }
    return normalize_angle_rad(model.base_panel_start_rad +
                               static_cast<double>(panel - kBodyBumpPanels) * model.base_panel_step_rad -
                               enclosure_twist_rad(model, bearing_counts));
}

double sonar_range_m(const B21rModel& model, uint16_t raw) { return static_cast<double>(raw) / model.sonar_counts_per_m; }

bool sonar_range_valid(const B21rModel& model, uint16_t raw) {
    if (raw >= model.sonar_no_echo_raw) {
        return false;
    }
    const double r = sonar_range_m(model, raw);
    return r >= model.sonar_min_range_m && r <= model.sonar_max_range_m;
}

double battery_volts(const B21rModel& model, uint32_t raw) {
    return static_cast<double>(raw) / 100.0 + model.battery_offset_v;
}

double ir_range_m(const B21rModel& model, uint8_t raw) {
    if (raw == 0) {
        return 0.0;
    }
    const double r = model.ir_a * std::pow(static_cast<double>(raw), model.ir_b);
    if (r < model.ir_min_range_m) {
        return 0.0;
    }
    return r > model.ir_max_range_m ? model.ir_max_range_m : r;
}

}  // namespace rflex
}  // namespace drv
