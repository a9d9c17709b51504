#pragma once
// The base robot's logic, free of any middleware (tether-base wraps it with LCM): it runs the
// laser three-plane tracker on every scan, turns each detection into the explorer's world pose
// with eq. 1.1 (covariance from the tracker and from the base's own pose), and relocates the
// base to a new station on request, re-estimating its own pose from the stationary explorer
// with the inverse of eq. 1.1 (paper 1.7: the base's uncertainty grows with every move).
//
// Trackers (TrackerMode): "laser" runs the laser tracker on every scan and falls back to the
// helix visual tracker (base camera) while the laser has lost the target; "helix" uses only the
// helix tracker; "both" runs both, each detection giving its own report. The helix tracker needs
// base-camera images: cameraRequest() says when to ask for one and where to point the pan head
// (the predicted explorer bearing, or a sweep while there is no prediction).
//
// Everything is driven by message time (utime): feeding the same messages in the same order
// gives the same outputs, live or from a log.
//
// The floor: while it tracks from a station, standing still, the base ray-traces every
// grid_every-th scan into an occupancy grid (occupancy/laser_grid_builder.h; the explorer's
// fins removed) and offers it for FLOOR_MAP (floorGrid()).
//
// Relocation handshake (common/relocation.h, base_robot/README.md): the base announces its
// state, station and pose (announcement(), about once a second and on every change). When the
// explorer reports the leg of the current station done, the base decides the next station (the
// site file's next one, or without a site a pose at the frontier of its grid, or none) and
// announces it. When the explorer, parked, asks it to move to a station, the base drives there
// on odometry (TRACKER invalid, reason "relocating"), then awaits a fix (collects fix_scans
// detections of the still explorer and takes EXPLORER_POSE), then tracks from there.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/angle.h"
#include "common/occupancy_grid_lcm.h"
#include "common/pose2.h"
#include "common/relocation.h"
#include "common/tracker_relation.h"
#include "common/waypoint_controller.h"
#include "occupancy/laser_grid_builder.h"
#include "planner/site_file.h"
#include "planner/station_choice.h"
#include "tracker/helix_calibration.h"
#include "tracker/helix_tracker.h"
#include "tracker/laser_scan.h"
#include "tracker/laser_target_tracker.h"
#include "tracker/tracker_detection.h"

namespace tether::base_robot {

using common::BaseState;
using common::stateName;

enum class TrackerMode { kLaser, kHelix, kBoth };
// "laser", "helix" or "both"; throws std::invalid_argument naming the text otherwise.
TrackerMode trackerModeFromName(const std::string& name);
enum class TrackerMethod { kLaser, kHelix };

// The base's controller for relocation drives: 0.3 m/s, to 3 cm and 2 degrees.
common::ControllerParams relocationDrive();

struct BaseNodeParams {
  tracker::LaserTrackerParams laser;
  common::PoseWithCovariance start;  // the base's world pose at start, with covariance
  int station = 0;                   // the station index it starts at
  // The stations in order (the first is where the base starts); empty: the base chooses each
  // next station at the frontier of its floor grid.
  std::vector<planner::SiteStation> site;
  planner::StationChoiceParams station_choice;
  occupancy::LaserGridParams grid;
  int grid_every = 5;            // tracked scans per scan added to the floor grid
  int grid_min_scans = 5;        // scans added at a station before its grid is offered
  double grid_period = 2.0;      // s, shortest interval between two offered grids
  int grid_min_change = 40;      // cell changes (0.1 m2 at 5 cm) that make a grid worth offering
  double grid_refresh = 10.0;    // s, an unchanged grid is offered again after this
  double announce_period = 1.0;  // s between announcements
  double gate_radius = 0.5;      // m, around the predicted explorer position
  int lost_after = 10;           // scans without a detection before the state is "lost"
  int fix_scans = 5;             // detections averaged for a relocation fix
  // Relocation driving (on odometry) and the dead-reckoning uncertainty it adds.
  common::ControllerParams drive = relocationDrive();
  double odom_sigma_per_m = 0.02;                          // m of position std per m driven
  double odom_heading_sigma_per_m = common::deg2rad(1.5);  // rad per m driven
  double odom_heading_sigma_per_rad = 0.02;                // rad per rad turned
  // Helix visual tracker. Without a calibration it is off (and "laser" has no fallback).
  TrackerMode mode = TrackerMode::kLaser;
  tracker::HelixTrackerParams helix;
  std::optional<tracker::HelixCalibration> helix_calibration;
  double camera_period = 0.2;   // s of message time between camera requests
  double camera_timeout = 1.0;  // s, an unanswered request is given up after this
  double search_pan_step = common::deg2rad(40.0);  // rad, pan sweep step with no prediction
};

// A base-camera image to ask for (CAMERA_REQUEST, action PAN_AND_CAPTURE).
struct CameraRequest {
  int64_t utime = 0;
  int64_t request_id = 0;
  double pan = 0.0;  // rad, in the base frame
};

// One TRACKER message's content.
struct TrackerReport {
  int64_t utime = 0;
  TrackerMethod method = TrackerMethod::kLaser;
  bool valid = false;
  std::string reason;  // empty when valid
  tracker::TrackerDetection detection;
  common::PoseWithCovariance base;      // base pose used
  common::PoseWithCovariance explorer;  // eq. 1.1
};

struct DriveCommand {
  int64_t utime = 0;
  double v = 0.0, omega = 0.0;
  bool stop = false;
};

class BaseTrackerNode {
 public:
  explicit BaseTrackerNode(const BaseNodeParams& p);

