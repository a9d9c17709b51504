#include "fusion/range_bearing.h"

#include <cmath>
#include <stdexcept>

#include "common/angle.h"

namespace tether::fusion {

Eigen::Vector2d predictRangeBearing(const common::Pose2& o, const Eigen::Vector2d& p,
                                    Eigen::Matrix<double, 2, 3>* J_o, Eigen::Matrix2d* J_p) {
  const double dx = p.x() - o.x, dy = p.y() - o.y;
  const double q = dx * dx + dy * dy;
  if (q < 1e-18) throw std::domain_error("predictRangeBearing: point at the observer position");
  const double r = std::sqrt(q);
  if (J_o) *J_o << -dx / r, -dy / r, 0.0, dy / q, -dx / q, -1.0;
  if (J_p) *J_p << dx / r, dy / r, -dy / q, dx / q;
  return {r, common::wrapAngle(std::atan2(dy, dx) - o.theta)};
}

Eigen::Vector2d rangeBearingResidual(const RangeBearing& z, const Eigen::Vector2d& h) {
  return {z.range - h.x(), common::angleDiff(z.bearing, h.y())};
}

}  // namespace tether::fusion
