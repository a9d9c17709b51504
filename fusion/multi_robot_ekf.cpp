#include "fusion/multi_robot_ekf.h"

#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::fusion {

using common::Pose2;

MultiRobotEkf::MultiRobotEkf(int num_robots, const OdometryNoise& noise, double gate_probability)
    : n_(num_robots), noise_(noise), gate_(gate_probability) {
  if (num_robots < 1) {
    throw std::invalid_argument("MultiRobotEkf: num_robots must be >= 1, got " +
                                std::to_string(num_robots));
  }
  x_ = Eigen::VectorXd::Zero(3 * n_);
  P_ = Eigen::MatrixXd::Identity(3 * n_, 3 * n_);
  counts_.resize(n_);
}

void MultiRobotEkf::checkIndex(int i, const char* what) const {
  if (i < 0 || i >= n_) {
    throw std::out_of_range(std::string("MultiRobotEkf::") + what + ": robot index " +
                            std::to_string(i) + " not in [0, " + std::to_string(n_) + ")");
  }
}

void MultiRobotEkf::setRobot(int i, const Pose2& pose, const Eigen::Matrix3d& cov) {
  checkIndex(i, "setRobot");
  x_.segment<3>(3 * i) = pose.vector();
  P_.block(3 * i, 0, 3, 3 * n_).setZero();
  P_.block(0, 3 * i, 3 * n_, 3).setZero();
  P_.block<3, 3>(3 * i, 3 * i) = cov;
}

Pose2 MultiRobotEkf::pose(int i) const {
  checkIndex(i, "pose");
  return Pose2(x_(3 * i), x_(3 * i + 1), x_(3 * i + 2));
}

void MultiRobotEkf::predict(int i, const Pose2& delta) {
  checkIndex(i, "predict");
  Eigen::Matrix3d F, G;
  const Pose2 p = pose(i).compose(delta, &F, &G);
  x_.segment<3>(3 * i) = p.vector();
  const int k = 3 * i;
  // Only row/column block i changes: P_ii = F P_ii F' + G Q G', P_ij = F P_ij.
  P_.block(k, 0, 3, 3 * n_) = F * P_.block(k, 0, 3, 3 * n_);
  P_.block(0, k, 3 * n_, 3) = P_.block(0, k, 3 * n_, 3) * F.transpose();
  P_.block<3, 3>(k, k) += G * noise_.incrementCovariance(delta) * G.transpose();
}

void MultiRobotEkf::wrap() {
  for (int i = 0; i < n_; ++i) x_(3 * i + 2) = common::wrapAngle(x_(3 * i + 2));
}

UpdateResult MultiRobotEkf::updateLandmark(int i, const RangeBearing& z, const Eigen::Matrix2d& R,
                                           const Eigen::Vector2d& landmark,
                                           const Eigen::Matrix2d& landmark_cov) {
  checkIndex(i, "updateLandmark");
  UpdateResult r;
  try {
    Eigen::Matrix<double, 2, 3> Jo;
    Eigen::Matrix2d Jp;
    const Eigen::Vector2d h = predictRangeBearing(pose(i), landmark, &Jo, &Jp);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 3 * n_);
    H.block<2, 3>(0, 3 * i) = Jo;
    const Eigen::Matrix2d Rt = R + Jp * landmark_cov * Jp.transpose();
    r = gatedUpdate(x_, P_, rangeBearingResidual(z, h), H, Rt, gate_);
  } catch (const std::domain_error&) {
    r.status = UpdateResult::Status::kInvalid;
  }
  wrap();
  counts_[i].add(r);
  return r;
}

UpdateResult MultiRobotEkf::updateRelative(int observer, int subject, const RangeBearing& z,
                                           const Eigen::Matrix2d& R) {
  checkIndex(observer, "updateRelative");
  checkIndex(subject, "updateRelative");
  UpdateResult r;
  if (observer == subject) {
    r.status = UpdateResult::Status::kInvalid;
    counts_[observer].add(r);
    return r;
  }
  try {
    Eigen::Matrix<double, 2, 3> Jo;
    Eigen::Matrix2d Jp;
    const Eigen::Vector2d h =
        predictRangeBearing(pose(observer), pose(subject).translation(), &Jo, &Jp);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 3 * n_);
    H.block<2, 3>(0, 3 * observer) = Jo;
    H.block<2, 2>(0, 3 * subject) = Jp;
    r = gatedUpdate(x_, P_, rangeBearingResidual(z, h), H, R, gate_);
  } catch (const std::domain_error&) {
    r.status = UpdateResult::Status::kInvalid;
  }
  wrap();
  counts_[observer].add(r);
  return r;
}

UpdateResult MultiRobotEkf::updatePose(int i, const common::PoseWithCovariance& z) {
  checkIndex(i, "updatePose");
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, 3 * n_);
  H.block<3, 3>(0, 3 * i).setIdentity();
  const UpdateResult r = gatedUpdate(x_, P_, common::poseError(z.pose, pose(i)), H, z.cov, gate_);
  wrap();
  counts_[i].add(r);
  return r;
}

GateCounts MultiRobotEkf::totalCounts() const {
  GateCounts c;
  for (const auto& k : counts_) c += k;
  return c;
}

}  // namespace tether::fusion
