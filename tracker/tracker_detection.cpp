#include "tracker/tracker_detection.h"

#include <cmath>

#include "common/angle.h"

namespace tether::tracker {

void setTripletFromTarget(TrackerDetection* d) {
  const double x = d->target.x, y = d->target.y;
  const double r2 = x * x + y * y, r = std::sqrt(r2);
  d->triplet = {r, std::atan2(y, x), common::wrapAngle(d->target.theta)};
  Eigen::Matrix3d J;
  J << x / r, y / r, 0,  //
      -y / r2, x / r2, 0,  //
      0, 0, 1;
  d->cov = J * d->target_cov * J.transpose();
}

void setTargetFromTriplet(TrackerDetection* d) {
  const auto& t = d->triplet;
  const double c = std::cos(t.phi), s = std::sin(t.phi);
  d->target = common::Pose2(t.rho * c, t.rho * s, t.theta);
  Eigen::Matrix3d J;
  J << c, -t.rho * s, 0,  //
      s, t.rho * c, 0,    //
      0, 0, 1;
  d->target_cov = J * d->cov * J.transpose();
}

}  // namespace tether::tracker
