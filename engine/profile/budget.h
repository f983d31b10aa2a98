// The device budget model (Arm's method): a device has cores x clock cycles a second;
// a frame of width x height at fps leaves budget = cores x clock / (width x height x fps) cycles
// per pixel. The measured side renders the way the device would (its thread count, up to the
// host's cores; SIMD no wider than the device's; its resolution) and converts host time into
// device cycles: frame wall ms x threads x host GHz x 1e6 x core_factor. It is a model, not a
// measurement on the device: core_factor is an estimate of how many device cycles one host
// cycle's work takes.
#pragma once

#include "engine/profile/device.h"
#include "engine/profile/profile.h"

#include <string>
#include <vector>

namespace wc {

// Cycles the device has per frame on all its cores: cores x clock / fps.
double budget_cycles_per_frame(const DeviceProfile& device);
// The same per pixel of a width x height frame: cores x clock / (width x height x fps).
double budget_cycles_per_pixel(const DeviceProfile& device, int width, int height);

struct StageBudget {
    std::string name;
    double device_cycles_per_pixel = 0.0;
    double budget_share = 0.0;  // of the device's per-pixel budget
};

struct DeviceVerdict {
    DeviceProfile device;
    int width = 0, height = 0;
    int threads_used = 0, host_cores = 0;
    bool host_has_fewer_cores = false;  // ran fewer threads than the device has cores
    std::string simd_target;
    int simd_bits = 0;
    double host_ghz = 0.0;
    double budget_cycles_per_pixel = 0.0;
    double cycles_per_pixel = 0.0;           // the frame on the device (model), all cores, per pixel
    double device_frame_ms = 0.0;            // the frame's device time if it scaled to all its cores
    double budget_frame_ms = 0.0;            // 1000 / fps
    double headroom_cycles_per_pixel = 0.0;  // budget - cost; negative: overrun
    bool fits = false;
    std::string cut_first;  // the largest stage
    std::vector<StageBudget> stages;
};

// The model applied to a run: device cycles = wall ms x threads x host_ghz x 1e6 x core_factor
// for the parallel work; a serial part (bin merge, sRGB conversion, frame set-up) holds every
// device core for its time, so it counts wall ms x device cores instead.
DeviceVerdict judge_device(const DeviceProfile& device, const ProfileResult& run, double host_ghz, int host_cores);

}  // namespace wc
