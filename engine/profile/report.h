// The profile's report: report.json, the terminal text and blocks.csv.
#pragma once

#include "engine/image/frame.h"
#include "engine/profile/budget.h"
#include "engine/profile/host.h"
#include "engine/profile/profile.h"

#include <string>
#include <vector>

namespace wc {

// report.json: the run, its stages (wall ms, share, ns and host cycles per shaded pixel), the
// counters, the host, and each device's verdict.
std::string report_json(const ProfileResult& run, const HostInfo& host, const std::vector<DeviceVerdict>& verdicts,
                        const std::string& heatmap_field);
// The terminal report: the stage table, the counters, then one block per device.
std::string format_report(const ProfileResult& run, const HostInfo& host, const std::vector<DeviceVerdict>& verdicts);

// bx,by,x,y,time_ns,triangles,covered,shaded,helper,wet (x, y: the block's top-left pixel;
// time_ns: the block's whole time).
void write_blocks_csv(const std::string& path, const FrameProfile& profile);

}  // namespace wc
