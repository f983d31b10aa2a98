// An Embree 3 device whose errors become the project's one-line errors. Embree reports errors
// through a callback that may run on any of its threads and must not throw through Embree's
// C interface, so the callback records the first message and check() throws it as
// wc::Error("embree: <code>: <message> (<what>)") after the call that caused it.
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <string>

namespace wc {

class EmbreeDevice {
public:
    EmbreeDevice();  // throws wc::Error("embree: ...") when no device can be made
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;

    RTCDevice get() const { return device_; }
    // Throws the first error Embree reported since the last check (then clears it); `what`
    // names the operation, e.g. "building the scene".
    void check(const std::string& what);

private:
    static void on_error(void* user, RTCError code, const char* message);
    RTCDevice device_ = nullptr;
    std::mutex mutex_;
    std::string pending_;
};

const char* embree_error_name(RTCError code);

}  // namespace wc
