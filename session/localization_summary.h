#pragma once
// The figures of a single-robot localization session (summary.json, mode "single_robot"): the
// walk's stops against ground truth — fused (odometry + visual fixes) and odometry-only pose
// error at each stop (mean, max, final) — what became of each stop's visual fix, the distance
// travelled and, per stop, the numbers the report's figures draw.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "session/session_log.h"
#include "session/session_summary.h"
#include "session/walk_stops.h"

namespace tether::session {

struct LocalizationStop {
  int step = 0;
  int64_t utime = 0;
  double distance_m = 0.0;  // travelled by the stop (true track)
  common::Pose2 truth, fused, odometry;
  std::optional<common::Pose2> fix;
  std::string outcome;  // of the fix: used, gated, rejected_by_localizer, timed_out, ...
  bool reached = true;
  int views = 1;                                   // viewing directions looked in
  double fused_error = 0.0, odometry_error = 0.0;  // m, position against truth
};

struct LocalizationSummary {
  double sim_s = 0.0, distance_m = 0.0, rotation_rad = 0.0;
  int steps_planned = -1;             // from the explorer's last STATUS (-1: none in the log)
  int steps_blocked = 0;              // steps given up before their goal
  std::map<std::string, int> fixes;   // stops by fix outcome (every outcome listed)
  int views = 0;                      // images localized over all stops ...
  int stops_looked_again = 0;         // ... and stops that looked in more than one direction
  RunningErrorStats fused, odometry;  // position error at the stops, m
  RunningErrorStats fused_heading_deg, odometry_heading_deg;
  RunningErrorStats fix_used, fix_not_used;  // position error of the fixes fused / not fused, m
  std::vector<LocalizationStop> stops;
};

// Stops come from the walk's file (`rows`), truth and the plan's length from the log. Throws
// std::runtime_error when the log lacks ground truth.
LocalizationSummary summarizeLocalization(const SessionLog& log,
                                          const std::vector<WalkStopRow>& rows);
nlohmann::json toJson(const LocalizationSummary& s);

}  // namespace tether::session
