#include "experiments/experiment_walk_filter.h"

#include "fusion/visual_fix_noise.h"

namespace tether::experiments {

FollowingWalkFilter::FollowingWalkFilter(const explorer_robot::LocalizationWalkParams& params,
                                         const common::PoseWithCovariance& start)
    : params_(params), start_(start), ekf_(params.ekf) {}

void FollowingWalkFilter::addOdometry(int64_t utime, const common::Pose2& odom_pose) {
  if (!ekf_.initialized()) {
    ekf_.initialize(utime, start_.pose, start_.cov, odom_pose);
  } else {
    ekf_.addOdometry(utime, odom_pose);
  }
}

explorer_robot::FixOutcome FollowingWalkFilter::visualFix(int64_t utime,
                                                          const common::PoseWithCovariance& fix,
                                                          bool accepted) {
  using explorer_robot::FixOutcome;
  if (!accepted) return FixOutcome::kRejectedByLocalizer;
  const fusion::UpdateResult r =
      ekf_.updatePose(utime, fusion::visualFixObservation(fix.pose, fix.cov, params_.fix_noise));
  using S = fusion::UpdateResult::Status;
  if (r.status == S::kAccepted) return FixOutcome::kUsed;
  if (r.status == S::kRejected) return FixOutcome::kGated;
  return FixOutcome::kInvalid;
}

}  // namespace tether::experiments
