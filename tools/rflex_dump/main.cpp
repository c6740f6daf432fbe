// rflex-dump: decodes captured rFLEX bytes into packets, one JSON object a
// line (../shared/CONTRACTS.md section 2).
//
//   rflex-dump [--hex] < capture
//
// Raw bytes on stdin, or with --hex text of hex byte pairs separated by
// whitespace or commas ("1B 02", "0x1b,0x02"; '#' starts a comment). Each
// frame gives {"port": .., "id": .., "opcode": .., "name": .., fields ..,
// "checksum_ok": ..}; fields are in SI units where the fact sheet gives the
// meaning (B21r model defaults: 103000 counts/m, 35000 counts/rad, 1476 sonar
// counts/m, battery +1.2 V). Bytes outside frames give {"garbage": N}.
//
// Exit status: 0 done (whatever the bytes were), 2 usage or input error (the
// flag, or stdin:LINE for bad hex), 1 read error.
//
// Uses the driver's decoder and parsers: the tool shows what the firmware sees.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "hal/status.hpp"
#include "rflex/b21r_model.hpp"
#include "rflex/commands.hpp"
#include "rflex/frame.hpp"
#include "rflex/protocol.hpp"
#include "rflex/reports.hpp"

namespace {

using namespace drv::rflex;

constexpr int kExitOk = 0;
constexpr int kExitSystemError = 1;
constexpr int kExitUsageError = 2;

const char* const kUsage =
    "usage: rflex-dump [--hex] < CAPTURE\n"
    "Decodes rFLEX bytes from stdin into packets, one JSON object a line.\n"
    "  --hex    stdin is hex text: byte pairs separated by spaces or commas,\n"
    "           optional 0x prefixes, '#' starts a comment\n"
    "  --help   this text\n"
    "Bytes that are not part of a frame are reported as {\"garbage\": N}.\n";

// Builds one JSON object: {"key": value, ...}.
class Json {
public:
    Json() : m_text("{") {}
    Json& num(const char* key, long long value) { return raw(key, std::to_string(value)); }
    Json& real(const char* key, double value) {
        char b[32];
        std::snprintf(b, sizeof b, "%.6g", value);
        return raw(key, b);
    }
    Json& boolean(const char* key, bool value) { return raw(key, value ? "true" : "false"); }
    Json& str(const char* key, const std::string& value) { return raw(key, "\"" + value + "\""); }
    Json& raw(const char* key, const std::string& value) {
        if (m_text.size() > 1) m_text += ", ";
        m_text += "\"";
        m_text += key;
        m_text += "\": ";
        m_text += value;
        return *this;
    }
    std::string done() const { return m_text + "}"; }

private:
    std::string m_text;
};

std::string hex_of(const uint8_t* bytes, size_t n) {
    std::string s;
    char b[4];
    for (size_t i = 0; i < n; ++i) {
        std::snprintf(b, sizeof b, i == 0 ? "%02X" : " %02X", bytes[i]);
        s += b;
    }
    return s;
}

const B21rModel kModel{};

// Fields of the frames whose layout the fact sheet gives (sections 3.1, 3.2).
// Returns false when the frame is too short for its opcode.
bool add_fields(const Frame& f, Json& j) {
    const uint8_t* d = f.data;
    const size_t n = f.length;
    if (f.port == kMotPort && f.opcode == kMotAxisSetDir) {
        if (n < 14) return false;
        const uint8_t axis = d[0];
        const double sign = d[13] != 0 ? 1.0 : -1.0;
        j.num("axis", axis).num("velocity_counts", get_u32(d + 1)).num("accel_counts", get_u32(d + 5));
        j.num("torque", get_u32(d + 9)).num("direction", d[13]);
        if (axis == kAxisTranslation) {
            j.real("velocity_mps", sign * get_u32(d + 1) / kModel.distance_counts_per_m);
            j.real("accel_mps2", get_u32(d + 5) / kModel.distance_counts_per_m);
        } else if (axis == kAxisRotation) {
            j.real("velocity_radps", sign * get_u32(d + 1) / kModel.bearing_counts_per_rad);
            j.real("accel_radps2", get_u32(d + 5) / kModel.bearing_counts_per_rad);
        }
        return true;
    }
    if (f.port == kMotPort && f.opcode == kMotAxisSetPos) {
        if (n < 17) return false;
        j.num("axis", d[0]).num("velocity_counts", get_u32(d + 1)).num("accel_counts", get_u32(d + 5));
        j.num("torque", get_u32(d + 9)).num("position_counts", get_s32(d + 13));
        return true;
    }
    if (f.port == kMotPort && f.opcode == kMotSystemReportReq) {
        if (n < 8) return false;
        j.num("period_us", get_u32(d)).num("axis_mask", get_u32(d + 4));
        return true;
    }
    if (f.port == kMotPort && f.opcode == kMotSystemReport) {
        MotReport r;
        if (!parse_mot_report(f, &r)) return false;
        j.num("axis", r.axis).num("timestamp", r.timestamp).num("position_counts", r.position_counts);
        j.num("velocity_counts", r.velocity_counts_per_s);
        if (r.axis == kAxisTranslation) {
            j.real("distance_m", r.position_counts / kModel.distance_counts_per_m);
            j.real("velocity_mps", r.velocity_counts_per_s / kModel.distance_counts_per_m);
        } else if (r.axis == kAxisRotation) {
            j.real("bearing_rad", r.position_counts / kModel.bearing_counts_per_rad);
            j.real("velocity_radps", r.velocity_counts_per_s / kModel.bearing_counts_per_rad);
        }
        return true;
    }
    if (f.port == kSysPort && f.opcode == kSysStatus) {
        if (n == 0) return true;  // the host's request
        SysStatus s;
        if (!parse_sys_status(f, &s)) return false;
        j.num("timestamp", s.timestamp).real("battery_v", battery_volts(kModel, s.battery_raw));
        j.boolean("brake_engaged", s.brake_engaged);
        return true;
    }
    if (f.port == kSonarPort && f.opcode == kSonarRun) {
        if (n < 13) return false;
        j.num("echo_delay_us", get_u32(d)).num("ping_delay_us", get_u32(d + 4)).num("set_delay_us", get_u32(d + 8));
        j.num("mode", d[12]).boolean("on", d[12] != 0);
        return true;
    }
    if (f.port == kSonarPort && f.opcode == kSonarReport) {
        static SonarReport s;
        if (!parse_sonar_report(f, &s)) return false;
        j.num("timestamp", s.timestamp);
        std::string list = "[";
        for (size_t k = 0; k < s.count; ++k) {
            Json r;
            const int index = sonar_index_from_id(kModel, s.records[k].id);
            r.num("id", s.records[k].id).num("index", index).real("range_m", sonar_range_m(kModel, s.records[k].range_raw));
            r.boolean("valid", index >= 0 && sonar_range_valid(kModel, s.records[k].range_raw));
            list += (k > 0 ? ", " : "") + r.done();
        }
        j.raw("sonars", list + "]");
        return true;
    }
    if (f.port == kDioPort && f.opcode == kDioReportsReq) {
        if (n < 4) return false;
        j.num("period_us", get_u32(d));
        return true;
    }
    if (f.port == kDioPort && f.opcode == kDioReport) {
        DioReport r;
        if (!parse_dio_report(f, &r)) return false;
        j.num("timestamp", r.timestamp).num("address", r.address).num("data", r.data);
        const int panel = bump_panel_of_address(r.address);
        if (panel >= 0) {
            j.num("bump_panel", panel).num("zones", bump_zones_of_data(r.data));
        } else if (r.address == kHeadingHomeAddress) {
            j.boolean("home", true);
        }
        return true;
    }
    if (f.port == kIrPort && f.opcode == kIrRun) {
        if (n < 21) return false;
        std::string delays = "[";
        for (size_t i = 0; i < 5; ++i) delays += (i > 0 ? ", " : "") + std::to_string(get_u32(d + 4 * i));
        j.raw("delays", delays + "]").num("run", d[20]).boolean("on", d[20] != 0);
        return true;
    }
    if (f.port == kIrPort && f.opcode == kIrReport) {
        static IrReport r;
        if (!parse_ir_report(f, &r)) return false;
        j.num("banks", r.banks);
        std::string ranges = "[";
        for (size_t b = 0; b < r.banks && b < kIrBanks; ++b) {
            for (size_t s = 0; s < kIrPerBank; ++s) {
                char v[32];
                std::snprintf(v, sizeof v, "%.6g", ir_range_m(kModel, r.readings[b][s]));
                ranges += (ranges.size() > 1 ? ", " : "") + std::string(v);
            }
        }
        j.raw("ir_ranges_m", ranges + "]");
        return true;
    }
    return n == 0;  // a frame without data has nothing more to show
}

void print_frame(const Frame& f) {
    Json j;
    j.num("port", f.port).num("id", f.id).num("opcode", f.opcode).str("name", opcode_name(f.port, f.opcode));
    j.num("length", f.length);
    if (f.checksum_ok) {
        if (!add_fields(f, j)) {
            j.str("error", "too short for its opcode");
            j.str("data", hex_of(f.data, f.length));
        }
    } else {
        // Fields of a corrupted frame would be guesses: show the bytes.
        j.str("data", hex_of(f.data, f.length));
    }
    j.boolean("checksum_ok", f.checksum_ok);
    std::printf("%s\n", j.done().c_str());
}

void print_garbage(uint32_t bytes) {
    if (bytes > 0) std::printf("{\"garbage\": %u}\n", bytes);
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// Parses hex text; false with a message naming stdin:LINE on a bad token.
bool parse_hex(const std::string& text, std::vector<uint8_t>* out) {
    size_t line = 1;
    size_t i = 0;
    while (i < text.size()) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            ++i;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\r' || c == ',') {
            ++i;
            continue;
        }
        if (c == '#') {
            while (i < text.size() && text[i] != '\n') ++i;
            continue;
        }
        size_t end = i;
        while (end < text.size() && std::strchr(" \t\r\n,#", text[end]) == nullptr) ++end;
        std::string token = text.substr(i, end - i);
        i = end;
        std::string digits = token;
        if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) digits = digits.substr(2);
        bool ok = !digits.empty() && digits.size() % 2 == 0;
        for (size_t k = 0; ok && k < digits.size(); k += 2) {
            const int hi = hex_digit(digits[k]);
            const int lo = hex_digit(digits[k + 1]);
            ok = hi >= 0 && lo >= 0;
            if (ok) out->push_back(static_cast<uint8_t>(hi * 16 + lo));
        }
        if (!ok) {
            std::fprintf(stderr, "rflex-dump: stdin:%zu: not hex byte pairs: '%s'\n", line, token.c_str());
            return false;
        }
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    bool hex = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            std::fputs(kUsage, stdout);
            return kExitOk;
        }
        if (arg == "--hex") {
            hex = true;
            continue;
        }
        std::fprintf(stderr, "rflex-dump: unknown %s '%s' (see --help)\n", arg.rfind("-", 0) == 0 ? "flag" : "argument",
                     arg.c_str());
        return kExitUsageError;
    }

    std::string input;
    char buffer[4096];
    for (;;) {
        const size_t n = std::fread(buffer, 1, sizeof buffer, stdin);
        input.append(buffer, n);
        if (n < sizeof buffer) {
            if (std::ferror(stdin)) {
                std::fprintf(stderr, "rflex-dump: cannot read stdin: %s\n", hal::os_error_text(errno));
                return kExitSystemError;
            }
            break;
        }
    }

    std::vector<uint8_t> bytes;
    if (hex) {
        if (!parse_hex(input, &bytes)) return kExitUsageError;
    } else {
        bytes.assign(input.begin(), input.end());
    }

    static FrameDecoder decoder;
    for (const uint8_t b : bytes) {
        if (decoder.feed(b) == FrameDecoder::Event::frame) {
            print_garbage(decoder.take_garbage_bytes());
            print_frame(decoder.frame());
        }
    }
    decoder.finish();
    print_garbage(decoder.take_garbage_bytes());
    return kExitOk;
}
