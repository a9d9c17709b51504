#pragma once
// The base robot's tracking logic without LCM: it knows its own pose (with covariance), runs
// the laser three-plane tracker on each scan — gated around the last detection while the
// target is being followed, over the whole scan once it is lost — and turns a detection into
// the explorer's world pose with eq. 1.1 (the base's own uncertainty included). While the base
// relocates it reports "relocating" instead; when it has arrived it re-estimates its own pose
// from the stationary explorer with the inverse of eq. 1.1, so its uncertainty grows with every
// move (paper 1.7).

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "common/waypoint_controller.h"
#include "tracker/laser_target_tracker.h"

namespace tether::base_robot {

struct TrackingReport {
  int64_t utime = 0;
  bool valid = false;
  std::string reason;                       // why not valid
  tracker::TrackerDetection detection;      // sensor-frame triplet (valid only)
  common::PoseWithCovariance base;          // the base pose used
  common::PoseWithCovariance explorer;      // eq. 1.1 (valid only)
};

struct BaseTrackingParams {
  tracker::LaserTrackerParams laser;
  double gate_radius = 0.5;        // m, search radius around the last detection
  double lost_after_s = 1.0;       // s without a detection: search the whole scan
  double settle_s = 1.0;           // s standing at a new station before re-estimating
  int relocation_fixes = 5;        // detections averaged for the re-estimate
  common::ControllerParams drive{0.2, 0.6, 1.0, 2.0, 0.02, 0.02, 0.35, 0.02, 0.05};
};

class BaseTracking {
 public:
  enum class State { kTracking, kLost, kRelocating, kReestimating };

  BaseTracking(const common::PoseWithCovariance& start, const BaseTrackingParams& p = {});

  // One laser scan (sensor frame = base frame).
  TrackingReport onScan(int64_t utime, const tracker::LaserScan& scan);
  // The base's odometry pose (its own frame); used while relocating.
  void onOdometry(int64_t utime, const common::Pose2& odom);
  // The explorer's fused estimate, for re-estimating the base pose after a move.
  void onExplorerEstimate(int64_t utime, const common::PoseWithCovariance& e);

  // Starts a move to `station` (index `station_index`); the explorer must stand still.
  void relocate(int station_index, const common::Pose2& station);
  // The wheel command (zero unless relocating).
  common::VelocityCommand command() const { return cmd_; }

  State state() const { return state_; }
  static const char* stateName(State s);
  int station() const { return station_; }
  const common::PoseWithCovariance& pose() const { return pose_; }
  const std::map<std::string, int64_t>& rejections() const { return rejections_; }
  int relocations() const { return relocations_; }

 private:
  common::Pose2 odometryEstimate() const;

  BaseTrackingParams p_;
  tracker::LaserTargetTracker laser_;
  common::WaypointController ctrl_;
  common::PoseWithCovariance pose_;
  State state_ = State::kLost;
  int station_ = 0;
  std::optional<Eigen::Vector2d> last_target_;  // sensor frame
  int64_t last_detection_utime_ = 0;
  std::map<std::string, int64_t> rejections_;
  int relocations_ = 0;

  // Relocation.
  common::Pose2 goal_;
  int goal_index_ = 0;
  bool at_goal_position_ = false;
  int64_t arrived_utime_ = 0;
  std::optional<common::Pose2> odom_, odom_at_start_;
  common::Pose2 pose_at_start_;
  std::optional<common::PoseWithCovariance> explorer_;
  std::vector<common::PoseWithCovariance> reestimates_;
  common::VelocityCommand cmd_;
};

}  // namespace tether::base_robot
