// Texts for Status values and errno numbers.
#include "hal/status.hpp"

#include <cstring>

namespace hal {

const char* status_name(Status status) {
    switch (status) {
        case Status::ok: return "ok";
        case Status::would_block: return "would_block";
        case Status::hang_up: return "hang_up";
        case Status::error: return "error";
    }
    return "unknown";
}

const char* os_error_text(int32_t os_error) {
    const char* text = std::strerror(os_error);
    return text != nullptr ? text : "unknown error";
}

}  // namespace hal
