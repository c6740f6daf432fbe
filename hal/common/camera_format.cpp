// Texts for the camera's pixel formats (hal/camera.hpp), shared by every
// camera implementation (V4L2, ppm:DIR, the simulated camera, the fakes).
#include "hal/camera.hpp"

namespace hal {

const char* pixel_format_name(PixelFormat format) {
    switch (format) {
        case PixelFormat::rgb24: return "rgb24";
        case PixelFormat::bgr24: return "bgr24";
        case PixelFormat::yuyv: return "yuyv";
    }
    return "unknown";
}

}  // namespace hal
