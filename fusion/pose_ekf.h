#pragma once
// EKF on one robot's planar pose (x, y, theta), world frame.
//
// Prediction: from odometry poses (any odometry frame; only the increment between consecutive
// poses, in the robot frame, is used) with the noise of OdometryNoise.
// Updates (each Mahalanobis-gated, counted):
//   updatePose     an absolute pose with its full covariance (the tracker's eq. 1.1 pose, the base
//                  uncertainty included; a visual fix);
//   updateTarget   this robot measured range-bearing of a point at a known uncertain position
//                  (a landmark, or another robot's position);
//   updateSeenBy   a robot at a known uncertain pose measured range-bearing of this robot.
//
// Time: every observation is applied at its own utime. The filter keeps an odometry buffer (the
// odometry poses of the last `buffer_horizon_s`) and the observations applied in that window with
// the state after each. An observation older than the newest state rewinds to the state just
// before its utime, predicts with the odometry interpolated at its utime, applies it, then
// re-applies the later odometry and observations. An observation newer than the latest odometry
// is applied with the odometry held at its last value and re-applied, exactly interpolated, when
// the next odometry pose arrives. The result equals in-order processing. Observations older than
// the window are refused (kTooOld). Odometry itself must arrive in time order.
//
// Alongside, the filter keeps the pure-odometry estimate (same start, same noise model).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <vector>

#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "fusion/gated_update.h"
#include "fusion/odometry_noise.h"
#include "fusion/range_bearing.h"

namespace tether::fusion {

struct PoseEkfParams {
  OdometryNoise odometry;
  double gate_probability = 0.999;  // chi-square gate; <= 0 disables gating
  double buffer_horizon_s = 10.0;   // how far back (s) a late observation may still be applied
  // Gate lock-out recovery: after this many consecutive rejected observations the estimate is
  // taken to be lost and its covariance is multiplied by lost_inflation, so that consistent
  // observations are accepted again (a filter that has drifted beyond its covariance would
  // otherwise reject every correct observation for ever). 0 disables.
  int lost_after_rejections = 8;
  double lost_inflation = 10.0;
};

class PoseEkf {
 public:
  explicit PoseEkf(const PoseEkfParams& params = {});

  // Starts the filter at `utime` with a world pose and covariance; `odom_pose` is the odometry
  // pose at that time (the reference for the following increments). Clears all history.
  void initialize(int64_t utime, const common::Pose2& pose, const Eigen::Matrix3d& cov,
                  const common::Pose2& odom_pose);
  bool initialized() const { return initialized_; }

  // An odometry pose. Returns false (and counts it) if not newer than the previous one or if the
  // filter is not initialised.
  bool addOdometry(int64_t utime, const common::Pose2& odom_pose);

  UpdateResult updatePose(int64_t utime, const common::PoseWithCovariance& z);
  UpdateResult updateTarget(int64_t utime, const RangeBearing& z, const Eigen::Matrix2d& R,
                            const Eigen::Vector2d& target, const Eigen::Matrix2d& target_cov);
  UpdateResult updateSeenBy(int64_t utime, const RangeBearing& z, const Eigen::Matrix2d& R,
                            const common::PoseWithCovariance& observer);

  // The current estimate, at utime() (the latest odometry or observation time).
  const common::Pose2& pose() const { return head_.pose; }
  const Eigen::Matrix3d& covariance() const { return head_.cov; }
  common::PoseWithCovariance estimate() const { return {head_.pose, head_.cov}; }
  int64_t utime() const { return head_.utime; }
  // The pure-odometry estimate at the latest odometry time.
  common::PoseWithCovariance odometryOnly() const { return {odom_only_.pose, odom_only_.cov}; }

  // Counts over every observation given (re-applied ones counted once, by their latest outcome).
  GateCounts counts() const;
  int64_t rejectedOdometry() const { return rejected_odometry_; }
  // How often the covariance was inflated after a run of rejections (lock-out recovery).
  int64_t recoveries() const { return head_.recoveries; }
  const PoseEkfParams& params() const { return params_; }

 private:
  struct State {
    int64_t utime = 0;
    common::Pose2 pose;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    common::Pose2 odom;  // odometry pose at utime (interpolated, or held past the latest sample)
    int consecutive_rejections = 0;
    int64_t recoveries = 0;
  };
  struct OdomSample {
    int64_t utime;
    common::Pose2 pose;
  };
  enum class Kind { kPose, kTarget, kSeenBy };
  struct Observation {
    Kind kind;
    int64_t utime;
    Eigen::Vector3d z;      // pose, or [range bearing -]
    Eigen::Matrix3d z_cov;  // pose covariance, or R in the top-left 2x2
    common::Pose2 other;    // target position (x, y) or observer pose
    Eigen::Matrix3d other_cov;
  };
  struct Applied {
    Observation obs;
    UpdateResult result;
    State after;
  };

  UpdateResult addObservation(const Observation& obs);
  void predict(State& s, const common::Pose2& odom_to) const;
  void propagate(State& s, int64_t t) const;
  UpdateResult apply(State& s, const Observation& obs) const;
  void replayFrom(size_t index);
  void trim();
  int64_t latestOdomUtime() const { return odom_.empty() ? base_.utime : odom_.back().utime; }

  PoseEkfParams params_;
  Gate gate_;
  bool initialized_ = false;
  State base_;                   // the oldest state the filter can rewind to
  State head_;                   // the current state
  std::deque<Applied> applied_;  // observations after base_, in utime order
  std::deque<OdomSample> odom_;  // odometry samples after base_.utime, in utime order
  GateCounts trimmed_counts_;
  int64_t rejected_odometry_ = 0;
  struct {
    common::Pose2 pose, last_odom;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  } odom_only_;
};

// Interpolates between two odometry poses: a ⊕ (s · (a⁻¹ ⊕ b)), s in [0, 1].
common::Pose2 interpolatePose(const common::Pose2& a, const common::Pose2& b, double s);

}  // namespace tether::fusion
