#include "base_robot/base_tracker_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tether::base_robot {

using common::Pose2;
using common::PoseWithCovariance;

common::ControllerParams relocationDrive() {
  common::ControllerParams c;
  c.v_max = 0.3;
  c.omega_max = 0.8;
  c.position_tol = 0.03;
  c.heading_tol = common::deg2rad(2.0);
  return c;
}

TrackerMode trackerModeFromName(const std::string& name) {
  if (name == "laser") return TrackerMode::kLaser;
  if (name == "helix") return TrackerMode::kHelix;
  if (name == "both") return TrackerMode::kBoth;
  throw std::invalid_argument("tracker mode '" + name + "': expected laser, helix or both");
}

BaseTrackerNode::BaseTrackerNode(const BaseNodeParams& p)
    : p_(p), laser_(p.laser), base_(p.start), station_(p.station), floor_(p.grid), drive_(p.drive) {
  if (!p_.site.empty() && (p_.station < 0 || p_.station >= static_cast<int>(p_.site.size()))) {
    throw std::invalid_argument("BaseTrackerNode: start station " + std::to_string(p_.station) +
                                " is not one of the site's " + std::to_string(p_.site.size()));
  }
  if (p_.grid_every < 1) throw std::invalid_argument("BaseTrackerNode: grid_every must be >= 1");
  visited_.push_back(p_.start.pose);
  if (p_.helix_calibration) {
    helix_.emplace(p_.helix, *p_.helix_calibration);
  } else if (p_.mode != TrackerMode::kLaser) {
    throw std::invalid_argument(
        "BaseTrackerNode: tracker mode helix or both needs a helix "
        "calibration table");
  }
}

void BaseTrackerNode::setState(BaseState s) {
  if (s != state_) state_changed_ = announce_now_ = true;
  state_ = s;
}

bool BaseTrackerNode::takeStateChanged() {
  const bool c = state_changed_;
  state_changed_ = false;
  return c;
}

std::string BaseTrackerNode::detail() const {
  std::ostringstream o;
  o << "station=" << station_;
  if (state_ == BaseState::kRelocating || state_ == BaseState::kAwaitingFix) {
    o << " goal=" << goal_station_;
  }
  o.precision(4);
  o << " base=" << base_.pose.x << "," << base_.pose.y << "," << base_.pose.theta;
  return o.str();
}

std::optional<tracker::LaserPrediction> BaseTrackerNode::prediction() const {
  tracker::LaserPrediction pred;
  pred.gate_radius = p_.gate_radius;
  // The explorer's own estimate, when newer than our last detection, else the last detection.
  if (explorer_pose_ && explorer_pose_utime_ > last_detection_utime_) {
    pred.position = base_.pose.inverseTransformPoint(explorer_pose_->pose.translation());
    // Base uncertainty widens the gate (heading error moves far targets most).
    const double rho = pred.position.norm();
    const double s_pos =
        std::sqrt(std::max(0.0, base_.cov(0, 0) + base_.cov(1, 1)) +
                  std::max(0.0, explorer_pose_->cov(0, 0) + explorer_pose_->cov(1, 1)));
    const double s_th = std::sqrt(std::max(0.0, base_.cov(2, 2)));
    pred.gate_radius = p_.gate_radius + 3.0 * (s_pos + rho * s_th);
    return pred;
  }
  if (misses_ < p_.lost_after) {
    pred.position = last_target_;
    pred.gate_radius = p_.gate_radius * (1.0 + 0.5 * misses_);
    return pred;
  }
  return std::nullopt;
}

