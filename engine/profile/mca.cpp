// Device cycles from llvm-mca: reading perf/mca.py's table and the frame's element counts
// (engine/profile/mca.h).
#include "engine/profile/mca.h"

#include "engine/core/error.h"
#include "engine/core/json_fields.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wc {

namespace {

nlohmann::json read_table(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) fail(path + ": is a folder, not an llvm-mca table (.json)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path + ": cannot read the llvm-mca table (no such file or not readable; perf/mca.py writes it)");
    std::ostringstream s;
    s << in.rdbuf();
    if (s.str().size() > (4u << 20)) fail(path + ": llvm-mca table larger than 4 MiB");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(s.str());
    } catch (const nlohmann::json::exception&) {
        fail(path + ": not valid JSON (perf/mca.py writes this table)");
    }
    if (!j.is_object()) fail(path + ": expected a JSON object (perf/mca.py's table)");
    for (const char* f : {"builds", "kernels", "stages", "validation"}) require_field(j, path, f);
    if (!j["kernels"].is_array()) field_fail(path, "kernels", "expected an array");
    return j;
}

// A finite number > 0 at j[key] (a cycles figure or a ratio).
double positive(const nlohmann::json& j, const std::string& file, const std::string& field) {
    if (!j.is_number() || !std::isfinite(j.get<double>()) || j.get<double>() <= 0.0)
        field_fail(file, field, "expected a finite number > 0");
    return j.get<double>();
}

std::string text(const nlohmann::json& j, const std::string& file, const std::string& field) {
    if (!j.is_string()) field_fail(file, field, "expected a string");
    return j.get<std::string>();
}

// The widest build that models `core` and is no wider than simd_bits; empty when none.
std::string pick_build(const nlohmann::json& builds, const std::string& file, const std::string& core, int simd_bits) {
    if (!builds.is_object()) field_fail(file, "builds", "expected an object");
    std::string best;
    int best_bits = 0;
    for (auto it = builds.begin(); it != builds.end(); ++it) {
        const int bits = int_field(it.value(), file, "simd_bits", 32, 2048);
        const nlohmann::json& cores = require_field(it.value(), file, "cores");
        bool has = false;
        for (const auto& c : cores) has = has || (c.is_string() && c.get<std::string>() == core);
        if (has && bits <= simd_bits && bits > best_bits) best = it.key(), best_bits = bits;
    }
    return best;
}

}  // namespace

bool load_mca_costs(const std::string& path, const std::string& core, int simd_bits, McaCosts& out) {
    const nlohmann::json j = read_table(path);
    const std::string build = pick_build(j["builds"], path, core, simd_bits);
    if (build.empty()) return false;
    McaCosts c;
    c.table_file = path;
    c.core = core;
    c.build = build;
    const nlohmann::json& val = j["validation"];
    c.ratio_low = positive(require_field(val, path, "ratio_low"), path, "validation.ratio_low");
    c.ratio_high = positive(require_field(val, path, "ratio_high"), path, "validation.ratio_high");
    if (c.ratio_low > c.ratio_high) field_fail(path, "validation", "ratio_low is above ratio_high");
    if (j.contains("memory")) c.memory_note = text(j["memory"], path, "memory");
    for (const nlohmann::json& k : j["kernels"]) {
        McaKernelCost kc;
        kc.kernel = text(require_field(k, path, "kernel"), path, "kernel");
        kc.stage = text(require_field(k, path, "stage"), path, kc.kernel + ".stage");
        kc.element = text(require_field(k, path, "element"), path, kc.kernel + ".element");
        const std::string where = kc.kernel + ".builds." + build + ".cores." + core;
        const nlohmann::json& b = require_field(require_field(k, path, "builds"), path, build.c_str());
        const nlohmann::json& cc = require_field(require_field(b, path, "cores"), path, core.c_str());
        kc.cycles_per_element =
            positive(require_field(cc, path, "cycles_per_element"), path, where + ".cycles_per_element");
        if (mca_elements(kc.kernel, FrameCounters{}, false) < 0.0)
            field_fail(path, kc.kernel, "unknown kernel (the profile counts no elements for it)");
        const nlohmann::json& vk = require_field(require_field(val, path, "kernels"), path, kc.kernel.c_str());
        const std::string vwhere = "validation.kernels." + kc.kernel;
        kc.host_ratio = positive(require_field(vk, path, "ratio"), path, vwhere + ".ratio");
        kc.ratio_low = positive(require_field(vk, path, "ratio_low"), path, vwhere + ".ratio_low");
        kc.ratio_high = positive(require_field(vk, path, "ratio_high"), path, vwhere + ".ratio_high");
        if (kc.ratio_low > kc.ratio_high) field_fail(path, vwhere, "ratio_low is above ratio_high");
        c.kernels.push_back(kc);
    }
    if (c.kernels.empty()) field_fail(path, "kernels", "no kernel rows");
    out = c;
    return true;
}

std::vector<std::string> mca_table_stages(const std::string& path) {
    const nlohmann::json j = read_table(path);
    std::vector<std::string> out;
    for (const char* section : {"llvm-mca", "core_factor"}) {
        const nlohmann::json& st = require_field(j["stages"], path, section);
        if (!st.is_object()) field_fail(path, std::string("stages.") + section, "expected an object by stage");
        for (auto it = st.begin(); it != st.end(); ++it) out.push_back(std::string(section) + ": " + it.key());
    }
    return out;
}

double mca_elements(const std::string& kernel, const FrameCounters& c, bool static_per_vertex) {
    const double noise3 = double(c.wet_material_pixels) * (static_per_vertex ? 1.0 : 2.0);
    const double block_pixels = 64.0 * double(c.blocks_touched);
    if (kernel == "noise2") return std::max(0.0, double(c.noise_evaluations) - noise3);
    if (kernel == "noise3") return std::min(noise3, double(c.noise_evaluations));
    if (kernel == "shade" || kernel == "gather_interpolate") return double(c.shaded_pixels);
    if (kernel == "probe") return double(c.probe_pixels);
    if (kernel == "raster" || kernel == "gather_pack") return block_pixels;
    // The profile's frame ends in its 8-bit image (3 bytes a pixel) by the packed path: each shaded
    // pixel encoded once (EncodeSrgb8Words), each framebuffer pixel resolved (ResolveTilePacked).
    if (kernel == "encode") return double(c.shaded_pixels);
    if (kernel == "resolve") return double(c.framebuffer_bytes) / 3.0;
    return -1.0;
}

}  // namespace wc
