#include "tracker/tracker_detection.h"

#include <cmath>

#include "common/angle.h"

namespace tether::tracker {

void setTripletFromTarget(TrackerDetection* d) {
  const double x = d->target.x, y = d->target.y;
  const double r2 = x * x + y * y, r = std::sqrt(r2);
  d->triplet = {r, std::atan2(y, x), common::wrapAngle(d->target.theta)};
  Eigen::Matrix3d J;
  J << x / r, y / r, 0,    //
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

TrackerDetection averageDetections(const std::vector<TrackerDetection>& ds) {
  const double n = static_cast<double>(ds.size());
  double rho = 0, sp = 0, cp = 0, st = 0, ct = 0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& d : ds) {
    rho += d.triplet.rho;
    sp += std::sin(d.triplet.phi);
    cp += std::cos(d.triplet.phi);
    st += std::sin(d.triplet.theta);
    ct += std::cos(d.triplet.theta);
    cov += d.cov;
  }
  TrackerDetection out = ds.back();
  out.triplet = {rho / n, std::atan2(sp, cp), std::atan2(st, ct)};
  out.cov = cov / (n * n);
  setTargetFromTriplet(&out);
  return out;
}

}  // namespace tether::tracker