  // Every laser scan gives one report (valid or with the reason it is not). In "helix" mode the
  // laser is not used: call only when laserActive().
  TrackerReport onLaserScan(int64_t utime, const tracker::LaserScan& scan);
  bool laserActive() const { return p_.mode != TrackerMode::kHelix; }
  // Whether the helix tracker is in use now ("helix", "both", or "laser" with the target lost
  // by the laser), given a calibration.
  bool helixActive() const;
  // Called with the time of every input message: the camera request due now, if any.
  std::optional<CameraRequest> cameraRequest(int64_t utime);
  // A base-camera image (pan: the pan-head angle it was taken at, rad, base frame). One report
  // (method HELIX) while the helix tracker is active, else nothing (counted).
  std::optional<TrackerReport> onCameraImage(int64_t utime, const cv::Mat& gray,
                                             const common::CameraIntrinsics& k, double pan,
                                             int64_t request_id);
  // Base odometry; while relocating returns the next velocity command.
  std::optional<DriveCommand> onOdometry(int64_t utime, const common::Pose2& odom_pose);
  // The explorer's fused pose (EXPLORER_POSE): a prediction for gating, and the reference for
  // re-estimating the base after a move.
  void onExplorerPose(int64_t utime, const common::PoseWithCovariance& pose);
  // Every laser scan, whichever tracker is in use: added to the floor grid while the base
  // tracks from its station (with the explorer's newest detection, if at most 0.3 s old).
  void mapFloor(int64_t utime, const tracker::LaserScan& scan);
  // The explorer's side of the handshake. Returns true when this starts a relocation.
  bool onExplorerRequest(const common::ExplorerRequest& r);
  // The announcement due at `utime` (state changed, or announce_period since the last), if any.
  std::optional<common::BaseAnnouncement> announcement(int64_t utime);
  // The floor grid due at `utime` (see the grid_* parameters), if any.
  std::optional<common::StationGrid> floorGrid(int64_t utime);
  // The floor grid as it is now.
  common::OccupancyGrid currentFloorGrid() const { return floor_.grid(); }
  // Counts something rejected (bad message, unusable scan) under `name`.
  void count(const std::string& name, int64_t n = 1) { counters_[name] += n; }

  BaseState state() const { return state_; }
  int station() const { return station_; }
  const common::PoseWithCovariance& basePose() const { return base_; }
  const std::map<std::string, int64_t>& counters() const { return counters_; }
  std::string detail() const;
  // True once after every state change (for publishing STATUS promptly).
  bool takeStateChanged();

 private:
  std::optional<tracker::LaserPrediction> prediction() const;
  void setState(BaseState s);
  void finishFix();
  // The common part of a detection by either tracker.
  void accept(int64_t utime, const tracker::TrackerDetection& d, TrackerReport* r);
  void lostCheck();
  void decideNextStation();
  common::BaseAnnouncement currentAnnouncement(int64_t utime) const;

  BaseNodeParams p_;
  tracker::LaserTargetTracker laser_;
  std::optional<tracker::HelixTracker> helix_;
  BaseState state_ = BaseState::kLost;
  bool state_changed_ = true;
  common::PoseWithCovariance base_;
  int station_ = 0;
  std::map<std::string, int64_t> counters_;
  // Tracking.
  int misses_ = 1 << 20;
  Eigen::Vector2d last_target_ = Eigen::Vector2d::Zero();  // base frame
  std::optional<common::PoseWithCovariance> explorer_pose_;
  int64_t explorer_pose_utime_ = 0;
  int64_t last_detection_utime_ = 0;
  bool ever_detected_ = false;
  // Helix tracking and camera requests.
  int helix_misses_ = 1 << 20;
  int images_since_detection_ = 0;  // failed images since the last detection (either tracker)
  int64_t request_counter_ = 0;
  int64_t pending_request_ = -1;
  int64_t pending_utime_ = 0;
  int64_t last_request_utime_ = std::numeric_limits<int64_t>::min() / 2;
  double search_pan_ = 0.0;
  // Floor grid.
  occupancy::LaserGridBuilder floor_;
  int tracked_scans_ = 0, scans_at_station_ = 0;
  int64_t last_grid_utime_ = std::numeric_limits<int64_t>::min() / 2;
  int64_t last_grid_changes_ = -1;
  // Stations and relocation.
  std::vector<common::Pose2> visited_;  // the stations the base has tracked from, in order
  std::optional<common::BaseAnnouncement> next_;  // decided once the leg is done
  int64_t last_announce_utime_ = std::numeric_limits<int64_t>::min() / 2;
  bool announce_now_ = true;
  common::WaypointController drive_;
  common::Pose2 goal_;
  int goal_station_ = -1;
  bool have_odom_start_ = false;
  common::Pose2 odom_start_, odom_last_;
  common::PoseWithCovariance base_at_start_;
  double driven_ = 0.0, turned_ = 0.0;
  std::vector<tracker::TrackerDetection> fix_;
};

}  // namespace tether::base_robot
