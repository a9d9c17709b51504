#pragma once
// The explorer's mapping logic, free of any middleware (tether-explorer wraps it with LCM): the
// EKF (odometry prediction, tracker fixes gated), the mission, and the legs. A leg is planned
// when the base tracks from its station and the floor is known there: from the base's own
// laser grid (FLOOR_MAP) or from a floor plan the user gave. When the leg's waypoints are done
// it is planned once more on the newest grid (floor that the explorer itself hid from the laser
// at first), then the explorer reports it done, learns the next station from the base, moves to
// a transfer point both stations see, and asks the base to move. Capture records are made here;
// the process stores and publishes them. Driven by message time only.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/occupancy_grid.h"
#include "common/occupancy_grid_lcm.h"
#include "common/relocation.h"
#include "explorer_robot/capture_store.h"
#include "explorer_robot/mission.h"
#include "fusion/pose_ekf.h"
#include "planner/coverage_plan.h"

namespace tether::explorer_robot {

struct MappingNodeParams {
  common::Pose2 start;  // the operator's start pose (the odometry-only estimate's)
  // A resumed session's odometry-only estimate goes on from here instead of `start`.
  std::optional<common::Pose2> odometry_start;
  // A resumed session's floor as last planned on: the base maps its station afresh, and the
  // floor the standing explorer hides from its laser is unknown at first; on the first leg
  // after the restart, what this grid saw free fills it in.
  std::optional<common::OccupancyGrid> resume_floor;
  planner::CoverageParams coverage;  // spacing, headings, clearances, tracker range
  MissionParams mission;
  common::ControllerParams controller;
  fusion::PoseEkfParams ekf;
  double request_period = 1.0;  // s between repeats of a request to the base
  int completion_passes = 3;    // re-plans of a leg on a newer grid
};

struct MappingOutputs {
  common::VelocityCommand cmd;
  std::optional<int64_t> image_request;            // ask the camera, with this request id
  std::optional<common::ExplorerRequest> request;  // to the base (RELOCATION)
  bool plan_changed = false;                       // waypoints or stations were added
};

class MappingNode {
 public:
  // `stored`: captures of an earlier run of this session (resumed: not taken again).
  // `floor_plan`: the user's floor plan; without it the base's FLOOR_MAP grids are used.
  MappingNode(MappingNodeParams params, std::vector<CaptureRecord> stored = {},
              std::optional<common::OccupancyGrid> floor_plan = std::nullopt);

  // Returns false when the odometry is refused (older than the previous one).
  bool onOdometry(int64_t utime, const common::Pose2& odom);
  // A valid tracker fix: the explorer's pose by eq. 1.1 with its covariance.
  void onTracker(int64_t utime, const common::PoseWithCovariance& explorer);
  void onBase(const common::BaseAnnouncement& a);
  void onFloorGrid(const common::StationGrid& g);
  // Whether an image with this request id answers the capture in progress.
  bool wantsImage(int64_t request_id) const;
  // The record of the image taken now for the capture in progress (call after wantsImage).
  CaptureRecord captureRecord(int64_t utime) const;
  // The image was stored: the mission goes on.
  void captureStored();

  MappingOutputs step(int64_t now);

  const Mission& mission() const { return mission_; }
  const fusion::PoseEkf& ekf() const { return ekf_; }
  // The newest tracker fix the filter took.
  const std::optional<common::PoseWithCovariance>& lastFix() const { return last_fix_; }
  // The odometry-only estimate from the start pose; nullopt before the first odometry.
  std::optional<common::Pose2> odometryPose() const;
  const std::vector<common::Pose2>& stations() const { return stations_; }
  int legsPlanned() const { return static_cast<int>(stations_.size()); }
  const std::map<std::string, int64_t>& counters() const { return counters_; }
  std::string phaseName() const;

 private:
  enum class Phase { kNoLeg, kMapping, kLegDone, kTransfer, kAwaitingBase, kFinished };
  std::optional<common::OccupancyGrid> floorFor(int station) const;
  planner::FloorMap floorMap(const common::OccupancyGrid& grid) const;
  // Plans leg `leg` from station `station_pose` starting where the explorer stands; returns the
  // number of capture waypoints added.
  int planLeg(int leg, const common::Pose2& station_pose, const common::Polygon2& area,
              int64_t now);
  void markStoredCaptures(const std::vector<MissionWaypoint>& wps);
  void advanceLegs(int64_t now, MappingOutputs& out);
  bool requestDue(int64_t now);
  bool covered(const Eigen::Vector2d& q) const;

  MappingNodeParams p_;
  Mission mission_;
  fusion::PoseEkf ekf_;
  std::vector<CaptureRecord> stored_;
  std::optional<common::OccupancyGrid> floor_plan_;
  std::optional<common::StationGrid> grid_;  // the base's newest
  std::optional<common::BaseAnnouncement> base_;
  std::map<std::string, int64_t> counters_;
  // Odometry and fixes.
  std::optional<common::Pose2> first_odom_, latest_odom_;
  int64_t latest_odom_utime_ = 0;
  std::optional<int64_t> last_fix_utime_;
  std::optional<common::Pose2> last_fixed_pose_;
  std::optional<common::PoseWithCovariance> last_fix_;
  // Captures in progress: requests [first_request_, next_request_) ask for the same image.
  int64_t first_request_ = -1, next_request_ = 1;
  MissionOutputs pending_capture_;
  // Legs.
  Phase phase_ = Phase::kNoLeg;
  int leg_ = -1;
  int resumed_leg_ = -1;  // the first leg after a restart (resume_floor fills its grid in)
  int passes_ = 0;
  int64_t planned_grid_version_ = -1;
  int next_id_ = 0;
  std::vector<Eigen::Vector2d> covered_;  // capture positions planned so far
  std::vector<common::Pose2> stations_;   // of the legs planned
  common::BaseAnnouncement next_;         // the next station, once the base has said
  int64_t last_request_utime_ = 0;
  bool plan_changed_ = false;
};

}  // namespace tether::explorer_robot
