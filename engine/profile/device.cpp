// Device profiles: reading and checking the files of devices/ (engine/profile/device.h).
#include "engine/profile/device.h"

#include "engine/core/error.h"
#include "engine/core/json_fields.h"
#include "engine/raster/raster.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace wc {

namespace fs = std::filesystem;

namespace {

// Every field a device file may have; any other is refused (a typo must not pass as a default).
void refuse_unknown_fields(const nlohmann::json& j, const std::string& file) {
    static const char* const known[] = {"name",   "cores",     "clock_ghz",   "simd_bits", "width",
                                        "height", "fps",       "core_factor", "source",    "notes",
                                        "core",   "mca_table", "memory_gb_s"};
    for (auto it = j.begin(); it != j.end(); ++it)
        if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return it.key() == k; }) ==
            std::end(known))
            field_fail(file, it.key(),
                       "unknown field (known: name, cores, clock_ghz, simd_bits, width, height, fps, "
                       "core_factor, source, notes, core, mca_table, memory_gb_s)");
}

// core, mca_table and memory_gb_s; the table is read when both of the first two are given.
void parse_mca_fields(const nlohmann::json& j, DeviceProfile& d) {
    const std::string& file = d.file;
    for (const char* f : {"core", "mca_table"}) {
        auto it = j.find(f);
        if (it == j.end()) continue;
        if (!it->is_string() || it->get<std::string>().empty()) field_fail(file, f, "expected a non-empty string");
        (f[0] == 'c' ? d.core : d.mca_table) = it->get<std::string>();
    }
    if (j.contains("memory_gb_s")) d.memory_gb_s = positive_real_field(j, file, "memory_gb_s", 10000.0);
    if (d.core.empty() != d.mca_table.empty())
        field_fail(file, d.core.empty() ? "mca_table" : "core", "needs the other one too (core and mca_table)");
    if (d.core.empty()) return;
    d.mca_table = (fs::path(file).parent_path() / d.mca_table).lexically_normal().string();
    McaCosts costs;
    if (load_mca_costs(d.mca_table, d.core, d.simd_bits, costs)) d.mca = costs;
}

}  // namespace

DeviceProfile parse_device_profile(const std::string& text, const std::string& file) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        fail(file + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const nlohmann::json::exception&) {
        fail(file + ": not valid JSON (a number out of range)");
    }
    if (!j.is_object()) fail(file + ": expected a JSON object with the device's fields");
    refuse_unknown_fields(j, file);
    DeviceProfile d;
    d.file = file;
    const nlohmann::json& name = require_field(j, file, "name");
    if (!name.is_string() || name.get<std::string>().empty()) field_fail(file, "name", "expected a non-empty string");
    d.name = name.get<std::string>();
    d.cores = int_field(j, file, "cores", 1, 1024);
    d.clock_ghz = positive_real_field(j, file, "clock_ghz", 10.0);
    d.simd_bits = int_field(j, file, "simd_bits", 32, 2048);
    d.width = int_field(j, file, "width", 0, kMaxImageSide);
    d.height = int_field(j, file, "height", 0, kMaxImageSide);
    if ((d.width == 0) != (d.height == 0))
        field_fail(file, d.width == 0 ? "width" : "height",
                   "0 only together with the other side (0 x 0: the size the profile is asked for)");
    d.fps = positive_real_field(j, file, "fps", 1000.0);
    d.core_factor = positive_real_field(j, file, "core_factor", 1000.0);
    for (const char* f : {"source", "notes"}) {
        auto it = j.find(f);
        if (it == j.end()) continue;
        if (!it->is_string()) field_fail(file, f, "expected a string");
        if (!d.source.empty()) d.source += ' ';
        d.source += it->get<std::string>();
    }
    parse_mca_fields(j, d);
    return d;
}

DeviceProfile load_device_profile(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) fail(path + ": is a folder, not a device profile (.json)");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path + ": cannot read device profile (no such file or not readable)");
    std::ostringstream s;
    s << in.rdbuf();
    if (s.str().size() > (1u << 20)) fail(path + ": device profile larger than 1 MiB");
    return parse_device_profile(s.str(), path);
}

std::vector<std::string> device_files_in(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) fail(dir + ": device folder missing (name device files with --device FILE)");
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".json" && e.is_regular_file()) files.push_back(e.path().string());
    if (ec) fail(dir + ": cannot list device folder (" + ec.message() + ")");
    if (files.empty()) fail(dir + ": no device profile (*.json) in the folder");
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace wc
