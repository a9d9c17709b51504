#include "common/tracker_relation.h"

#include <cmath>

#include "common/angle.h"

namespace tether::common {

Pose2 explorerFromBase(const Pose2& base, const TrackerTriplet& t, Eigen::Matrix3d* J_base,
                       Eigen::Matrix3d* J_triplet) {
  const double a = base.theta + t.phi;
  const double c = std::cos(a), s = std::sin(a);
  if (J_base) {
    *J_base << 1, 0, -t.rho * s,  //
        0, 1, t.rho * c,          //
        0, 0, 1;
  }
  if (J_triplet) {
    *J_triplet << c, -t.rho * s, 0,  //
        s, t.rho * c, 0,             //
        0, 0, 1;
  }
  return {base.x + t.rho * c, base.y + t.rho * s, base.theta + t.theta};
}

Pose2 baseFromExplorer(const Pose2& explorer, const TrackerTriplet& t, Eigen::Matrix3d* J_explorer,
                       Eigen::Matrix3d* J_triplet) {
  const double base_theta = explorer.theta - t.theta;
  const double a = base_theta + t.phi;
  const double c = std::cos(a), s = std::sin(a);
  if (J_explorer) {
    *J_explorer << 1, 0, t.rho * s,  //
        0, 1, -t.rho * c,            //
        0, 0, 1;
  }
  if (J_triplet) {
    // a = θm − θ + φ, so ∂a/∂φ = 1 and ∂a/∂θ = −1.
    *J_triplet << -c, t.rho * s, -t.rho * s,  //
        -s, -t.rho * c, t.rho * c,            //
        0, 0, -1;
  }
  return {explorer.x - t.rho * c, explorer.y - t.rho * s, base_theta};
}

TrackerTriplet tripletBetween(const Pose2& base, const Pose2& explorer) {
  const double dx = explorer.x - base.x, dy = explorer.y - base.y;
  return {std::hypot(dx, dy), angleDiff(std::atan2(dy, dx), base.theta),
          angleDiff(explorer.theta, base.theta)};
}

PoseWithCovariance explorerFromBase(const PoseWithCovariance& base, const TrackerTriplet& t,
                                    const Eigen::Matrix3d& triplet_cov) {
  Eigen::Matrix3d Jb, Jt;
  PoseWithCovariance out;
  out.pose = explorerFromBase(base.pose, t, &Jb, &Jt);
  out.cov = Jb * base.cov * Jb.transpose() + Jt * triplet_cov * Jt.transpose();
  return out;
}

PoseWithCovariance baseFromExplorer(const PoseWithCovariance& explorer, const TrackerTriplet& t,
                                    const Eigen::Matrix3d& triplet_cov) {
  Eigen::Matrix3d Je, Jt;
  PoseWithCovariance out;
  out.pose = baseFromExplorer(explorer.pose, t, &Je, &Jt);
  out.cov = Je * explorer.cov * Je.transpose() + Jt * triplet_cov * Jt.transpose();
  return out;
}

}  // namespace tether::common
