// rFLEX reports: see reports.hpp and fact sheet section 3.2. Offsets below
// are within DATA (the sheet's frame offsets minus 6).
#include "rflex/reports.hpp"

namespace drv {
namespace rflex {

namespace {
bool is(const Frame& frame, uint8_t port, uint8_t opcode, size_t min_length) {
    return frame.port == port && frame.opcode == opcode && frame.length >= min_length;
}
}  // namespace

bool parse_mot_report(const Frame& frame, MotReport* out) {
    if (!is(frame, kMotPort, kMotSystemReport, kMotReportLength_bytes)) {
        return false;
    }
    const uint8_t* d = frame.data;
    out->rv = get_u32(d + 0);
    out->timestamp = get_u32(d + 4);
    out->axis = d[8];
    out->position_counts = get_s32(d + 9);
    out->velocity_counts_per_s = get_s32(d + 13);
    out->acceleration = get_s32(d + 17);
    out->torque = get_s32(d + 21);
    return true;
}

bool parse_sys_status(const Frame& frame, SysStatus* out) {
    if (!is(frame, kSysPort, kSysStatus, kSysStatusMinLength_bytes)) {
        return false;
    }
    out->timestamp = get_u32(frame.data + 0);
    out->battery_raw = get_u32(frame.data + 4);
    out->brake_engaged = frame.data[8] != 0;
    return true;
}

bool parse_sonar_report(const Frame& frame, SonarReport* out) {
    if (!is(frame, kSonarPort, kSonarReport, kSonarHeader_bytes)) {
        return false;
    }
    out->retval = get_u32(frame.data + 0);
    out->timestamp = get_u32(frame.data + 4);
    const size_t records = (frame.length - kSonarHeader_bytes) / kSonarRecord_bytes;  // <= 82
    for (size_t k = 0; k < records; ++k) {
        const uint8_t* r = frame.data + kSonarHeader_bytes + kSonarRecord_bytes * k;
        out->records[k] = SonarRecord{r[0], get_u16(r + 1)};
    }
    out->count = static_cast<uint8_t>(records);
    return true;
}

bool parse_dio_report(const Frame& frame, DioReport* out) {
    if (!is(frame, kDioPort, kDioReport, kDioReportLength_bytes)) {
        return false;
    }
    out->timestamp = get_u32(frame.data + 0);
    out->address = frame.data[4];
    out->data = get_u16(frame.data + 5);
    return true;
}

int bump_panel_of_address(uint8_t address) {
    if (address < kFirstBumpAddress || address >= kFirstBumpAddress + kBumpPanels) {
        return -1;
    }
    return address - kFirstBumpAddress;
}

bool parse_ir_report(const Frame& frame, IrReport* out) {
    if (!is(frame, kIrPort, kIrReport, 1)) {
        return false;
    }
    size_t banks = frame.data[0];
    const size_t fit = (frame.length - 1u) / kIrBlock_bytes;
    if (banks > fit) {
        banks = fit;  // a count larger than the frame holds: read what is there
    }
    for (size_t i = 0; i < banks; ++i) {
        // Reading j of bank i is at frame offset 11 + 13 i + j: data offset 5 + 13 i + j.
        const uint8_t* block = frame.data + 1 + kIrBlock_bytes * i;
        for (size_t j = 0; j < kIrReadingsPerBlock; ++j) {
            out->readings[i][j] = block[4 + j];
        }
    }
    out->banks = static_cast<uint8_t>(banks);
    return true;
}

}  // namespace rflex
}  // namespace drv
