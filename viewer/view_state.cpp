#include "viewer/view_state.h"

#include <cmath>
#include <utility>

#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/message_validation.h"
#include "common/occupancy_grid_lcm.h"

namespace tether::viewer {

namespace {

constexpr size_t kScanRing = 8;  // scans kept so that a lagging tracker finds its scan

struct ChannelEntry {
  Channel channel;
  const char* name;
};
constexpr ChannelEntry kChannels[] = {
    {Channel::kTruth, "TRUTH"},
    {Channel::kExplorerPose, "EXPLORER_POSE"},
    {Channel::kTracker, "TRACKER"},
    {Channel::kBaseLaser, "BASE_LASER"},
    {Channel::kPlan, "PLAN"},
    {Channel::kCapture, "CAPTURE"},
    {Channel::kStatus, "STATUS"},
    {Channel::kExplorerCamera, "EXPLORER_CAMERA"},
    {Channel::kBaseCamera, "BASE_CAMERA"},
    {Channel::kVisualFix, "VISUAL_FIX"},
    {Channel::kFloorMap, "FLOOR_MAP"},
};

bool finitePose(const tether::pose2_t& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

}  // namespace

std::optional<Channel> channelFromName(const std::string& name) {
  for (const auto& e : kChannels) {
    if (name == e.name) return e.channel;
  }
  return std::nullopt;
}

const char* channelName(Channel c) {
  for (const auto& e : kChannels) {
    if (e.channel == c) return e.name;
  }
  return "?";
}

void Track::add(const Eigen::Vector2d& p) {
  if (!p.allFinite()) return;
  if (!points_.empty() && (points_.back() - p).norm() < min_step_) return;
  if (points_.size() >= max_points_) {
    std::vector<Eigen::Vector2d> kept;
    kept.reserve(points_.size() / 2 + 1);
    for (size_t i = 0; i < points_.size(); i += 2) kept.push_back(points_[i]);
    points_ = std::move(kept);
  }
  points_.push_back(p);
}

double ViewState::sessionSeconds() const {
  if (first_utime_ < 0) return 0.0;
  return 1e-6 * static_cast<double>(latest_utime_ - first_utime_);
}

void ViewState::noteTime(int64_t utime) {
  if (first_utime_ < 0) {
    first_utime_ = latest_utime_ = utime;
    return;
  }
  if (utime > latest_utime_) latest_utime_ = utime;
  if (utime < first_utime_) first_utime_ = utime;
}

bool ViewState::reject(const char* channel, const std::string& why, std::string* error) {
  countBad(channel, why);
  if (error) *error = why;
  return false;
}

void ViewState::countBad(const std::string& channel, const std::string& error) {
  ++bad_[channel];
  last_error_ = channel + ": " + error;
}

void ViewState::setExternalBad(int64_t count, const std::string& last_error) {
  external_bad_ = count;
  external_last_error_ = last_error;
}

int64_t ViewState::badCount() const {
  int64_t n = external_bad_;
  for (const auto& kv : bad_) n += kv.second;
  return n;
}

void ViewState::reset() {
  // Counts survive: they describe the stream, not the session.
  auto messages = std::move(messages_);
  auto bad = std::move(bad_);
  const int64_t ignored = ignored_, external = external_bad_;
  std::string last = last_error_, external_last = external_last_error_;
  *this = ViewState();
  messages_ = std::move(messages);
  bad_ = std::move(bad);
  ignored_ = ignored;
  external_bad_ = external;
  last_error_ = std::move(last);
  external_last_error_ = std::move(external_last);
}

bool ViewState::apply(const tether::truth_t& m, std::string* error) {
  if (m.num_robots < 0 || m.names.size() != static_cast<size_t>(m.num_robots) ||
      m.poses.size() != static_cast<size_t>(m.num_robots)) {
    return reject("TRUTH", "num_robots disagrees with names/poses", error);
  }
  for (const auto& p : m.poses) {
    if (!finitePose(p)) return reject("TRUTH", "non-finite pose", error);
  }
  noteTime(m.utime);
  for (int i = 0; i < m.num_robots; ++i) {
    const common::Pose2 p = common::fromLcm(m.poses[i]);
    truth_[m.names[i]] = p;
    truth_tracks_[m.names[i]].add(p.translation());
  }
  return true;
}

bool ViewState::apply(const tether::pose_estimate_t& m, std::string* error) {
  if (auto err = common::validate(m)) return reject("EXPLORER_POSE", *err, error);
  noteTime(m.utime);
  explorer_pose_ = m;
  fused_track_.add({m.pose.x, m.pose.y});
  odometry_track_.add({m.odometry_pose.x, m.odometry_pose.y});
  return true;
}

bool ViewState::apply(const tether::tracker_t& m, std::string* error) {
  if (auto err = common::validate(m)) return reject("TRACKER", *err, error);
  noteTime(m.utime);
  tracker_ = m;
  if (m.valid) {
    last_valid_tracker_ = m;
    ++tracker_valid_;
  } else {
    ++tracker_invalid_[m.reason.empty() ? "unknown" : m.reason];
  }
  return true;
}

bool ViewState::apply(const tether::laser_scan_t& m, std::string* error) {
  if (auto err = common::validate(m)) return reject("BASE_LASER", *err, error);
  noteTime(m.utime);
  scans_.push_back(m);
  while (scans_.size() > kScanRing) scans_.pop_front();
  return true;
}

bool ViewState::apply(const tether::occupancy_grid_t& m, std::string* error) {
  try {
    floor_grid_ = common::stationGridFromLcm(m).grid;
  } catch (const std::invalid_argument& e) {
    return reject("FLOOR_MAP", e.what(), error);
  }
  noteTime(m.utime);
  return true;
}

bool ViewState::apply(const tether::plan_t& m, std::string* error) {
  if (m.num_legs < 0 || m.base_stations.size() != static_cast<size_t>(m.num_legs) ||
      m.num_waypoints < 0 || m.waypoints.size() != static_cast<size_t>(m.num_waypoints)) {
    return reject("PLAN", "num_legs/num_waypoints disagree with the arrays", error);
  }
  for (const auto& s : m.base_stations) {
    if (!finitePose(s)) return reject("PLAN", "non-finite base station", error);
  }
  for (const auto& w : m.waypoints) {
    if (!std::isfinite(w.x) || !std::isfinite(w.y)) {
      return reject("PLAN", "non-finite waypoint " + std::to_string(w.id), error);
    }
  }
  noteTime(m.utime);
  plan_ = m;
  return true;
}

bool ViewState::apply(const tether::capture_t& m, std::string* error) {
  if (!finitePose(m.fused_pose)) return reject("CAPTURE", "non-finite fused pose", error);
  noteTime(m.utime);
  captures_.push_back({m.capture_id, m.utime, common::fromLcm(m.fused_pose)});
  // Until the explorer's camera channel shows something, the capture's image stands in.
  if (!explorer_camera_ || explorer_camera_->from_capture) {
    std::string image_error;
    if (!applyImage(Channel::kExplorerCamera, m.image, &image_error)) {
      // Counted under the camera channel by applyImage; the capture itself is fine.
    } else {
      explorer_camera_->from_capture = true;
    }
  }
  return true;
}

bool ViewState::apply(const tether::status_t& m, std::string* error) {
  if (m.num_counters < 0 || m.counter_names.size() != static_cast<size_t>(m.num_counters) ||
      m.counter_values.size() != static_cast<size_t>(m.num_counters)) {
    return reject("STATUS", "num_counters disagrees with the arrays", error);
  }
  noteTime(m.utime);
  status_[m.process] = m;
  return true;
}

bool ViewState::apply(const tether::visual_fix_t& m, std::string* error) {
  if (auto err = common::validate(m)) return reject("VISUAL_FIX", *err, error);
  noteTime(m.utime);
  visual_fix_ = m;
  ++(m.accepted ? fix_accepted_ : fix_rejected_);
  return true;
}

bool ViewState::applyImage(Channel camera, const tether::image_t& m, std::string* error) {
  const char* name = channelName(camera);
  if (camera != Channel::kExplorerCamera && camera != Channel::kBaseCamera) {
    return reject(name, "not a camera channel", error);
  }
  if (auto err = common::validate(m)) return reject(name, *err, error);
  CameraFrame frame;
  try {
    frame.gray = common::decodeImage(m);
  } catch (const std::exception& e) {
    return reject(name, e.what(), error);
  }
  noteTime(m.utime);
  frame.utime = m.utime;
  frame.pan = m.pan;
  frame.fx = m.fx;
  frame.cx = m.cx;
  (camera == Channel::kExplorerCamera ? explorer_camera_ : base_camera_) = std::move(frame);
  return true;
}

const tether::laser_scan_t* ViewState::currentScan(bool* matches_tracker) const {
  if (matches_tracker) *matches_tracker = false;
  if (scans_.empty()) return nullptr;
  if (tracker_ && tracker_->method == tether::tracker_t::LASER) {
    for (auto it = scans_.rbegin(); it != scans_.rend(); ++it) {
      if (it->utime == tracker_->utime) {
        if (matches_tracker) *matches_tracker = true;
        return &*it;
      }
    }
  }
  return &scans_.back();
}

std::optional<BasePose> ViewState::basePose() const {
  if (last_valid_tracker_) {
    return BasePose{common::fromLcm(last_valid_tracker_->base_pose),
                    common::covFromArray(last_valid_tracker_->base_cov), "tracker"};
  }
  if (plan_ && plan_->num_legs > 0) {
    int leg = 0;
    const int done = plan_->waypoints_done;
    if (done >= 0 && done < plan_->num_waypoints)
      leg = plan_->waypoints[done].leg;
    else if (done >= plan_->num_waypoints && plan_->num_waypoints > 0)
      leg = plan_->waypoints.back().leg;
    if (leg < 0 || leg >= plan_->num_legs) leg = 0;
    return BasePose{common::fromLcm(plan_->base_stations[leg]), Eigen::Matrix3d::Zero(), "plan"};
  }
  auto it = truth_.find("base");
  if (it != truth_.end()) return BasePose{it->second, Eigen::Matrix3d::Zero(), "truth"};
  return std::nullopt;
}

}  // namespace tether::viewer
