// The host the profile runs on: its cores, its CPU's name and its SIMD targets, for the report
// and for the budget model's conversion of host time into device cycles.
#pragma once

#include <string>

namespace wc {

// Cores this process may run on (its CPU affinity), at least 1.
int host_core_count();

struct HostInfo {
    std::string cpu;
    int cores = 0;
    double clock_ghz = 0.0;  // the clock the model converts host time with
    std::string best_simd;
    int best_simd_bits = 0;
};
// The host's cores, CPU name (/proc/cpuinfo), best SIMD target, and the given clock.
HostInfo describe_host(double clock_ghz);

// The CPU's name in the text of /proc/cpuinfo, from the first processor's lines: x86's
// "model name"; else aarch64's "CPU implementer" and "CPU part" (each distinct core type once,
// e.g. "Arm Cortex-A55 + Arm Cortex-A76"; numbers where the part is not in the table); else
// "cpu model" (MIPS), "cpu" (POWER), "uarch" (RISC-V), "Hardware" or "Processor" (32-bit Arm);
// "unknown" when it has none of them.
std::string cpu_name_from_cpuinfo(const std::string& cpuinfo);

}  // namespace wc
