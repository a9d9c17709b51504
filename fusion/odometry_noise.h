#pragma once
// Odometry noise model: the covariance of one odometry increment, growing with the distance
// travelled and the angle turned.
//
// Variances grow *linearly* with |distance| and |rotation| (a random walk), so that the noise
// accumulated over a path does not depend on the odometry rate: splitting an increment in two
// halves gives the same total covariance to first order. (A model with variance proportional
// to the squared increment would shrink towards zero as the rate grows.)

#include <Eigen/Core>

#include "common/pose2.h"

namespace tether::fusion {

struct OdometryNoise {
  double forward_per_m = 1e-4;    // m^2 of forward error per m travelled
  double lateral_per_m = 2e-5;    // m^2 of lateral error per m travelled
  double forward_per_rad = 1e-6;  // m^2 of forward error per rad turned
  double heading_per_m = 2e-4;    // rad^2 of heading error per m travelled
  double heading_per_rad = 2e-3;  // rad^2 of heading error per rad turned
  double floor_variance = 1e-12;  // added to each diagonal term (keeps Q positive definite)

  // Covariance of the increment `delta` (robot frame, x forward) as [dx dy dtheta].
  Eigen::Matrix3d incrementCovariance(const common::Pose2& delta) const;
};

// Scales every coefficient (for tuning a model as a whole).
OdometryNoise scaled(const OdometryNoise& n, double factor);

}  // namespace tether::fusion
