#pragma once
// The report of a mapping session, written into its directory from session.lcmlog:
// summary.json, trajectories.png (top-down map with the odometry-only, tracker-corrected and
// true trajectories, as the paper's Fig. 1.8a / 1.11a) and odometry_error.png (position error
// against distance travelled, Fig. 1.8b / 1.11b).

#include <string>

#include "sim/world.h"

namespace tether::session {

// Returns a one-line summary for the console. Throws std::runtime_error if the log is missing
// or holds no ground truth.
std::string writeSessionReport(const std::string& session_dir, const sim::World& world,
                               const std::string& stop_reason);

}  // namespace tether::session