TrackerReport BaseTrackerNode::onLaserScan(int64_t utime, const tracker::LaserScan& scan) {
  TrackerReport r;
  r.utime = utime;
  r.base = base_;
  ++counters_["scans"];
  if (state_ == BaseState::kRelocating) {
    r.reason = "relocating";
    return r;
  }
  auto pred = prediction();
  tracker::TrackerResult res = laser_.detect(scan, pred);
  if (!res && pred) {
    // Gated search failed: the whole scan, so a lost target is found again at once.
    res = laser_.detect(scan);
  }
  if (!res) {
    ++misses_;
    r.reason = res.reason;
    ++counters_["rejected_scan_" + res.reason];
    lostCheck();
    return r;
  }
  misses_ = 0;
  // The laser has the target again: in laser mode the helix fallback stops.
  if (p_.mode == TrackerMode::kLaser) helix_misses_ = 1 << 20;
  accept(utime, *res.detection, &r);
  // The fix holds when the target's beams were taken, not when the scan began.
  r.utime = utime + static_cast<int64_t>(std::llround(1e6 * res.detection->time_offset));
  return r;
}

void BaseTrackerNode::accept(int64_t utime, const tracker::TrackerDetection& d, TrackerReport* r) {
  last_detection_utime_ = utime;
  last_target_ = d.target.translation();
  ever_detected_ = true;
  images_since_detection_ = 0;
  ++counters_["detections"];
  if (state_ == BaseState::kAwaitingFix) {
    fix_.push_back(d);
    if (static_cast<int>(fix_.size()) >= p_.fix_scans && explorer_pose_) finishFix();
    // Until the fix the base pose is dead-reckoned: report the detection with it.
  } else {
    setState(BaseState::kTracking);
  }
  r->valid = true;
  r->detection = d;
  r->base = base_;
  r->explorer = common::explorerFromBase(base_, d.triplet, d.cov);
}

void BaseTrackerNode::lostCheck() {
  if (state_ != BaseState::kTracking) return;
  const bool laser_lost = !laserActive() || misses_ >= p_.lost_after;
  const bool helix_lost = !helix_ || helix_misses_ >= p_.lost_after;
  if (laser_lost && helix_lost) setState(BaseState::kLost);
}

bool BaseTrackerNode::helixActive() const {
  if (!helix_ || state_ == BaseState::kRelocating) return false;
  if (p_.mode != TrackerMode::kLaser) return true;
  // Laser mode: only once the laser has failed on lost_after scans in a row (not at start-up,
  // before it has seen any scan).
  const auto scans = counters_.find("scans");
  return misses_ >= p_.lost_after && scans != counters_.end() && scans->second >= p_.lost_after;
}

std::optional<CameraRequest> BaseTrackerNode::cameraRequest(int64_t utime) {
  if (!helixActive()) {
    pending_request_ = -1;
    return std::nullopt;
  }
  const auto us = [](double s) { return static_cast<int64_t>(std::llround(s * 1e6)); };
  if (pending_request_ >= 0) {
    if (utime - pending_utime_ < us(p_.camera_timeout)) return std::nullopt;
    ++counters_["camera_requests_unanswered"];
    pending_request_ = -1;
  }
  if (utime - last_request_utime_ < us(p_.camera_period)) return std::nullopt;
  CameraRequest q;
  q.utime = utime;
  q.request_id = ++request_counter_;
  // Point the camera at the predicted explorer: its own estimate when newer than our last
  // detection, else that detection; with neither, sweep the pan head round.
  std::optional<Eigen::Vector2d> at;
  if (explorer_pose_ && explorer_pose_utime_ > last_detection_utime_) {
    at = base_.pose.inverseTransformPoint(explorer_pose_->pose.translation());
  } else if (ever_detected_ && images_since_detection_ < p_.lost_after) {
    at = last_target_;
  }
  if (at && at->norm() > 1e-6) {
    q.pan = std::atan2(at->y(), at->x());
  } else {
    q.pan = search_pan_;
    search_pan_ = common::wrapAngle(search_pan_ + p_.search_pan_step);
  }
  pending_request_ = q.request_id;
  pending_utime_ = utime;
  last_request_utime_ = utime;
  ++counters_["camera_requests"];
  return q;
}

