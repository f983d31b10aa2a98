// The device budget model (Arm's method): a device has cores x clock cycles a second;
// a frame of width x height at fps leaves budget = cores x clock / (width x height x fps) cycles
// per pixel. The measured side renders the way the device would (its thread count, up to the
// host's cores; SIMD no wider than the device's; its resolution). Two models give the device's
// cycles:
//  - llvm-mca (a device whose core has rows in devices/mca/cycles.json): per stage, the frame's
//    element counts x the cycles per element of the stage's kernels on the device's own core
//    and SIMD width (engine/profile/mca.h), plus the memory term framebuffer_bytes / memory_gb_s
//    (the frame's writes at the stated DRAM bandwidth, all cores waiting, no overlap); a stage
//    with no kernel row, and the one-thread part of a stage, fall back to core_factor. The host
//    validation's ratio range of each kernel (measured / llvm-mca at SSE4 and AVX2) bounds its
//    part: the verdict is a range.
//  - core_factor (every device; the only one without table rows): host wall ms x threads x
//    host GHz x 1e6 x core_factor, core_factor an estimate of device cycles per host cycle.
// Both are models, not measurements on the device.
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
    double device_cycles_per_pixel = 0.0;      // by the device's cost source (mca where it has one)
    double budget_share = 0.0;                 // of the device's per-pixel budget
    double factor_cycles_per_pixel = 0.0;      // the core_factor model's figure
    double mca_kernel_cycles_per_pixel = 0.0;  // the llvm-mca kernels' part (0 without mca)
    std::string source;                        // "llvm-mca", "core_factor", "llvm-mca + core_factor"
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
    // Where the cycles come from: "llvm-mca <core>" or "core_factor estimate".
    std::string cost_source;
    bool has_mca = false;
    double factor_cycles_per_pixel = 0.0;  // the core_factor model's total, for every device
    double memory_cycles_per_pixel = 0.0;  // the memory term (mca model), in the total
    // The mca total with each kernel's cycles scaled by its host validation ratio range.
    double low_cycles_per_pixel = 0.0, high_cycles_per_pixel = 0.0;
    double ratio_low = 1.0, ratio_high = 1.0;  // the table's range over all kernels (for the text)
    std::string verdict;  // "fits", "over budget", or "within the error bar" (the range spans the budget)
};

// The models applied to a run. core_factor: device cycles = wall ms x threads x host_ghz x 1e6 x
// core_factor for the parallel work; a serial part (bin merge, frame set-up, skinning)
// holds every device core for its time, so it counts wall ms x device cores instead. llvm-mca
// (device.mca set): as the header says; cycles_per_pixel, fits and cut_first then follow it.
DeviceVerdict judge_device(const DeviceProfile& device, const ProfileResult& run, double host_ghz, int host_cores);

}  // namespace wc
