// Device cycles from llvm-mca: the table perf/mca.py writes (devices/mca/cycles.json), the cycles
// per element of each hot kernel's inner loop for each core it models, and the frame's element
// counts those cycles multiply (engine/profile/budget.h uses both).
#pragma once

#include "engine/image/frame.h"

#include <string>
#include <vector>

namespace wc {

// One kernel's cycles per element on one core at one SIMD build.
struct McaKernelCost {
    std::string kernel;  // noise2, noise3, shade, probe, raster, gather_pack, gather_interpolate, resolve
    std::string stage;   // the profile stage it is charged to
    std::string element;
    double cycles_per_element = 0.0;
    double host_ratio = 0.0;  // measured / llvm-mca on the host at SSE4 (0: not validated)
    // The kernel's error bar: its ratio range over the host's SSE4 and AVX2 builds.
    double ratio_low = 1.0, ratio_high = 1.0;
};

// What the table says for one core: the kernels at the widest build of the core that fits the
// device's SIMD width, which stages llvm-mca covers, and the host validation's error bar.
struct McaCosts {
    std::string table_file;
    std::string core;   // llvm-mca -mcpu
    std::string build;  // neon, sse4, avx2
    std::vector<McaKernelCost> kernels;
    // The validation's ratio range over every validated kernel (measured host cycles / llvm-mca
    // cycles); each kernel's own range bounds its part of the verdict.
    double ratio_low = 1.0, ratio_high = 1.0;
    std::string memory_note;  // the memory term's statement
};

// The table's costs for `core` at the widest build no wider than simd_bits. Returns false (and
// leaves `out` alone) when the table has no rows for the core; throws wc::Error("<file>: ...")
// for a missing or malformed table.
bool load_mca_costs(const std::string& table_path, const std::string& core, int simd_bits, McaCosts& out);

// The stages the table names: those its kernels charge ("llvm-mca") and those it leaves to
// core_factor (front end, texture, one-thread parts), section first: "llvm-mca: BRDF",
// "core_factor: vertex". Every stage of frame_stages should be among them (but kProfilingStage,
// which no device is charged).
std::vector<std::string> mca_table_stages(const std::string& table_path);

// Elements of a kernel in a frame, from the frame's counters (what perf/mca.py's "element"
// names): 2D samples = noise_evaluations - 3D samples; 3D samples = 2 per wet-material pixel
// (moving and static term; 1 with the static term per vertex); shade and interpolation per
// shaded pixel; probe per probe pixel; raster and the gather's pack per pixel of every touched
// 8x8 block (64 x blocks_touched); resolve per pixel of the profile's 8-bit frame
// (framebuffer_bytes / 3: the kernel is the tiles' resolve with the sRGB8 encoding).
double mca_elements(const std::string& kernel, const FrameCounters& counters, bool static_per_vertex);

}  // namespace wc