std::optional<TrackerReport> BaseTrackerNode::onCameraImage(int64_t utime, const cv::Mat& gray,
                                                            const common::CameraIntrinsics& k,
                                                            double pan, int64_t request_id) {
  if (request_id >= 0 && request_id == pending_request_) pending_request_ = -1;
  if (!helixActive()) {
    ++counters_["images_unused"];
    return std::nullopt;
  }
  ++counters_["images"];
  TrackerReport r;
  r.utime = utime;
  r.method = TrackerMethod::kHelix;
  r.base = base_;
  const tracker::TrackerResult res = helix_->detect(gray, k, pan);
  if (!res) {
    ++helix_misses_;
    ++images_since_detection_;
    r.reason = res.reason;
    ++counters_["rejected_image_" + res.reason];
    lostCheck();
    return r;
  }
  helix_misses_ = 0;
  ++counters_["helix_detections"];
  accept(utime, *res.detection, &r);
  // The fix holds when the target's beams were taken, not when the scan began.
  r.utime = utime + static_cast<int64_t>(std::llround(1e6 * res.detection->time_offset));
  return r;
}

void BaseTrackerNode::finishFix() {
  // Average the triplets of the still explorer (independent scan noise).
  const tracker::TrackerDetection mean = tracker::averageDetections(fix_);
  base_ = common::baseFromExplorer(*explorer_pose_, mean.triplet, mean.cov);
  station_ = goal_station_;
  goal_station_ = -1;
  fix_.clear();
  visited_.push_back(base_.pose);
  next_.reset();
  scans_at_station_ = 0;
  last_grid_changes_ = -1;  // the new station's first grid goes out as soon as it is ready
  ++counters_["relocations"];
  setState(BaseState::kTracking);
}

std::optional<DriveCommand> BaseTrackerNode::onOdometry(int64_t utime, const Pose2& odom) {
  ++counters_["odometry"];
  if (state_ != BaseState::kRelocating) {
    odom_last_ = odom;
    return std::nullopt;
  }
  if (!have_odom_start_) {
    have_odom_start_ = true;
    odom_start_ = odom;
    odom_last_ = odom;
    base_at_start_ = base_;
    driven_ = turned_ = 0.0;
  }
  const Pose2 step = odom_last_.between(odom);
  driven_ += step.translation().norm();
  turned_ += std::abs(step.theta);
  odom_last_ = odom;
  // Dead-reckoned world pose: the start pose moved by the odometry since.
  base_.pose = base_at_start_.pose.compose(odom_start_.between(odom));
  const double sp = p_.odom_sigma_per_m * driven_;
  const double sh = p_.odom_heading_sigma_per_m * driven_ + p_.odom_heading_sigma_per_rad * turned_;
  base_.cov = base_at_start_.cov;
  base_.cov(0, 0) += sp * sp;
  base_.cov(1, 1) += sp * sp;
  base_.cov(2, 2) += sh * sh;

  DriveCommand cmd;
  cmd.utime = utime;
  bool arrived = false;
  common::VelocityCommand c = drive_.driveTo(base_.pose, goal_.x, goal_.y, &arrived);
  if (arrived) c = drive_.turnTo(base_.pose, goal_.theta, &arrived);
  cmd.v = c.v;
  cmd.omega = c.omega;
  if (arrived) {
    cmd.stop = true;
    have_odom_start_ = false;
    fix_.clear();
    setState(BaseState::kAwaitingFix);
  }
  return cmd;
}

void BaseTrackerNode::onExplorerPose(int64_t utime, const PoseWithCovariance& pose) {
  explorer_pose_ = pose;
  explorer_pose_utime_ = utime;
  ++counters_["explorer_poses"];
  if (state_ == BaseState::kAwaitingFix && static_cast<int>(fix_.size()) >= p_.fix_scans) {
    finishFix();
  }
}

