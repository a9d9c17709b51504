#include "fusion/pose_ekf.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "common/angle.h"

namespace tether::fusion {

using common::Pose2;

Pose2 interpolatePose(const Pose2& a, const Pose2& b, double s) {
  const Pose2 d = a.between(b);
  return a.compose(Pose2(s * d.x, s * d.y, s * d.theta));
}

PoseEkf::PoseEkf(const PoseEkfParams& params) : params_(params), gate_(params.gate_probability) {}

void PoseEkf::initialize(int64_t utime, const Pose2& pose, const Eigen::Matrix3d& cov,
                         const Pose2& odom_pose) {
  base_ = State{utime, pose, cov, odom_pose, 0, 0};
  head_ = base_;
  applied_.clear();
  odom_.clear();
  trimmed_counts_ = GateCounts{};
  odom_only_.pose = pose;
  odom_only_.cov = cov;
  odom_only_.last_odom = odom_pose;
  initialized_ = true;
}

void PoseEkf::predict(State& s, const Pose2& odom_to) const {
  const Pose2 delta = s.odom.between(odom_to);
  Eigen::Matrix3d F, G;
  s.pose = s.pose.compose(delta, &F, &G);
  s.cov =
      F * s.cov * F.transpose() + G * params_.odometry.incrementCovariance(delta) * G.transpose();
  s.odom = odom_to;
}

void PoseEkf::propagate(State& s, int64_t t) const {
  if (t <= s.utime) return;
  // Samples in (s.utime, t].
  auto it = std::upper_bound(odom_.begin(), odom_.end(), s.utime,
                             [](int64_t u, const OdomSample& o) { return u < o.utime; });
  for (; it != odom_.end() && it->utime <= t; ++it) {
    predict(s, it->pose);
    s.utime = it->utime;
  }
  if (s.utime < t) {
    if (it != odom_.end()) {
      // t lies between s.utime and the next sample: interpolate.
      const double frac = double(t - s.utime) / double(it->utime - s.utime);
      predict(s, interpolatePose(s.odom, it->pose, frac));
    }
    // Otherwise past the latest odometry: hold (re-done when the next sample arrives).
    s.utime = t;
  }
}

UpdateResult PoseEkf::apply(State& s, const Observation& o) const {
  Eigen::VectorXd x = s.pose.vector();
  Eigen::MatrixXd P = s.cov;
  UpdateResult r;
  try {
    if (o.kind == Kind::kPose) {
      const Eigen::Vector3d nu = common::poseError(Pose2::fromVector(o.z), s.pose);
      r = gatedUpdate(x, P, nu, Eigen::Matrix3d::Identity(), o.z_cov, gate_);
    } else if (o.kind == Kind::kTarget) {
      Eigen::Matrix<double, 2, 3> Jo;
      Eigen::Matrix2d Jp;
      const Eigen::Vector2d h = predictRangeBearing(s.pose, o.other.translation(), &Jo, &Jp);
      const Eigen::Vector2d nu = rangeBearingResidual({o.z.x(), o.z.y()}, h);
      const Eigen::Matrix2d R =
          o.z_cov.topLeftCorner<2, 2>() + Jp * o.other_cov.topLeftCorner<2, 2>() * Jp.transpose();
      r = gatedUpdate(x, P, nu, Jo, R, gate_);
    } else {
      Eigen::Matrix<double, 2, 3> Jo;
      Eigen::Matrix2d Jp;
      const Eigen::Vector2d h = predictRangeBearing(o.other, s.pose.translation(), &Jo, &Jp);
      const Eigen::Vector2d nu = rangeBearingResidual({o.z.x(), o.z.y()}, h);
      Eigen::Matrix<double, 2, 3> H = Eigen::Matrix<double, 2, 3>::Zero();
      H.leftCols<2>() = Jp;
      const Eigen::Matrix2d R = o.z_cov.topLeftCorner<2, 2>() + Jo * o.other_cov * Jo.transpose();
      r = gatedUpdate(x, P, nu, H, R, gate_);
    }
  } catch (const std::domain_error&) {
    r.status = UpdateResult::Status::kInvalid;
  }
  if (r.accepted()) {
    s.pose = Pose2(x(0), x(1), x(2));
    s.cov = P;
    s.consecutive_rejections = 0;
  } else if (r.status == UpdateResult::Status::kRejected && params_.lost_after_rejections > 0 &&
             ++s.consecutive_rejections >= params_.lost_after_rejections) {
    s.cov *= params_.lost_inflation;
    s.consecutive_rejections = 0;
    ++s.recoveries;
  }
  return r;
}

bool PoseEkf::addOdometry(int64_t utime, const Pose2& odom_pose) {
  if (!initialized_ || utime <= latestOdomUtime() || (odom_.empty() && utime <= base_.utime)) {
    ++rejected_odometry_;
    return false;
  }
  const int64_t previous = latestOdomUtime();
  odom_.push_back({utime, odom_pose});
  // Pure odometry.
  {
    const Pose2 delta = odom_only_.last_odom.between(odom_pose);
    Eigen::Matrix3d F, G;
    odom_only_.pose = odom_only_.pose.compose(delta, &F, &G);
    odom_only_.cov = F * odom_only_.cov * F.transpose() +
                     G * params_.odometry.incrementCovariance(delta) * G.transpose();
    odom_only_.last_odom = odom_pose;
  }
  // Observations applied past the previous sample used held odometry: re-apply them now.
  const auto first_late =
      std::upper_bound(applied_.begin(), applied_.end(), previous,
                       [](int64_t u, const Applied& a) { return u < a.obs.utime; });
  if (first_late != applied_.end()) {
    replayFrom(static_cast<size_t>(first_late - applied_.begin()));
  } else {
    propagate(head_, utime);
  }
  trim();
  return true;
}

void PoseEkf::replayFrom(size_t index) {
  State s = index == 0 ? base_ : applied_[index - 1].after;
  for (size_t k = index; k < applied_.size(); ++k) {
    propagate(s, applied_[k].obs.utime);
    applied_[k].result = apply(s, applied_[k].obs);
    applied_[k].after = s;
  }
  propagate(s, latestOdomUtime());
  head_ = s;
}

UpdateResult PoseEkf::addObservation(const Observation& obs) {
  UpdateResult r;
  if (!initialized_) {
    r.status = UpdateResult::Status::kNotInitialized;
    trimmed_counts_.add(r);
    return r;
  }
  if (obs.utime < base_.utime) {
    r.status = UpdateResult::Status::kTooOld;
    trimmed_counts_.add(r);
    return r;
  }
  // After every observation with the same or an earlier utime.
  const auto pos = std::upper_bound(applied_.begin(), applied_.end(), obs.utime,
                                    [](int64_t u, const Applied& a) { return u < a.obs.utime; });
  const size_t index = static_cast<size_t>(pos - applied_.begin());
  applied_.insert(pos, Applied{obs, {}, {}});
  if (index + 1 == applied_.size() && obs.utime >= head_.utime) {
    // The common in-order case: no rewinding.
    State s = head_;
    propagate(s, obs.utime);
    applied_.back().result = apply(s, obs);
    applied_.back().after = s;
    head_ = s;
  } else {
    replayFrom(index);
  }
  const UpdateResult result = applied_[index].result;
  trim();
  return result;
}

void PoseEkf::trim() {
  const int64_t newest = std::max(latestOdomUtime(), head_.utime);
  const int64_t horizon = static_cast<int64_t>(params_.buffer_horizon_s * 1e6);
  while (!applied_.empty() && applied_.front().obs.utime < newest - horizon) {
    trimmed_counts_.add(applied_.front().result);
    base_ = applied_.front().after;
    applied_.pop_front();
  }
  // Between base_ and the first kept observation there is only odometry: move base_ forward to
  // the start of the window so that the odometry buffer stays short.
  int64_t target = newest - horizon;
  if (!applied_.empty()) target = std::min(target, applied_.front().obs.utime);
  // Only to an odometry sample time, so that a replay repeats the head's steps exactly.
  auto it = std::upper_bound(odom_.begin(), odom_.end(), target,
                             [](int64_t u, const OdomSample& o) { return u < o.utime; });
  if (it != odom_.begin() && std::prev(it)->utime > base_.utime) {
    propagate(base_, std::prev(it)->utime);
  }
  while (!odom_.empty() && odom_.front().utime <= base_.utime) odom_.pop_front();
}

GateCounts PoseEkf::counts() const {
  GateCounts c = trimmed_counts_;
  for (const auto& a : applied_) c.add(a.result);
  return c;
}

UpdateResult PoseEkf::updatePose(int64_t utime, const common::PoseWithCovariance& z) {
  Observation o{Kind::kPose, utime, z.pose.vector(), z.cov, {}, Eigen::Matrix3d::Zero()};
  return addObservation(o);
}

UpdateResult PoseEkf::updateTarget(int64_t utime, const RangeBearing& z, const Eigen::Matrix2d& R,
                                   const Eigen::Vector2d& target,
                                   const Eigen::Matrix2d& target_cov) {
  Observation o{Kind::kTarget,
                utime,
                {z.range, z.bearing, 0.0},
                Eigen::Matrix3d::Zero(),
                Pose2(target.x(), target.y(), 0.0),
                Eigen::Matrix3d::Zero()};
  o.z_cov.topLeftCorner<2, 2>() = R;
  o.other_cov.topLeftCorner<2, 2>() = target_cov;
  return addObservation(o);
}

UpdateResult PoseEkf::updateSeenBy(int64_t utime, const RangeBearing& z, const Eigen::Matrix2d& R,
                                   const common::PoseWithCovariance& observer) {
  Observation o{Kind::kSeenBy,           utime,         {z.range, z.bearing, 0.0},
                Eigen::Matrix3d::Zero(), observer.pose, observer.cov};
  o.z_cov.topLeftCorner<2, 2>() = R;
  return addObservation(o);
}

}  // namespace tether::fusion
