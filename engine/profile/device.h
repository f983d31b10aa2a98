// Device profiles: the JSON files of devices/ that name a device's cores, clock, SIMD width,
// resolution and frame rate for the budget model (engine/profile/budget.h).
#pragma once

#include "engine/profile/mca.h"

#include <optional>
#include <string>
#include <vector>

namespace wc {

struct DeviceProfile {
    std::string file;  // where it was read from (for messages)
    std::string name;
    int cores = 0;
    double clock_ghz = 0.0;
    int simd_bits = 0;          // widest float vector the device has (128: NEON)
    int width = 0, height = 0;  // 0 x 0: the size the profile was asked for
    double fps = 0.0;
    double core_factor = 1.0;     // device cycles per host cycle of the same work (the fallback)
    std::string source;           // where the figures come from; notes
    std::string core;             // llvm-mca's name of the device's core (-mcpu), or empty
    std::string mca_table;        // the llvm-mca table (resolved beside the device file), or empty
    double memory_gb_s = 0.0;     // DRAM bandwidth for the memory term; 0: none stated
    std::optional<McaCosts> mca;  // the table's rows for the core; none: core_factor only
};

// Parses a device profile's JSON text. Fields: name (string), cores (integer 1..1024),
// clock_ghz (0, 10], simd_bits (integer 32..2048), width and height (integers 1..kMaxImageSide,
// or both 0), fps (0, 1000], core_factor (0, 1000], and optional source / notes strings, core
// (llvm-mca -mcpu name) with mca_table (a path relative to the device file's folder) and
// memory_gb_s (0, 10000]; any other field is refused. With core and mca_table the table is read:
// its rows for the core at the widest build within simd_bits become `mca` (none: the core has
// no rows, core_factor is used). Throws wc::Error("<file>: <field>: <problem>").
DeviceProfile parse_device_profile(const std::string& json_text, const std::string& file);
DeviceProfile load_device_profile(const std::string& path);

// The *.json files of a folder, sorted by name. Throws wc::Error when the folder is missing or
// has none.
std::vector<std::string> device_files_in(const std::string& dir);

}  // namespace wc
