#include "base_robot/base_tracking.h"

#include <cmath>

#include "common/angle.h"

namespace tether::base_robot {

BaseTracking::BaseTracking(const common::PoseWithCovariance& start, const BaseTrackingParams& p)
    : p_(p), laser_(p.laser), ctrl_(p.drive), pose_(start) {}

const char* BaseTracking::stateName(State s) {
  switch (s) {
    case State::kTracking: return "tracking";
    case State::kLost: return "lost";
    case State::kRelocating: return "relocating";
    case State::kReestimating: return "reestimating";
  }
  return "unknown";
}

common::Pose2 BaseTracking::odometryEstimate() const {
  if (!odom_ || !odom_at_start_) return pose_at_start_;
  return pose_at_start_.compose(odom_at_start_->between(*odom_));
}

void BaseTracking::relocate(int station_index, const common::Pose2& station) {
  if (state_ == State::kRelocating || state_ == State::kReestimating) return;
  goal_ = station;
  goal_index_ = station_index;
  pose_at_start_ = pose_.pose;
  odom_at_start_ = odom_;
  at_goal_position_ = false;
  arrived_utime_ = 0;
  reestimates_.clear();
  state_ = State::kRelocating;
}

void BaseTracking::onOdometry(int64_t utime, const common::Pose2& odom) {
  odom_ = odom;
  if (!odom_at_start_) odom_at_start_ = odom;
  cmd_ = {};
  if (state_ != State::kRelocating) return;
  const common::Pose2 est = odometryEstimate();
  bool arrived = false;
  if (!at_goal_position_) {
    cmd_ = ctrl_.driveTo(est, goal_.x, goal_.y, &arrived);
    at_goal_position_ = arrived;
  } else {
    cmd_ = ctrl_.turnTo(est, goal_.theta, &arrived);
    if (arrived) {
      state_ = State::kReestimating;
      arrived_utime_ = utime;
      cmd_ = {};
    }
  }
}

void BaseTracking::onExplorerEstimate(int64_t, const common::PoseWithCovariance& e) { explorer_ = e; }

TrackingReport BaseTracking::onScan(int64_t utime, const tracker::LaserScan& scan) {
  TrackingReport r;
  r.utime = utime;
  r.base = pose_;
  if (state_ == State::kRelocating) {
    r.reason = "relocating";
    return r;
  }
  const bool following = last_target_ && (utime - last_detection_utime_) * 1e-6 < p_.lost_after_s;
  std::optional<tracker::LaserPrediction> prediction;
  if (state_ == State::kReestimating) {
    // The explorer stands still at its fused pose: predict it from the odometry-estimated base.
    if (explorer_) {
      const common::Pose2 guess = odometryEstimate();
      prediction = tracker::LaserPrediction{guess.inverseTransformPoint(explorer_->pose.translation()),
                                            p_.gate_radius};
    }
  } else if (following) {
    prediction = tracker::LaserPrediction{*last_target_, p_.gate_radius};
  }
  const tracker::TrackerResult res = laser_.detect(scan, prediction);
  if (!res) {
    r.reason = res.reason.empty() ? "no_target" : res.reason;
    ++rejections_[r.reason];
    if (state_ == State::kTracking && !following) state_ = State::kLost;
    if (state_ == State::kTracking && (utime - last_detection_utime_) * 1e-6 >= p_.lost_after_s)
      state_ = State::kLost;
    return r;
  }
  const tracker::TrackerDetection& d = *res.detection;
  last_target_ = d.target.translation();
  last_detection_utime_ = utime;

  if (state_ == State::kReestimating) {
    if ((utime - arrived_utime_) * 1e-6 < p_.settle_s || !explorer_) {
      r.reason = "relocating";
      return r;
    }
    reestimates_.push_back(common::baseFromExplorer(*explorer_, d.triplet, d.cov));
    if (static_cast<int>(reestimates_.size()) < p_.relocation_fixes) {
      r.reason = "relocating";
      return r;
    }
    // Average the re-estimates: the tracker noise shrinks, the explorer's uncertainty (common to
    // all of them) stays — so the covariance is that of one estimate minus the averaged part.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    const common::Pose2 ref = reestimates_.front().pose;
    for (const auto& e : reestimates_) mean += common::poseError(e.pose, ref);
    mean /= static_cast<double>(reestimates_.size());
    common::PoseWithCovariance single = common::baseFromExplorer(*explorer_, d.triplet, Eigen::Matrix3d::Zero());
    const Eigen::Matrix3d from_tracker = reestimates_.back().cov - single.cov;
    pose_.pose = common::Pose2(ref.x + mean.x(), ref.y + mean.y(), ref.theta + mean.z());
    pose_.cov = single.cov + from_tracker / static_cast<double>(reestimates_.size());
    station_ = goal_index_;
    ++relocations_;
    state_ = State::kTracking;
    r.base = pose_;
  }
  state_ = State::kTracking;
  r.valid = true;
  r.detection = d;
  r.explorer = common::explorerFromBase(pose_, d.triplet, d.cov);
  return r;
}

}  // namespace tether::base_robot
