#pragma once
// Joint EKF over N robot poses (state 3N: [x0 y0 th0 x1 y1 th1 ...], world frame), for
// cooperative localisation: each robot predicts with its own odometry; observations are
// range-bearing of a known landmark by one robot, or of one robot by another (relative), or an
// absolute pose of one robot. Cross-covariances are kept, so a relative observation corrects
// both robots consistently. Every update is Mahalanobis-gated and counted.
//
// Time: the caller applies events in utime order and predicts each robot involved in an
// observation to the observation time first (the robots' odometry is independent, so each robot
// can be at its own time between observations).

#include <Eigen/Core>
#include <vector>

#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "fusion/gated_update.h"
#include "fusion/odometry_noise.h"
#include "fusion/range_bearing.h"

namespace tether::fusion {

class MultiRobotEkf {
 public:
  MultiRobotEkf(int num_robots, const OdometryNoise& noise, double gate_probability = 0.999);

  int numRobots() const { return n_; }
  // Sets robot i's pose and covariance (cross-covariances with the others set to zero).
  void setRobot(int i, const common::Pose2& pose, const Eigen::Matrix3d& cov);

  // Robot i moved by `delta` (robot frame, from consecutive odometry poses: prev.between(cur)).
  void predict(int i, const common::Pose2& delta);

  // Robot i measured range-bearing of a landmark at a known uncertain position.
  UpdateResult updateLandmark(int i, const RangeBearing& z, const Eigen::Matrix2d& R,
                              const Eigen::Vector2d& landmark, const Eigen::Matrix2d& landmark_cov);
  // Robot `observer` measured range-bearing of robot `subject`.
  UpdateResult updateRelative(int observer, int subject, const RangeBearing& z,
                              const Eigen::Matrix2d& R);
  // An absolute pose of robot i with its covariance.
  UpdateResult updatePose(int i, const common::PoseWithCovariance& z);

  common::Pose2 pose(int i) const;
  Eigen::Matrix3d covariance(int i) const { return P_.block<3, 3>(3 * i, 3 * i); }
  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& jointCovariance() const { return P_; }
  // Counts per observing robot (landmark and relative updates) and over all.
  const GateCounts& counts(int i) const { return counts_[i]; }
  GateCounts totalCounts() const;

 private:
  void checkIndex(int i, const char* what) const;
  void wrap();

  int n_;
  OdometryNoise noise_;
  Gate gate_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  std::vector<GateCounts> counts_;
};

}  // namespace tether::fusion
