//! \file protocol.hpp
//! The rFLEX wire vocabulary: framing bytes, sizes, ports and opcodes.
//!
//! Every value is from ../shared/docs/rflex-protocol.md (the fact sheet);
//! each group cites its section. No state, no memory.
#pragma once

#include <cstddef>
#include <cstdint>

namespace drv {
namespace rflex {

// ---- framing (fact sheet section 2) ------------------------------------------
constexpr uint8_t kEsc = 0x1B;  //!< starts the markers ESC STX / ESC ETX and escapes
constexpr uint8_t kStx = 0x02;  //!< ESC STX: start of frame
constexpr uint8_t kEtx = 0x03;  //!< ESC ETX: end of frame
constexpr uint8_t kNul = 0x00;  //!< ESC NUL inside a frame: a data byte 0x1B (section 2.1)
constexpr uint8_t kSoh = 0x01;  //!< ESC SOH inside a frame: dropped, as the ROS reader does (section 2.1)

//! ESC STX + PORT ID OPCODE LEN + CHECKSUM + ESC ETX: a frame is LEN + 9 bytes.
constexpr size_t kFrameOverhead_bytes = 9;
//! LEN is one byte.
constexpr size_t kMaxData_bytes = 255;
//! 255 + 9.
constexpr size_t kMaxFrame_bytes = kMaxData_bytes + kFrameOverhead_bytes;
//! PORT, ID, OPCODE, LEN: the bytes before DATA that the checksum covers.
constexpr size_t kHeaderFields_bytes = 4;

// ---- ports (section 3) --------------------------------------------------------
constexpr uint8_t kSysPort = 1;
constexpr uint8_t kMotPort = 2;
constexpr uint8_t kJstkPort = 3;
constexpr uint8_t kSonarPort = 4;
constexpr uint8_t kDioPort = 5;
constexpr uint8_t kIrPort = 6;

// ---- opcodes (section 3), per port ---------------------------------------------
constexpr uint8_t kSysLcdDump = 0;
constexpr uint8_t kSysStatus = 1;

constexpr uint8_t kMotAxisGetSystem = 0;
constexpr uint8_t kMotAxisGetModel = 1;
constexpr uint8_t kMotAxisGetTarget = 2;
constexpr uint8_t kMotAxisSetLimits = 3;
constexpr uint8_t kMotAxisGetLimits = 4;
constexpr uint8_t kMotAxisSetPosLimits = 5;
constexpr uint8_t kMotAxisGetPosLimits = 6;
constexpr uint8_t kMotAxisSetDir = 7;
constexpr uint8_t kMotAxisSetPos = 8;
constexpr uint8_t kMotAxisGetMode = 9;
constexpr uint8_t kMotSetDefaults = 10;
constexpr uint8_t kMotBrakeSet = 11;
constexpr uint8_t kMotBrakeRelease = 12;
constexpr uint8_t kMotSystemReport = 33;
constexpr uint8_t kMotSystemReportReq = 34;

constexpr uint8_t kJstkGetState = 0;

constexpr uint8_t kSonarRun = 0;
constexpr uint8_t kSonarGetUpdate = 1;
constexpr uint8_t kSonarReport = 2;

constexpr uint8_t kDioReportsReq = 0;
constexpr uint8_t kDioReport = 1;
constexpr uint8_t kDioGetUpdate = 2;
constexpr uint8_t kDioUpdate = 3;
constexpr uint8_t kDioSet = 4;

constexpr uint8_t kIrRun = 0;
constexpr uint8_t kIrReport = 1;

// ---- ids (section 2, "ID byte") ------------------------------------------------
//! Hosts send 0 on everything ...
constexpr uint8_t kDefaultId = 0;
//! ... except SONAR_RUN, which all three reference drivers send with id 4.
constexpr uint8_t kSonarRunId = 4;

// ---- motion axes (section 3) ------------------------------------------------------
constexpr uint8_t kAxisTranslation = 0;
constexpr uint8_t kAxisRotation = 1;

//! The name of a port ("SYS", "MOT", ...), "UNKNOWN" for others.
const char* port_name(uint8_t port);

//! The fact sheet's name of an opcode on a port ("MOT_SYSTEM_REPORT"), or
//! "UNKNOWN". Where the host's request and the robot's reply share a number
//! (SYS_STATUS), one name serves both.
const char* opcode_name(uint8_t port, uint8_t opcode);

}  // namespace rflex
}  // namespace drv