void BaseTrackerNode::mapFloor(int64_t utime, const tracker::LaserScan& scan) {
  if (state_ != BaseState::kTracking || utime - last_detection_utime_ > 300000) return;
  if (++tracked_scans_ % p_.grid_every != 0) return;
  occupancy::ScanRays rays;
  rays.ranges = scan.ranges;
  rays.angles = scan.angles;
  rays.range_min = scan.range_min;
  rays.range_max = scan.range_max;
  floor_.addScan(base_.pose, rays, {base_.pose.transformPoint(last_target_)});
  ++scans_at_station_;
  ++counters_["floor_scans"];
}

std::optional<common::StationGrid> BaseTrackerNode::floorGrid(int64_t utime) {
  if (scans_at_station_ < p_.grid_min_scans) return std::nullopt;
  const double since = (utime - last_grid_utime_) * 1e-6;
  // Noise flips a few cells at obstacle edges all the time: only a real change is news.
  const bool changed =
      last_grid_changes_ < 0 || floor_.changes() - last_grid_changes_ >= p_.grid_min_change;
  if (!(changed && since >= p_.grid_period) && since < p_.grid_refresh) return std::nullopt;
  last_grid_utime_ = utime;
  last_grid_changes_ = floor_.changes();
  ++counters_["floor_grids"];
  return common::StationGrid{utime, station_, base_.pose, floor_.version(), floor_.grid()};
}

void BaseTrackerNode::decideNextStation() {
  common::BaseAnnouncement next;
  if (!p_.site.empty()) {
    const int k = station_ + 1;
    if (k < static_cast<int>(p_.site.size())) {
      next.next_station = k;
      next.next_pose = p_.site[k].pose;
      next.next_area = p_.site[k].area;
    } else {
      next.next_station = common::BaseAnnouncement::kNoMore;
    }
  } else if (const auto c =
                 planner::chooseNextStation(floor_.grid(), visited_, p_.station_choice)) {
    next.next_station = station_ + 1;
    next.next_pose = c->pose;
    ++counters_["stations_chosen"];
  } else {
    next.next_station = common::BaseAnnouncement::kNoMore;
  }
  next_ = next;
  announce_now_ = true;
}

bool BaseTrackerNode::onExplorerRequest(const common::ExplorerRequest& r) {
  using Kind = common::ExplorerRequest::Kind;
  if (state_ == BaseState::kRelocating || state_ == BaseState::kAwaitingFix) return false;
  if (r.kind == Kind::kLegDone) {
    if (r.station == station_ && !next_) decideNextStation();
    return false;
  }
  if (r.station == station_) return false;  // already there: the announcement answers
  if (!p_.site.empty() && r.station >= static_cast<int>(p_.site.size())) {
    ++counters_["rejected_request_no_station"];
    return false;
  }
  goal_ = r.pose;
  goal_station_ = r.station;
  have_odom_start_ = false;
  fix_.clear();
  setState(BaseState::kRelocating);
  return true;
}

common::BaseAnnouncement BaseTrackerNode::currentAnnouncement(int64_t utime) const {
  common::BaseAnnouncement a;
  if (next_) a = *next_;
  a.utime = utime;
  a.state = state_;
  const bool moving = state_ == BaseState::kRelocating || state_ == BaseState::kAwaitingFix;
  a.station = moving ? goal_station_ : station_;
  a.pose = base_.pose;
  const int k = a.station;
  if (!p_.site.empty() && k >= 0 && k < static_cast<int>(p_.site.size())) a.area = p_.site[k].area;
  if (moving) a.next_station = common::BaseAnnouncement::kNextUnknown;
  return a;
}

std::optional<common::BaseAnnouncement> BaseTrackerNode::announcement(int64_t utime) {
  if (!announce_now_ && (utime - last_announce_utime_) * 1e-6 < p_.announce_period) {
    return std::nullopt;
  }
  announce_now_ = false;
  last_announce_utime_ = utime;
  return currentAnnouncement(utime);
}

}  // namespace tether::base_robot
