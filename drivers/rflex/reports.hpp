//! \file reports.hpp
//! rFLEX-to-host reports (fact sheet section 3.2): field extraction from a
//! decoded Frame. Each parser checks the port, the opcode and the minimum
//! length and returns false (filling nothing) when the frame is not what it
//! parses; a bad checksum is the caller's business (the link drops such
//! frames, rflex-dump shows them). No state, no memory beyond the outputs.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rflex/b21r_model.hpp"
#include "rflex/frame.hpp"

namespace drv {
namespace rflex {

//! MOT_SYSTEM_REPORT (port 2, opcode 33, LEN 25): one per axis per period.
struct MotReport {
    uint32_t rv;                    //!< meaning unknown
    uint32_t timestamp;             //!< unit unknown
    uint8_t axis;                   //!< 0 translation, 1 rotation
    int32_t position_counts;        //!< cumulative: axis 0 distance, axis 1 bearing
    int32_t velocity_counts_per_s;  //!< signed (assumed per second)
    int32_t acceleration;           //!< read, not used
    int32_t torque;                 //!< read, not used
};
constexpr size_t kMotReportLength_bytes = 25;
bool parse_mot_report(const Frame& frame, MotReport* out);

//! SYS_STATUS (port 1, opcode 1, LEN >= 9).
struct SysStatus {
    uint32_t timestamp;
    uint32_t battery_raw;  //!< volts = raw / 100 + the model's offset (battery_volts)
    bool brake_engaged;    //!< the status byte is nonzero
};
constexpr size_t kSysStatusMinLength_bytes = 9;
bool parse_sys_status(const Frame& frame, SysStatus* out);

//! SONAR_REPORT (port 4, opcode 2): retval, timestamp, then 3-byte records
//! (id u8, range u16). Only whole records are read (PL reads a record whose
//! first byte is inside LEN and runs past it otherwise).
struct SonarRecord {
    uint8_t id;          //!< 16 x bank + slot
    uint16_t range_raw;  //!< counts; metres = raw / sonar_counts_per_m
};
constexpr size_t kSonarHeader_bytes = 8;
constexpr size_t kSonarRecord_bytes = 3;
constexpr size_t kMaxSonarRecords = (kMaxData_bytes - kSonarHeader_bytes) / kSonarRecord_bytes;  // 82
struct SonarReport {
    uint32_t retval;
    uint32_t timestamp;
    uint8_t count;
    SonarRecord records[kMaxSonarRecords];
};
bool parse_sonar_report(const Frame& frame, SonarReport* out);

//! DIO_REPORT (port 5, opcode 1): timestamp u32, address u8, data u16. The
//! drivers check LEN >= 6 but read 7 bytes; 7 are required here.
struct DioReport {
    uint32_t timestamp;
    uint8_t address;  //!< 0x31 home index, 0x40..0x4D bump panels
    uint16_t data;    //!< bump panels: low 4 bits are the pressed zones
};
constexpr size_t kDioReportLength_bytes = 7;
bool parse_dio_report(const Frame& frame, DioReport* out);

//! The bump panel (0..13) of a DIO address, or -1 when it is not one.
int bump_panel_of_address(uint8_t address);
//! The pressed zones (bit z = zone z) of a bump panel's DIO data.
inline uint8_t bump_zones_of_data(uint16_t data) { return static_cast<uint8_t>(data & 0x0Fu); }

//! IR_REPORT (port 6, opcode 1): bank count u8, then per bank 4 bytes
//! (probably a timestamp), 8 readings, 1 reserved byte.
constexpr size_t kIrBlock_bytes = 13;
constexpr size_t kIrReadingsPerBlock = 8;
constexpr size_t kMaxIrBlocks = (kMaxData_bytes - 1) / kIrBlock_bytes;  // 19
struct IrReport {
    uint8_t banks;  //!< banks present (the count byte, limited to what LEN holds)
    uint8_t readings[kMaxIrBlocks][kIrReadingsPerBlock];
};
bool parse_ir_report(const Frame& frame, IrReport* out);

}  // namespace rflex
}  // namespace drv
