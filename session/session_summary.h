#pragma once
// The figures of a mapping session (summary.json): distance and rotations, captures, tracker
// fixes used and rejected, base relocations and the base's accumulated uncertainty, and the
// pose error at capture times — fused and odometry-only, each against ground truth. The pieces
// every session's summary shares (error statistics, the true track, the processes' counters)
// come first.

#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "explorer_robot/capture_store.h"
#include "session/session_log.h"

namespace tether::session {

// Mean, RMS, max and last of a stream of errors (experiment_stats.h has the experiments' richer
// ErrorStats; distinct names: both are linked into tether-experiment).
struct RunningErrorStats {
  int n = 0;
  double mean = 0.0, rms = 0.0, max = 0.0;  // m
  double last = 0.0;                        // the last one added (the final error)
  void add(double e);
  void finish();
  // {n, mean, rms, max, final}, the errors multiplied by `scale` (100: m to cm).
  nlohmann::json json(double scale) const;
};

// The explorer's true track, measured: length, turning, and the distance travelled by each time.
struct TrueTrack {
  double sim_s = 0.0;
  double distance_m = 0.0;                              // path length
  double rotation_rad = 0.0;                            // total absolute turning
  int in_place_rotations = 0;                           // turning episodes while standing
  std::vector<std::pair<int64_t, double>> distance_at;  // (utime, distance so far)
  double distanceAt(int64_t utime) const;
};
// Throws std::runtime_error when the log lacks ground truth of the explorer.
TrueTrack measureTrack(const SessionLog& log);

// Position error (m) and absolute heading error (deg) of an estimate against the truth.
double positionError(const common::Pose2& estimate, const common::Pose2& truth);
double headingErrorDeg(const common::Pose2& estimate, const common::Pose2& truth);

// Every process's last STATUS: {process: {state, detail, counters}} (rejections, bad messages).
nlohmann::json processesJson(const SessionLog& log);

// The messages rejected, from every process's last STATUS (its rejected.REASON.CHANNEL
// counters, common/status_message.h), from the launcher's own counters of that form
// (`launcher`: {name: n}) and from reading the log ("session_log"):
// {total, by_process: {process: {reason: {channel: n}}}}.
nlohmann::json rejectedJson(const SessionLog& log,
                            const nlohmann::json& launcher = nlohmann::json::object());

struct SessionSummary {
  double distance_m = 0.0;            // true path length of the explorer
  double rotation_rad = 0.0;          // total absolute turning of the explorer
  int in_place_rotations = 0;         // turning episodes while standing
  int captures = 0;                   // in the session's capture index
  int captures_logged = 0;            // captures of the index with a CAPTURE event in the log
  int capture_events_duplicated = 0;  // CAPTURE events repeating a capture id of the log
  int captures_duplicated = 0;  // captures repeating a (waypoint, heading) or a place and heading
  int captures_planned = 0;     // waypoint headings of the explorer's last PLAN, and the captures
                                // of waypoints planned before a resume
  int tracker_messages = 0, tracker_valid = 0;
  int fixes_used = 0, fixes_rejected = 0;  // by the explorer's filter (gate)
  int base_relocations = 0;
  std::vector<double> base_sigma_by_station;  // m, sqrt(σx² + σy²) of the base at each station
  RunningErrorStats fused, odometry;          // position error at capture times
  RunningErrorStats fused_heading_deg, odometry_heading_deg;
  double sim_s = 0.0;
  // Odometry-only position error against distance travelled (Fig. 1.8b / 1.11b).
  std::vector<std::pair<double, double>> odometry_error_by_distance;
  std::vector<std::pair<double, double>> fused_error_by_distance;
};

// Capture figures come from the session's capture index (what is on disk), not from the CAPTURE
// messages of the log: a large UDP message can be lost, a file written atomically cannot.
// Throws std::runtime_error when the log lacks ground truth.
SessionSummary summarize(const SessionLog& log,
                         const std::vector<explorer_robot::CaptureRecord>& captures);
nlohmann::json toJson(const SessionSummary& s);

}  // namespace tether::session
