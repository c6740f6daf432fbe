// Test-side helpers for the rFLEX tests: hex text to bytes, and a small
// hand-written frame builder for the robot's reports. It is deliberately not
// the driver's encoder (and not tools/sim's): the report tests check it
// against hand-computed bytes first, then use it to feed the parsers.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace rflex_test {

using Bytes = std::vector<uint8_t>;

// "1B 02 0x05, 00" -> {0x1B, 0x02, 0x05, 0x00}.
inline Bytes hex(const std::string& text) {
    Bytes out;
    std::string token;
    auto flush = [&]() {
        if (token.size() > 2 && token[0] == '0' && (token[1] == 'x' || token[1] == 'X')) {
            token = token.substr(2);
        }
        if (!token.empty()) {
            out.push_back(static_cast<uint8_t>(std::stoul(token, nullptr, 16)));
        }
        token.clear();
    };
    for (char c : text) {
        if (c == ' ' || c == ',' || c == '\n' || c == '|') {
            flush();
        } else {
            token += c;
        }
    }
    flush();
    return out;
}

inline std::string to_hex(const Bytes& bytes) {
    std::string s;
    char b[4];
    for (size_t i = 0; i < bytes.size(); ++i) {
        std::snprintf(b, sizeof b, "%02X", bytes[i]);
        if (i > 0) s += ' ';
        s += b;
    }
    return s;
}

inline std::string to_hex(const std::string& bytes) { return to_hex(Bytes(bytes.begin(), bytes.end())); }

inline Bytes operator+(Bytes a, const Bytes& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// Builds a frame as the rFLEX sends it: XOR checksum over PORT..DATA, and
// every 0x1B from PORT to CHECKSUM sent as 1B 00 (fact sheet section 2.1).
struct ReportBuilder {
    uint8_t port;
    uint8_t opcode;
    uint8_t id = 0;
    Bytes data;

    ReportBuilder(uint8_t port_, uint8_t opcode_) : port(port_), opcode(opcode_) {}
    ReportBuilder& u8(uint8_t v) { data.push_back(v); return *this; }
    ReportBuilder& u16(uint16_t v) { data.push_back(uint8_t(v >> 8)); data.push_back(uint8_t(v)); return *this; }
    ReportBuilder& u32(uint32_t v) {
        for (int shift = 24; shift >= 0; shift -= 8) data.push_back(uint8_t(v >> shift));
        return *this;
    }
    ReportBuilder& s32(int32_t v) { return u32(uint32_t(v)); }

    Bytes body() const {  // PORT ID OPCODE LEN DATA CHECKSUM, not stuffed
        Bytes b{port, id, opcode, uint8_t(data.size())};
        b.insert(b.end(), data.begin(), data.end());
        uint8_t x = 0;
        for (uint8_t v : b) x ^= v;
        b.push_back(x);
        return b;
    }
    Bytes wire() const {
        Bytes w{0x1B, 0x02};
        for (uint8_t v : body()) {
            w.push_back(v);
            if (v == 0x1B) w.push_back(0x00);
        }
        w.push_back(0x1B);
        w.push_back(0x03);
        return w;
    }
};

}  // namespace rflex_test
