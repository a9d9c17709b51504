#include "common/pose2.h"

#include <cmath>

#include "common/angle.h"

namespace tether::common {

Pose2::Pose2(double x_, double y_, double theta_) : x(x_), y(y_), theta(wrapAngle(theta_)) {}

Pose2 Pose2::compose(const Pose2& b, Eigen::Matrix3d* J_this, Eigen::Matrix3d* J_b) const {
  const double c = std::cos(theta), s = std::sin(theta);
  if (J_this) {
    *J_this << 1, 0, -s * b.x - c * b.y,  //
        0, 1, c * b.x - s * b.y,          //
        0, 0, 1;
  }
  if (J_b) {
    *J_b << c, -s, 0,  //
        s, c, 0,       //
        0, 0, 1;
  }
  return {x + c * b.x - s * b.y, y + s * b.x + c * b.y, theta + b.theta};
}

Pose2 Pose2::inverse(Eigen::Matrix3d* J_this) const {
  const double c = std::cos(theta), s = std::sin(theta);
  const double ix = -c * x - s * y, iy = s * x - c * y;
  if (J_this) {
    *J_this << -c, -s, iy,  //
        s, -c, -ix,         //
        0, 0, -1;
  }
  return {ix, iy, -theta};
}

Pose2 Pose2::between(const Pose2& b, Eigen::Matrix3d* J_this, Eigen::Matrix3d* J_b) const {
  const double c = std::cos(theta), s = std::sin(theta);
  const double dx = b.x - x, dy = b.y - y;
  const double rx = c * dx + s * dy, ry = -s * dx + c * dy;
  if (J_this) {
    *J_this << -c, -s, ry,  //
        s, -c, -rx,         //
        0, 0, -1;
  }
  if (J_b) {
    *J_b << c, s, 0,  //
        -s, c, 0,     //
        0, 0, 1;
  }
  return {rx, ry, b.theta - theta};
}

Eigen::Vector2d Pose2::transformPoint(const Eigen::Vector2d& p, Eigen::Matrix<double, 2, 3>* J_this,
                                      Eigen::Matrix2d* J_p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  if (J_this) {
    *J_this << 1, 0, -s * p.x() - c * p.y(),  //
        0, 1, c * p.x() - s * p.y();
  }
  if (J_p) *J_p << c, -s, s, c;
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Eigen::Vector2d Pose2::inverseTransformPoint(const Eigen::Vector2d& p,
                                             Eigen::Matrix<double, 2, 3>* J_this,
                                             Eigen::Matrix2d* J_p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  const double dx = p.x() - x, dy = p.y() - y;
  const double rx = c * dx + s * dy, ry = -s * dx + c * dy;
  if (J_this) {
    *J_this << -c, -s, ry,  //
        s, -c, -rx;
  }
  if (J_p) *J_p << c, s, -s, c;
  return {rx, ry};
}

Eigen::Vector3d poseError(const Pose2& a, const Pose2& b) {
  return {a.x - b.x, a.y - b.y, angleDiff(a.theta, b.theta)};
}

}  // namespace tether::common
