#include "engine/raytrace/embree_device.h"

#include "engine/core/error.h"
#include "engine/core/text.h"

namespace wc {

const char* embree_error_name(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE: return "no error";
        case RTC_ERROR_UNKNOWN: return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
        case RTC_ERROR_CANCELLED: return "cancelled";
    }
    return "error";
}

EmbreeDevice::EmbreeDevice() {
    device_ = rtcNewDevice(nullptr);
    if (!device_) {
        const RTCError code = rtcGetDeviceError(nullptr);
        fail(std::string("embree: cannot create a device: ") + embree_error_name(code));
    }
    rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
}

EmbreeDevice::~EmbreeDevice() {
    if (device_) rtcReleaseDevice(device_);
}

void EmbreeDevice::on_error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<EmbreeDevice*>(user);
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (self->pending_.empty())
        self->pending_ = std::string(embree_error_name(code)) + (message && *message ? ": " + one_line(message) : "");
}

void EmbreeDevice::check(const std::string& what) {
    std::string message;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        message.swap(pending_);
    }
    if (!message.empty()) fail("embree: " + message + " (" + what + ")");
}

}  // namespace wc
