#pragma once
// Everything the viewer knows about a session: the latest message of each channel, the tracks
// drawn so far and per-channel message and error counts. Fed with decoded messages; knows
// nothing of the bus. Message time (utime) only.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/occupancy_grid.h"
#include "common/pose2.h"
#include "tether/capture_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace tether::viewer {

// The channels the viewer reads (names without the session prefix).
enum class Channel {
  kTruth,
  kExplorerPose,
  kTracker,
  kBaseLaser,
  kPlan,
  kCapture,
  kStatus,
  kExplorerCamera,
  kBaseCamera,
  kVisualFix,
  kFloorMap,
};
// "TRUTH" -> kTruth, ...; nothing for a channel the viewer does not read.
std::optional<Channel> channelFromName(const std::string& name);
const char* channelName(Channel c);

// A polyline of positions, thinned so that a long session stays cheap to draw.
class Track {
 public:
  explicit Track(double min_step = 0.01, size_t max_points = 20000)
      : min_step_(min_step), max_points_(max_points) {}
  void add(const Eigen::Vector2d& p);
  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  bool empty() const { return points_.empty(); }

 private:
  double min_step_;    // m: a point closer than this to the previous one is skipped
  size_t max_points_;  // when full, every second point is dropped (the shape survives)
  std::vector<Eigen::Vector2d> points_;
};

struct CaptureMark {
  int64_t capture_id = 0;
  int64_t utime = 0;
  common::Pose2 pose;  // fused pose at the image
};

// A decoded camera image with the fields needed to draw on it.
struct CameraFrame {
  int64_t utime = 0;
  cv::Mat gray;               // 8-bit grey
  double pan = 0.0;           // rad, relative to the robot's heading
  double fx = 0.0, cx = 0.0;  // px
  bool from_capture = false;  // taken from a CAPTURE message (no live camera image yet)
};

// Where the base is believed to be, and where that belief comes from.
struct BasePose {
  common::Pose2 pose;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  std::string source;  // "tracker", "plan" (base station of the current leg) or "truth"
};

class ViewState {
 public:
  // Message time: the first and the latest utime applied (-1 before any message).
  int64_t firstUtime() const { return first_utime_; }
  int64_t latestUtime() const { return latest_utime_; }
  // Seconds of message time since the first message.
  double sessionSeconds() const;

  // Each returns false (and counts the message as invalid) when it holds values that cannot be
  // drawn, such as non-finite poses; `error` then says why.
  bool apply(const tether::truth_t& m, std::string* error = nullptr);
  bool apply(const tether::pose_estimate_t& m, std::string* error = nullptr);
  bool apply(const tether::tracker_t& m, std::string* error = nullptr);
  bool apply(const tether::laser_scan_t& m, std::string* error = nullptr);
  bool apply(const tether::plan_t& m, std::string* error = nullptr);
  bool apply(const tether::capture_t& m, std::string* error = nullptr);
  bool apply(const tether::status_t& m, std::string* error = nullptr);
  bool apply(const tether::visual_fix_t& m, std::string* error = nullptr);
  bool apply(const tether::occupancy_grid_t& m, std::string* error = nullptr);
  // EXPLORER_CAMERA or BASE_CAMERA; decodes the image (a bad payload is counted, not thrown).
  bool applyImage(Channel camera, const tether::image_t& m, std::string* error = nullptr);

  // A message that could not be decoded or was rejected before reaching apply().
  void countBad(const std::string& channel, const std::string& error);
  // Bad messages counted elsewhere (an LcmNode's decode and validation counts).
  void setExternalBad(int64_t count, const std::string& last_error);
  void countMessage(const std::string& channel) { ++messages_[channel]; }
  // Events on channels the viewer does not read.
  void countIgnored() { ++ignored_; }

  // Forgets the session (a restarted simulator starts message time again).
  void reset();

  // -- what was received --
  const std::map<std::string, common::Pose2>& truth() const { return truth_; }
  const std::map<std::string, Track>& truthTracks() const { return truth_tracks_; }
  const std::optional<tether::pose_estimate_t>& explorerPose() const { return explorer_pose_; }
  const Track& fusedTrack() const { return fused_track_; }
  const Track& odometryTrack() const { return odometry_track_; }
  const std::optional<tether::tracker_t>& tracker() const { return tracker_; }
  const std::optional<tether::tracker_t>& lastValidTracker() const { return last_valid_tracker_; }
  int64_t trackerValidCount() const { return tracker_valid_; }
  const std::map<std::string, int64_t>& trackerInvalidReasons() const { return tracker_invalid_; }
  const std::deque<tether::laser_scan_t>& scans() const { return scans_; }
  // The scan the latest tracker message used (same utime), else the latest scan, else null.
  const tether::laser_scan_t* currentScan(bool* matches_tracker = nullptr) const;
  const std::optional<tether::plan_t>& plan() const { return plan_; }
  // The base's floor grid (FLOOR_MAP), newest.
  const std::optional<common::OccupancyGrid>& floorGrid() const { return floor_grid_; }
  const std::vector<CaptureMark>& captures() const { return captures_; }
  const std::map<std::string, tether::status_t>& status() const { return status_; }
  const std::optional<CameraFrame>& explorerCamera() const { return explorer_camera_; }
  const std::optional<CameraFrame>& baseCamera() const { return base_camera_; }
  const std::optional<tether::visual_fix_t>& visualFix() const { return visual_fix_; }
  int64_t visualFixAccepted() const { return fix_accepted_; }
  int64_t visualFixRejected() const { return fix_rejected_; }

  // Best available base pose: the latest valid tracker message, else the plan's base station
  // for the current leg, else the TRUTH pose of "base".
  std::optional<BasePose> basePose() const;

  // -- counts --
  const std::map<std::string, int64_t>& messageCounts() const { return messages_; }
  const std::map<std::string, int64_t>& badCounts() const { return bad_; }
  int64_t badCount() const;  // this state's and the external ones
  int64_t ignoredCount() const { return ignored_; }
  const std::string& lastError() const {
    return last_error_.empty() ? external_last_error_ : last_error_;
  }

 private:
  void noteTime(int64_t utime);
  bool reject(const char* channel, const std::string& why, std::string* error);

  int64_t first_utime_ = -1, latest_utime_ = -1;
  std::map<std::string, common::Pose2> truth_;
  std::map<std::string, Track> truth_tracks_;
  std::optional<tether::pose_estimate_t> explorer_pose_;
  Track fused_track_, odometry_track_;
  std::optional<tether::tracker_t> tracker_, last_valid_tracker_;
  int64_t tracker_valid_ = 0;
  std::map<std::string, int64_t> tracker_invalid_;
  std::deque<tether::laser_scan_t> scans_;
  std::optional<tether::plan_t> plan_;
  std::optional<common::OccupancyGrid> floor_grid_;
  std::vector<CaptureMark> captures_;
  std::map<std::string, tether::status_t> status_;
  std::optional<CameraFrame> explorer_camera_, base_camera_;
  std::optional<tether::visual_fix_t> visual_fix_;
  int64_t fix_accepted_ = 0, fix_rejected_ = 0;
  std::map<std::string, int64_t> messages_, bad_;
  int64_t ignored_ = 0;
  int64_t external_bad_ = 0;
  std::string last_error_, external_last_error_;
};

}  // namespace tether::viewer
