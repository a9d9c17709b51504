#pragma once
// What a robot tracker (laser three-plane or helix visual) reports for one sensor reading: the
// paper's triplet [ρ φ θ] of the explorer as seen from the sensor, with covariance and quality.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "common/tracker_relation.h"

namespace tether::tracker {

struct TrackerDetection {
  common::TrackerTriplet triplet;                     // [ρ φ θ], sensor frame
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();  // of [ρ φ θ]
  common::Pose2 target;                               // the same as (x, y, θ) in the sensor frame
  Eigen::Matrix3d target_cov = Eigen::Matrix3d::Identity();  // of (x, y, θ)
  double quality = 0.0;         // 0..1 (1: every expected measurement fits at the noise level)
  double residual_rms = 0.0;    // m (laser: range residuals; helix: 0)
  std::vector<int> used_beams;  // laser beams on the target, ascending (empty for the helix)
  int visible_fins = 0;         // laser: fins with enough support
  double time_offset = 0.0;     // s after the scan's stamp at which the target was seen
                                // (laser: its beams; 0 for the helix)
};

// A detection, or the reason there is none (a short machine-readable word, see the trackers).
struct TrackerResult {
  std::optional<TrackerDetection> detection;
  std::string reason;  // empty when detected
  int hypotheses = 0;  // candidates examined (diagnostics)
  explicit operator bool() const { return detection.has_value(); }
};

// The mean of detections of a still target (angles averaged on the circle) and the covariance of
// that mean, assuming independent noise: sum of covariances / n². `ds` must not be empty.
TrackerDetection averageDetections(const std::vector<TrackerDetection>& ds);

// Converts the target pose in the sensor frame and its covariance into [ρ φ θ] with covariance.
void setTripletFromTarget(TrackerDetection* d);
// The reverse: fills target and target_cov from triplet and cov.
void setTargetFromTriplet(TrackerDetection* d);

}  // namespace tether::tracker
