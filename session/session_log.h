#pragma once
// The parts of a recorded session (an LCM log) that reports need, decoded once: true and
// estimated trajectories, captures (poses only; images dropped), tracker fixes and the last
// status of every process. Events that do not decode or validate are counted, not used.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "tether/capture_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"

namespace tether::session {

struct TimedPose {
  int64_t utime = 0;
  common::Pose2 pose;
};

struct SessionLog {
  std::vector<TimedPose> truth_explorer, truth_base;
  std::vector<TimedPose> odometry_explorer;  // EXPLORER_ODOM in the wheel odometry's frame
  std::vector<tether::pose_estimate_t> explorer_poses;
  std::vector<tether::capture_t> captures;  // image payloads cleared
  std::vector<tether::tracker_t> tracker;
  std::map<std::string, tether::status_t> last_status;  // by process name
  tether::plan_t last_plan{};  // the explorer's last PLAN (num_waypoints 0: none)
  int base_station = 0;        // the station the base last stood at (its RELOCATION)
  std::map<std::string, int64_t> events_by_channel;
  // Events of the channels read that did not decode or validate (a hostile host's, a damaged
  // log's): by reason (undecodable, invalid), then channel. None of them is used.
  std::map<std::string, std::map<std::string, int64_t>> rejected;
  int64_t bad_events = 0;  // all of `rejected`
};

// Reads `path`; channel names carry `prefix`. Throws std::runtime_error if the file cannot be
// opened.
SessionLog readSessionLog(const std::string& path, const std::string& prefix = "");

// The sensor profile the simulator ran with, from its last STATUS ("profile NAME" in the
// detail); "unknown" when the log has none (logs recorded before profiles existed).
std::string sensorProfileOf(const SessionLog& log);

// The pose at `utime` by linear interpolation between the neighbouring samples (angle wrapped);
// clamps outside the range. `track` must be sorted by time and non-empty.
common::Pose2 poseAt(const std::vector<TimedPose>& track, int64_t utime);

}  // namespace tether::session
