#pragma once
// A tracker's detections against the truth, summed over frames (the laser and the helix
// benches): the share detected, false detections (beyond the tolerances), RMS and worst
// position and heading errors, why frames were missed, and the tracker's time.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "tracker/tracker_detection.h"

namespace tether::bench {

struct DetectionTally {
  int frames = 0, detected = 0, false_detections = 0;
  double se_pos = 0, se_head = 0, worst_pos = 0, worst_head = 0;
  double seconds = 0;  // the tracker's, added by the caller
  std::map<std::string, int> missed_by_reason;
  std::vector<double> qualities;  // of the correct detections

  // Counts one frame; true when it is a detection within max_pos_m and max_head_rad of truth.
  bool add(const tracker::TrackerResult& r, const common::Pose2& truth, double max_pos_m,
           double max_head_rad);
  void merge(const DetectionTally& o);
  // The figures; `unit` names the frames ("scans", "frames") in the keys.
  nlohmann::json json(const std::string& unit) const;
};

}  // namespace tether::bench
