#pragma once
// SE(2) poses with analytic Jacobians. A Pose2 maps points from its own (body) frame into the
// frame it is expressed in: p_world = R(theta) * p_body + t.

#include <Eigen/Core>

namespace tether::common {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // wrapped to (-pi, pi] by every operation below

  Pose2() = default;
  Pose2(double x_, double y_, double theta_);
  static Pose2 fromVector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
  Eigen::Vector3d vector() const { return {x, y, theta}; }
  Eigen::Vector2d translation() const { return {x, y}; }

  // this ⊕ b: b expressed in this pose's frame, brought to the outer frame.
  Pose2 compose(const Pose2& b, Eigen::Matrix3d* J_this = nullptr,
                Eigen::Matrix3d* J_b = nullptr) const;
  // this⁻¹.
  Pose2 inverse(Eigen::Matrix3d* J_this = nullptr) const;
  // this⁻¹ ⊕ b: b expressed in this pose's frame.
  Pose2 between(const Pose2& b, Eigen::Matrix3d* J_this = nullptr,
                Eigen::Matrix3d* J_b = nullptr) const;
  // A body-frame point in the outer frame.
  Eigen::Vector2d transformPoint(const Eigen::Vector2d& p,
                                 Eigen::Matrix<double, 2, 3>* J_this = nullptr,
                                 Eigen::Matrix2d* J_p = nullptr) const;
  // An outer-frame point in the body frame.
  Eigen::Vector2d inverseTransformPoint(const Eigen::Vector2d& p,
                                        Eigen::Matrix<double, 2, 3>* J_this = nullptr,
                                        Eigen::Matrix2d* J_p = nullptr) const;
};

// Pose difference a - b as a 3-vector with the angle wrapped; for errors and residuals.
Eigen::Vector3d poseError(const Pose2& a, const Pose2& b);

}  // namespace tether::common
