// The simulated serial port: one port, wired in-process to a SimDevice.
//
// Bytes move instantly in virtual time. The rFLEX link's 115200 baud carries
// 11.5 bytes per millisecond; the firmware sends a few hundred bytes per
// 100 ms control cycle, well under 1 % of that, so ignoring the line's
// transmission time changes no behaviour worth simulating.
#include <cerrno>

#include "hal/serial.hpp"
#include "sim_device.hpp"

namespace hal {
namespace {

struct SimSerial {
    sim::SimDevice* device;
    bool open;
    bool hung_up;
};

SimSerial g_serial{nullptr, false, false};

constexpr SerialPort kSimPort{0};

bool is_sim_port(SerialPort port) { return port.index == kSimPort.index; }

}  // namespace

namespace sim {
void attach_device(SimDevice* device) {
    g_serial.device = device;
    g_serial.hung_up = false;
}
void hang_up() { g_serial.hung_up = true; }
}  // namespace sim

OpenResult serial_open(const char*, const SerialConfig&, SerialPort* port_out) {
    *port_out = kNoSerialPort;
    if (g_serial.device == nullptr || g_serial.hung_up) {
        return {Status::error, ENODEV};
    }
    if (g_serial.open) {
        return {Status::error, EBUSY};
    }
    g_serial.open = true;
    *port_out = kSimPort;
    return {Status::ok, 0};
}

IoResult serial_read(SerialPort port, uint8_t* dst, size_t max_bytes) {
    if (!g_serial.open || !is_sim_port(port)) {
        return {Status::error, 0, EBADF};
    }
    if (g_serial.hung_up) {
        return {Status::hang_up, 0, EIO};
    }
    const size_t n = g_serial.device->device_to_host(dst, max_bytes);
    return n > 0 ? IoResult{Status::ok, n, 0} : IoResult{Status::would_block, 0, 0};
}

IoResult serial_write(SerialPort port, const uint8_t* src, size_t bytes) {
    if (!g_serial.open || !is_sim_port(port)) {
        return {Status::error, 0, EBADF};
    }
    if (g_serial.hung_up) {
        return {Status::hang_up, 0, EIO};
    }
    g_serial.device->host_to_device(src, bytes);
    return {Status::ok, bytes, 0};
}

Status serial_settings(SerialPort port, SerialSettings* settings_out) {
    if (!g_serial.open || !is_sim_port(port)) {
        return Status::error;
    }
    // What the simulated line is: the rFLEX's 115200 8N1 raw.
    *settings_out = SerialSettings{115200, 115200, 8, Parity::none, 1, false, false, true};
    return Status::ok;
}

void serial_close(SerialPort port) {
    if (is_sim_port(port)) {
        g_serial.open = false;
    }
}

}  // namespace hal
