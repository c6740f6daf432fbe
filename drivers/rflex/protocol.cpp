// Names of the rFLEX ports and opcodes (fact sheet section 3).
#include "rflex/protocol.hpp"

namespace drv {
namespace rflex {

const char* port_name(uint8_t port) {
    switch (port) {
        case kSysPort: return "SYS";
        case kMotPort: return "MOT";
        case kJstkPort: return "JSTK";
        case kSonarPort: return "SONAR";
        case kDioPort: return "DIO";
        case kIrPort: return "IR";
        default: return "UNKNOWN";
    }
}

namespace {

const char* sys_opcode_name(uint8_t opcode) {
    switch (opcode) {
        case kSysLcdDump: return "SYS_LCD_DUMP";
        case kSysStatus: return "SYS_STATUS";
        default: return "UNKNOWN";
    }
}

const char* mot_opcode_name(uint8_t opcode) {
    switch (opcode) {
        case kMotAxisGetSystem: return "MOT_AXIS_GET_SYSTEM";
        case kMotAxisGetModel: return "MOT_AXIS_GET_MODEL";
        case kMotAxisGetTarget: return "MOT_AXIS_GET_TARGET";
        case kMotAxisSetLimits: return "MOT_AXIS_SET_LIMITS";
        case kMotAxisGetLimits: return "MOT_AXIS_GET_LIMITS";
        case kMotAxisSetPosLimits: return "MOT_AXIS_SET_POS_LIMITS";
        case kMotAxisGetPosLimits: return "MOT_AXIS_GET_POS_LIMITS";
        case kMotAxisSetDir: return "MOT_AXIS_SET_DIR";
        case kMotAxisSetPos: return "MOT_AXIS_SET_POS";
        case kMotAxisGetMode: return "MOT_AXIS_GET_MODE";
        case kMotSetDefaults: return "MOT_SET_DEFAULTS";
        case kMotBrakeSet: return "MOT_BRAKE_SET";
        case kMotBrakeRelease: return "MOT_BRAKE_RELEASE";
        case kMotSystemReport: return "MOT_SYSTEM_REPORT";
        case kMotSystemReportReq: return "MOT_SYSTEM_REPORT_REQ";
        default: return "UNKNOWN";
    }
}

const char* sonar_opcode_name(uint8_t opcode) {
    switch (opcode) {
        case kSonarRun: return "SONAR_RUN";
        case kSonarGetUpdate: return "SONAR_GET_UPDATE";
        case kSonarReport: return "SONAR_REPORT";
        default: return "UNKNOWN";
    }
}

const char* dio_opcode_name(uint8_t opcode) {
    switch (opcode) {
        case kDioReportsReq: return "DIO_REPORTS_REQ";
        case kDioReport: return "DIO_REPORT";
        case kDioGetUpdate: return "DIO_GET_UPDATE";
        case kDioUpdate: return "DIO_UPDATE";
        case kDioSet: return "DIO_SET";
        default: return "UNKNOWN";
    }
}

}  // namespace

const char* opcode_name(uint8_t port, uint8_t opcode) {
    switch (port) {
        case kSysPort: return sys_opcode_name(opcode);
        case kMotPort: return mot_opcode_name(opcode);
        case kJstkPort: return opcode == kJstkGetState ? "JSTK_GET_STATE" : "UNKNOWN";
        case kSonarPort: return sonar_opcode_name(opcode);
        case kDioPort: return dio_opcode_name(opcode);
        case kIrPort: return opcode == kIrRun ? "IR_RUN" : (opcode == kIrReport ? "IR_REPORT" : "UNKNOWN");
        default: return "UNKNOWN";
    }
}

}  // namespace rflex
}  // namespace drv
