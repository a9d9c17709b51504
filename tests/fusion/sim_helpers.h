#pragma once
// Simulated odometry and observations drawn from exactly the models the filters assume, for
// Monte Carlo consistency tests.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>

#include "common/pose2.h"
#include "fusion/odometry_noise.h"

namespace tether::testing {

inline Eigen::VectorXd gaussian(std::mt19937& rng, const Eigen::MatrixXd& cov) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd u(cov.rows());
  for (int k = 0; k < u.size(); ++k) u(k) = n(rng);
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  return llt.matrixL() * u;
}

// A robot driving a wavy path: true increment per step and the noisy measured one.
struct OdometrySim {
  fusion::OdometryNoise noise;
  common::Pose2 truth, odom;
  int step = 0;
  // Advances by one step of dt seconds at speed v with a slowly varying turn rate.
  void advance(std::mt19937& rng, double v = 0.3, double dt = 0.1) {
    const double w = 0.4 * std::sin(0.05 * step) + 0.2 * std::cos(0.013 * step);
    const common::Pose2 d(v * dt, 0.0, w * dt);
    const Eigen::Vector3d e = gaussian(rng, noise.incrementCovariance(d));
    truth = truth.compose(d);
    odom = odom.compose(common::Pose2(d.x + e(0), d.y + e(1), d.theta + e(2)));
    ++step;
  }
};

}  // namespace tether::testing
