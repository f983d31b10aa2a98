// The device budget model: budgets per frame and per pixel, and the verdict of a profiled run
// against a device (engine/profile/budget.h).
#include "engine/profile/budget.h"

namespace wc {

double budget_cycles_per_frame(const DeviceProfile& d) { return double(d.cores) * d.clock_ghz * 1e9 / d.fps; }

double budget_cycles_per_pixel(const DeviceProfile& d, int width, int height) {
    return budget_cycles_per_frame(d) / (double(width) * double(height));
}

DeviceVerdict judge_device(const DeviceProfile& device, const ProfileResult& run, double host_ghz, int host_cores) {
    DeviceVerdict v;
    v.device = device;
    v.width = run.width;
    v.height = run.height;
    v.threads_used = run.threads;
    v.host_cores = host_cores;
    v.host_has_fewer_cores = host_cores < device.cores;
    v.simd_target = run.simd_target;
    v.simd_bits = run.simd_bits;
    v.host_ghz = host_ghz;
    const double pixels = double(run.width) * double(run.height);
    v.budget_cycles_per_pixel = budget_cycles_per_pixel(device, run.width, run.height);
    v.budget_frame_ms = 1000.0 / device.fps;
    // ms x 1e6 x GHz = cycles; parallel work on every thread the run used, a serial part on one
    // thread while every device core waits; then the device's cycles for them.
    auto cycles_px = [&](double ms, double serial_ms) {
        const double core_ms = (ms - serial_ms) * double(run.threads) + serial_ms * double(device.cores);
        return core_ms * 1e6 * host_ghz * device.core_factor / pixels;
    };
    v.cycles_per_pixel = 0.0;
    for (const StageCost& s : run.stages) v.cycles_per_pixel += cycles_px(s.wall_ms, s.serial_ms);
    v.device_frame_ms = v.cycles_per_pixel * pixels / (double(device.cores) * device.clock_ghz * 1e6);
    v.headroom_cycles_per_pixel = v.budget_cycles_per_pixel - v.cycles_per_pixel;
    v.fits = v.cycles_per_pixel <= v.budget_cycles_per_pixel;
    double largest = -1.0;
    for (const StageCost& s : run.stages) {
        StageBudget b{s.name, cycles_px(s.wall_ms, s.serial_ms), 0.0};
        b.budget_share = b.device_cycles_per_pixel / v.budget_cycles_per_pixel;
        if (s.name != "other" && b.device_cycles_per_pixel > largest) {
            largest = b.device_cycles_per_pixel;
            v.cut_first = s.name;
        }
        v.stages.push_back(b);
    }
    return v;
}

}  // namespace wc
