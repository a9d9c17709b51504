#pragma once
// The single-robot mission's EKF (explorer_robot::LocalizationWalk) fed by another localizer's
// fixes: the same filter, parameters, start, odometry and fix rules (fused when the localizer
// accepts it and the gate lets it in), but it drives nothing. The walk's robot drives on its
// own EKF, so a second localizer is compared on the same stops and images.

#include <cstdint>

#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "explorer_robot/localization_walk.h"
#include "fusion/pose_ekf.h"

namespace tether::experiments {

class FollowingWalkFilter {
 public:
  FollowingWalkFilter(const explorer_robot::LocalizationWalkParams& params,
                      const common::PoseWithCovariance& start);

  // As LocalizationWalk::addOdometry: the first sample starts the filter at the start pose.
  void addOdometry(int64_t utime, const common::Pose2& odom_pose);
  // A fix for the image taken at `utime`; what became of it, as the mission would say.
  explorer_robot::FixOutcome visualFix(int64_t utime, const common::PoseWithCovariance& fix,
                                       bool accepted);

  const fusion::PoseEkf& ekf() const { return ekf_; }

 private:
  explorer_robot::LocalizationWalkParams params_;
  common::PoseWithCovariance start_;
  fusion::PoseEkf ekf_;
};

}  // namespace tether::experiments
