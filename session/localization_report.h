#pragma once
// The report of a single-robot localization session, written into its directory from
// session.lcmlog and the walk's stops (localization_walk.csv): summary.json (mode
// "single_robot", localization_summary.h), trajectories.png (top-down map with the true,
// odometry-only and fused paths, the stops and the visual fixes) and localization_error.png
// (position error against truth at each stop, fused and odometry-only).

#include <string>

#include "sim/world.h"

namespace tether::session {

// `map_file` is recorded in the summary when given. Returns a one-line summary for the console.
// Throws std::runtime_error if the log or the stops are missing, or the log holds no ground truth.
std::string writeLocalizationReport(const std::string& session_dir, const sim::World& world,
                                    const std::string& stop_reason, const std::string& map_file);

}  // namespace tether::session
