#pragma once
// The session directory's record of captures: DIR/captures/NNNNNN.png plus DIR/captures/index.csv,
// one line per capture. Each image is written to a temporary file and renamed, then its index
// line is appended and flushed to disk, so a process that dies loses at most the capture in
// progress and never leaves a half-written image or line behind. Opening an existing directory
// resumes it: captures already indexed are known and are not taken again. When the disk is full
// (or keeps less than the reserve asked for) a capture is refused whole with StorageFull: no
// image, no index line, the index as it was.
//
// index.csv columns (header line first):
//   capture_id,utime,leg,waypoint_id,heading_id,file,x,y,theta,
//   cov_xx,cov_xy,cov_xt,cov_yy,cov_yt,cov_tt,odom_x,odom_y,odom_theta,
//   tracker_valid,tracker_x,tracker_y,tracker_theta
// x, y, theta is the fused (tracker-corrected) pose, the one to learn from; file is relative to
// DIR/captures.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/pose2.h"

namespace tether::explorer_robot {

struct CaptureRecord {
  int64_t capture_id = 0;
  int64_t utime = 0;
  int leg = 0;
  int waypoint_id = 0;
  int heading_id = 0;
  std::string file;  // relative to DIR/captures
  common::Pose2 fused;
  Eigen::Matrix3d fused_cov = Eigen::Matrix3d::Zero();
  common::Pose2 odometry;
  bool tracker_valid = false;
  common::Pose2 tracker;
};

// The session directory's filesystem has no room for a capture: stop, free space, resume.
struct StorageFull : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CaptureStore {
 public:
  // Creates DIR/captures if needed and reads an existing index. Throws std::runtime_error
  // naming the file and line if the index is malformed. `reserve_bytes`: a capture is refused
  // (StorageFull) when it would leave less than this free on the filesystem, so that the logs
  // and reports written beside it still fit.
  explicit CaptureStore(const std::string& session_dir, uint64_t reserve_bytes = 0);

  bool has(int waypoint_id, int heading_id) const {
    return done_.count({waypoint_id, heading_id}) > 0;
  }
  int64_t nextCaptureId() const { return next_id_; }
  std::size_t size() const { return records_.size(); }
  const std::vector<CaptureRecord>& records() const { return records_; }
  const std::string& indexPath() const { return index_path_; }

  // Writes the image (PNG) and its index line; fills capture_id and file. Throws StorageFull
  // when the filesystem is full (nothing of the capture is left behind), std::runtime_error on
  // other I/O errors.
  CaptureRecord append(CaptureRecord record, const cv::Mat& image);

  static std::string header();
  static std::string formatLine(const CaptureRecord& r);
  // Parses one index line; throws std::invalid_argument saying what is wrong.
  static CaptureRecord parseLine(const std::string& line);

 private:
  uint64_t reserve_bytes_ = 0;
  std::string captures_dir_;
  std::string index_path_;
  std::vector<CaptureRecord> records_;
  std::set<std::pair<int, int>> done_;
  int64_t next_id_ = 0;
};

}  // namespace tether::explorer_robot
