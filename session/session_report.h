#pragma once
// The report of a mapping session, written into its directory from session.lcmlog:
// summary.json, trajectories.png (top-down map with the odometry-only, tracker-corrected and
// true trajectories, as the paper's Fig. 1.8a / 1.11a) and odometry_error.png (position error
// against distance travelled, Fig. 1.8b / 1.11b).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sim/world.h"

namespace tether::session {

// Returns a one-line summary for the console. Throws std::runtime_error if the log is missing
// or holds no ground truth.
// `live` (optional): the explorer's last STATUS as the launcher received it; the waypoints
// reported are its (the log's last STATUS otherwise, e.g. for --report-only).
struct LiveProgress {
  int done = 0, total = 0;
};
// `extra`: keys the launcher adds to summary.json (the log repair, the radio link's faults and
// counts).
std::string writeSessionReport(const std::string& session_dir, const sim::World& world,
                               const std::string& stop_reason,
                               const std::optional<LiveProgress>& live = std::nullopt,
                               const nlohmann::json& extra = nlohmann::json::object());

}  // namespace tether::session
