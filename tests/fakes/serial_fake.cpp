// The fake serial device: one port, with a back door for bytes and faults.
#include <cerrno>
#include <cstring>
#include <string>

#include "fakes/fake_hal.hpp"
#include "hal/serial.hpp"

namespace {

struct FakeSerial {
    bool open = false;
    std::string path;
    int32_t next_open_error = 0;
    std::string rx;  // bytes not yet read start at rx_offset
    size_t rx_offset = 0;
    bool read_status_pending = false;
    hal::Status read_status = hal::Status::ok;
    int32_t read_error = 0;
    bool hung_up = false;
    size_t write_capacity = SIZE_MAX;
    std::string written;
};

// Its strings own heap memory while a test runs; reset() in each test
// group's teardown gives it back, so CppUTest's leak check stays meaningful.
FakeSerial g_serial;

FakeSerial& state() { return g_serial; }

}  // namespace

namespace fake {
namespace serial {
void reset() {
    FakeSerial& s = state();
    s.open = false;
    s.path.clear();
    s.path.shrink_to_fit();
    s.next_open_error = 0;
    s.rx.clear();
    s.rx.shrink_to_fit();
    s.rx_offset = 0;
    s.read_status_pending = false;
    s.hung_up = false;
    s.write_capacity = SIZE_MAX;
    s.written.clear();
    s.written.shrink_to_fit();
}
void fail_next_open(int32_t os_error) { state().next_open_error = os_error; }
const std::string& opened_path() { return state().path; }
bool is_open() { return state().open; }
void inject_rx(const void* bytes, size_t length) {
    state().rx.append(static_cast<const char*>(bytes), length);
}
void inject_read_status(hal::Status status, int32_t os_error) {
    state().read_status_pending = true;
    state().read_status = status;
    state().read_error = os_error;
}
void hang_up() { state().hung_up = true; }
void set_write_capacity(size_t bytes_per_call) { state().write_capacity = bytes_per_call; }
const std::string& written() { return state().written; }
void clear_written() { state().written.clear(); }
}  // namespace serial
}  // namespace fake

namespace hal {

OpenResult serial_open(const char* path, const SerialConfig&, SerialPort* port_out) {
    FakeSerial& s = state();
    *port_out = kNoSerialPort;
    if (s.next_open_error != 0) {
        const int32_t error = s.next_open_error;
        s.next_open_error = 0;
        return {Status::error, error};
    }
    if (s.open) {
        return {Status::error, EBUSY};
    }
    s.open = true;
    s.path = path;
    s.hung_up = false;
    port_out->index = 0;
    return {Status::ok, 0};
}

IoResult serial_read(SerialPort port, uint8_t* dst, size_t max_bytes) {
    FakeSerial& s = state();
    if (!s.open || port.index != 0) {
        return {Status::error, 0, EBADF};
    }
    if (s.hung_up) {
        return {Status::hang_up, 0, EIO};
    }
    if (s.read_status_pending) {
        s.read_status_pending = false;
        return {s.read_status, 0, s.read_error};
    }
    const size_t waiting = s.rx.size() - s.rx_offset;
    if (waiting == 0) {
        return {Status::would_block, 0, 0};
    }
    const size_t n = waiting < max_bytes ? waiting : max_bytes;
    std::memcpy(dst, s.rx.data() + s.rx_offset, n);
    s.rx_offset += n;
    return {Status::ok, n, 0};
}

IoResult serial_write(SerialPort port, const uint8_t* src, size_t bytes) {
    FakeSerial& s = state();
    if (!s.open || port.index != 0) {
        return {Status::error, 0, EBADF};
    }
    if (s.hung_up) {
        return {Status::hang_up, 0, EIO};
    }
    const size_t n = bytes < s.write_capacity ? bytes : s.write_capacity;
    if (n == 0 && bytes > 0) {
        return {Status::would_block, 0, 0};
    }
    s.written.append(reinterpret_cast<const char*>(src), n);
    return {Status::ok, n, 0};
}

Status serial_settings(SerialPort port, SerialSettings* settings_out) {
    if (!state().open || port.index != 0) {
        return Status::error;
    }
    *settings_out = SerialSettings{115200, 115200, 8, Parity::none, 1, false, false, true};
    return Status::ok;
}

void serial_close(SerialPort port) {
    if (port.index == 0) {
        state().open = false;
    }
}

}  // namespace hal
