#include "tracker/three_plane_model.h"

#include <algorithm>
#include <cmath>

#include "common/angle.h"

namespace tether::tracker {

namespace {
inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
}  // namespace

ThreePlaneModel::ThreePlaneModel(const common::ThreePlaneTarget& target) : target_(target) {}

PosedTarget ThreePlaneModel::posed(const common::Pose2& pose) const {
  PosedTarget t;
  t.centre = pose.translation();
  for (int f = 0; f < 3; ++f) {
    const double a = pose.theta + target_.fin_angles[f];
    t.u[f] = {std::cos(a), std::sin(a)};
    t.up[f] = {-t.u[f].y(), t.u[f].x()};
  }
  return t;
}

std::optional<FinHit> ThreePlaneModel::rayCast(const PosedTarget& t,
                                               const Eigen::Vector2d& b) const {
  std::optional<FinHit> best;
  const Eigen::Vector2d& c = t.centre;
  const double cb = cross(c, b);
  for (int f = 0; f < 3; ++f) {
    const Eigen::Vector2d& u = t.u[f];
    const double d = cross(b, u);
    if (std::abs(d) < 1e-12) continue;  // beam parallel to the fin
    // Ray r b meets the fin c + s u where r = (c × u) / (b × u), s = (c × b) / (b × u).
    const double r = cross(c, u) / d;
    const double s = cb / d;
    if (r <= 0.0 || s < 0.0 || s > target_.fin_length) continue;
    if (!best || r < best->range) best = FinHit{r, f, s, std::abs(d)};
  }
  return best;
}

Eigen::RowVector3d ThreePlaneModel::rangeJacobian(const PosedTarget& t, const Eigen::Vector2d& b,
                                                  int fin) const {
  const Eigen::Vector2d& c = t.centre;
  const Eigen::Vector2d& u = t.u[fin];
  const Eigen::Vector2d& up = t.up[fin];
  const double d = cross(b, u);
  const double n = cross(c, u);
  // r = n / d; ∂u/∂θ = u⊥.
  const double dn = cross(c, up), dd = cross(b, up);
  return {u.y() / d, -u.x() / d, (dn * d - n * dd) / (d * d)};
}

double ThreePlaneModel::distanceToFins(const PosedTarget& t, const Eigen::Vector2d& p) const {
  double best = 1e300;
  for (int f = 0; f < 3; ++f) {
    const double s = std::clamp((p - t.centre).dot(t.u[f]), 0.0, target_.fin_length);
    best = std::min(best, (p - (t.centre + s * t.u[f])).norm());
  }
  return best;
}

std::optional<FinHit> ThreePlaneModel::rayCast(const common::Pose2& pose, double beam_angle) const {
  return rayCast(posed(pose), Eigen::Vector2d(std::cos(beam_angle), std::sin(beam_angle)));
}

Eigen::RowVector3d ThreePlaneModel::rangeJacobian(const common::Pose2& pose, double beam_angle,
                                                  int fin) const {
  return rangeJacobian(posed(pose), Eigen::Vector2d(std::cos(beam_angle), std::sin(beam_angle)),
                       fin);
}

double ThreePlaneModel::distanceToFins(const common::Pose2& pose, const Eigen::Vector2d& p) const {
  return distanceToFins(posed(pose), p);
}

double ThreePlaneModel::angularRadius(double rho, double margin) const {
  const double r = target_.fin_length + margin;
  if (rho <= r) return common::kPi;
  return std::asin(r / rho);
}

}  // namespace tether::tracker
