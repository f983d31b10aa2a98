// The host: core count (affinity), CPU name (/proc/cpuinfo) and best SIMD target.
#include "engine/profile/host.h"

#include "wetcloth/material/simd_target.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>
#include <sched.h>

namespace wc {

int host_core_count() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

namespace {

std::string trimmed(const std::string& s) {
    const size_t begin = s.find_first_not_of(" \t\r");
    if (begin == std::string::npos) return "";
    return s.substr(begin, s.find_last_not_of(" \t\r") - begin + 1);
}

// /proc/cpuinfo's "KEY<tabs>: VALUE" lines, in order.
std::vector<std::pair<std::string, std::string>> cpuinfo_fields(const std::string& text) {
    std::vector<std::pair<std::string, std::string>> fields;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        const size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        fields.emplace_back(trimmed(line.substr(0, colon)), trimmed(line.substr(colon + 1)));
    }
    return fields;
}

// Arm's "MIDR_EL1" implementer codes, and Arm Ltd's own part numbers (Arm's technical
// reference manuals, MIDR_EL1.PartNum).
const char* arm_implementer_name(unsigned long code) {
    switch (code) {
        case 0x41: return "Arm";
        case 0x42: return "Broadcom";
        case 0x43: return "Cavium";
        case 0x46: return "Fujitsu";
        case 0x48: return "HiSilicon";
        case 0x4e: return "NVIDIA";
        case 0x51: return "Qualcomm";
        case 0x53: return "Samsung";
        case 0x61: return "Apple";
        case 0xc0: return "Ampere";
        default: return nullptr;
    }
}

const char* arm_part_name(unsigned long part) {
    switch (part) {
        case 0xd03: return "Cortex-A53";
        case 0xd04: return "Cortex-A35";
        case 0xd05: return "Cortex-A55";
        case 0xd07: return "Cortex-A57";
        case 0xd08: return "Cortex-A72";
        case 0xd09: return "Cortex-A73";
        case 0xd0a: return "Cortex-A75";
        case 0xd0b: return "Cortex-A76";
        case 0xd0c: return "Neoverse-N1";
        case 0xd0d: return "Cortex-A77";
        case 0xd40: return "Neoverse-V1";
        case 0xd41: return "Cortex-A78";
        case 0xd44: return "Cortex-X1";
        case 0xd46: return "Cortex-A510";
        case 0xd47: return "Cortex-A710";
        case 0xd48: return "Cortex-X2";
        case 0xd49: return "Neoverse-N2";
        case 0xd4f: return "Neoverse-V2";
        default: return nullptr;
    }
}

// "Arm Neoverse-N1"; numbers for what the tables do not name ("Apple part 0x022").
std::string arm_core_name(const std::string& implementer, const std::string& part) {
    const unsigned long imp = std::strtoul(implementer.c_str(), nullptr, 0);
    const unsigned long num = std::strtoul(part.c_str(), nullptr, 0);
    const char* imp_name = arm_implementer_name(imp);
    const char* part_name = imp == 0x41 ? arm_part_name(num) : nullptr;
    char buf[96];
    if (imp_name && part_name)
        std::snprintf(buf, sizeof buf, "%s %s", imp_name, part_name);
    else if (imp_name)
        std::snprintf(buf, sizeof buf, "%s part 0x%03lx", imp_name, num);
    else
        std::snprintf(buf, sizeof buf, "implementer 0x%02lx part 0x%03lx", imp, num);
    return buf;
}

// aarch64: one "CPU implementer" / "CPU part" pair per processor; each distinct core type once.
std::string arm_cores_name(const std::vector<std::pair<std::string, std::string>>& fields) {
    std::vector<std::string> cores;
    std::string implementer;
    for (const auto& [key, value] : fields) {
        if (key == "CPU implementer") implementer = value;
        if (key != "CPU part" || implementer.empty()) continue;
        std::string core = arm_core_name(implementer, value);
        if (std::find(cores.begin(), cores.end(), core) == cores.end()) cores.push_back(core);
    }
    std::string name;
    for (const std::string& core : cores) name += (name.empty() ? "" : " + ") + core;
    return name;
}

}  // namespace

std::string cpu_name_from_cpuinfo(const std::string& cpuinfo) {
    const auto fields = cpuinfo_fields(cpuinfo);
    auto first = [&](const char* key) {
        for (const auto& [k, v] : fields)
            if (k == key && !v.empty()) return v;
        return std::string();
    };
    std::string name = first("model name");
    if (name.empty()) name = arm_cores_name(fields);
    for (const char* key : {"cpu model", "cpu", "uarch", "Hardware", "Processor"})
        if (name.empty()) name = first(key);
    return name.empty() ? "unknown" : name;
}

HostInfo describe_host(double clock_ghz) {
    HostInfo h;
    h.cores = host_core_count();
    h.clock_ghz = clock_ghz;
    std::ifstream in("/proc/cpuinfo");
    std::ostringstream text;
    if (in) text << in.rdbuf();
    h.cpu = cpu_name_from_cpuinfo(text.str());
    const auto& targets = supported_simd_targets();
    if (!targets.empty()) {
        h.best_simd = targets.front().name;
        h.best_simd_bits = targets.front().vector_bits;
    }
    return h;
}

}  // namespace wc
