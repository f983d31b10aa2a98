// The device budget model: budgets per frame and per pixel, and the verdict of a profiled run
// against a device (engine/profile/budget.h).
#include "engine/profile/budget.h"

#include <algorithm>

namespace wc {

double budget_cycles_per_frame(const DeviceProfile& d) { return double(d.cores) * d.clock_ghz * 1e9 / d.fps; }

double budget_cycles_per_pixel(const DeviceProfile& d, int width, int height) {
    return budget_cycles_per_frame(d) / (double(width) * double(height));
}

namespace {

bool has_stage(const ProfileResult& run, const std::string& name) {
    return std::any_of(run.stages.begin(), run.stages.end(), [&](const StageCost& s) { return s.name == name; });
}

// The stage a kernel's cycles are charged to in this run: its own, or where the run timed that
// work (the filtered mask is one kernel in "mask noise"; an unsplit shading is one "shading").
std::string charged_stage(const McaKernelCost& k, const ProfileResult& run) {
    if (k.stage == "threshold noise") {
        for (const StageCost& s : run.stages)
            if (s.name == k.stage && s.wall_ms <= 0.0 && has_stage(run, "mask noise")) return "mask noise";
    }
    if (!has_stage(run, k.stage) && has_stage(run, "shading")) return "shading";
    return k.stage;
}

// The llvm-mca model's kernel cycles per pixel of each stage of the run (all cores together),
// and the error bar's change of the total at each kernel's low and high ratio.
struct McaStageCycles {
    std::vector<double> stage;
    double low_delta = 0.0, high_delta = 0.0;
};
McaStageCycles mca_stage_cycles(const McaCosts& mca, const ProfileResult& run, double pixels) {
    McaStageCycles out;
    out.stage.assign(run.stages.size(), 0.0);
    for (const McaKernelCost& k : mca.kernels) {
        const std::string stage = charged_stage(k, run);
        for (size_t i = 0; i < run.stages.size(); ++i) {
            if (run.stages[i].name != stage) continue;
            const double c =
                mca_elements(k.kernel, run.counters, run.static_per_vertex) * k.cycles_per_element / pixels;
            out.stage[i] += c;
            out.low_delta += c * (k.ratio_low - 1.0);
            out.high_delta += c * (k.ratio_high - 1.0);
        }
    }
    return out;
}

void set_verdict(DeviceVerdict& v) {
    v.headroom_cycles_per_pixel = v.budget_cycles_per_pixel - v.cycles_per_pixel;
    v.fits = v.cycles_per_pixel <= v.budget_cycles_per_pixel;
    if (v.high_cycles_per_pixel <= v.budget_cycles_per_pixel)
        v.verdict = "fits";
    else if (v.low_cycles_per_pixel > v.budget_cycles_per_pixel)
        v.verdict = "over budget";
    else
        v.verdict = "within the error bar";
}

}  // namespace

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
    v.has_mca = device.mca.has_value();
    v.cost_source = v.has_mca ? "llvm-mca " + device.mca->core : "core_factor estimate";
    McaStageCycles mca;
    if (v.has_mca)
        mca = mca_stage_cycles(*device.mca, run, pixels);
    else
        mca.stage.assign(run.stages.size(), 0.0);
    const std::vector<double>& kernels = mca.stage;
    for (size_t i = 0; i < run.stages.size(); ++i) {
        const StageCost& s = run.stages[i];
        if (s.name == kProfilingStage) continue;  // the profiler's work, not the frame's
        StageBudget b{s.name, 0.0, 0.0, cycles_px(s.wall_ms, s.serial_ms), kernels[i], "core_factor"};
        b.device_cycles_per_pixel = b.factor_cycles_per_pixel;
        if (kernels[i] > 0.0) {
            // The kernels' cycles, and the stage's one-thread part (not in any kernel) by the factor.
            const double serial = s.serial_ms > 0.0 ? cycles_px(s.serial_ms, s.serial_ms) : 0.0;
            b.device_cycles_per_pixel = kernels[i] + serial;
            b.source = serial > 0.0 ? "llvm-mca + core_factor" : "llvm-mca";
        }
        v.factor_cycles_per_pixel += b.factor_cycles_per_pixel;
        v.cycles_per_pixel += b.device_cycles_per_pixel;
        v.stages.push_back(b);
    }
    if (v.has_mca && device.memory_gb_s > 0.0) {
        // The frame's framebuffer writes at the stated bandwidth, every core waiting for them.
        const double seconds = double(run.counters.framebuffer_bytes) / (device.memory_gb_s * 1e9);
        v.memory_cycles_per_pixel = seconds * device.clock_ghz * 1e9 * double(device.cores) / pixels;
        v.cycles_per_pixel += v.memory_cycles_per_pixel;
    }
    v.ratio_low = v.has_mca ? device.mca->ratio_low : 1.0;
    v.ratio_high = v.has_mca ? device.mca->ratio_high : 1.0;
    v.low_cycles_per_pixel = v.cycles_per_pixel + mca.low_delta;
    v.high_cycles_per_pixel = v.cycles_per_pixel + mca.high_delta;
    v.device_frame_ms = v.cycles_per_pixel * pixels / (double(device.cores) * device.clock_ghz * 1e6);
    set_verdict(v);
    double largest = -1.0;
    for (StageBudget& b : v.stages) {
        b.budget_share = b.device_cycles_per_pixel / v.budget_cycles_per_pixel;
        if (b.name != "other" && b.device_cycles_per_pixel > largest) {
            largest = b.device_cycles_per_pixel;
            v.cut_first = b.name;
        }
    }
    return v;
}

}  // namespace wc
