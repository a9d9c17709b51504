#include "fusion/odometry_noise.h"

#include <cmath>

namespace tether::fusion {

Eigen::Matrix3d OdometryNoise::incrementCovariance(const common::Pose2& delta) const {
  const double d = std::hypot(delta.x, delta.y);
  const double r = std::fabs(delta.theta);
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = forward_per_m * d + forward_per_rad * r + floor_variance;
  q(1, 1) = lateral_per_m * d + floor_variance;
  q(2, 2) = heading_per_m * d + heading_per_rad * r + floor_variance;
  return q;
}

OdometryNoise scaled(const OdometryNoise& n, double f) {
  OdometryNoise s = n;
  s.forward_per_m *= f;
  s.lateral_per_m *= f;
  s.forward_per_rad *= f;
  s.heading_per_m *= f;
  s.heading_per_rad *= f;
  return s;
}

}  // namespace tether::fusion
