#include "sim/odometry_model.h"

#include <cmath>

namespace tether::sim {

OdometryModel::OdometryModel(const OdometryErrorParams& errors, double true_wheelbase,
                             const common::Pose2& start)
    : e_(errors), wheelbase_(true_wheelbase * errors.wheelbase_scale) {
  reading_.pose = start;
}

void OdometryModel::step(const WheelTravel& truth, std::mt19937_64* rng) {
  double dl = truth.left * e_.left_scale;
  double dr = truth.right * e_.right_scale;
  double extra_heading = 0.0;
  if (rng && (truth.left != 0.0 || truth.right != 0.0)) {
    std::normal_distribution<double> n(0.0, 1.0);
    dl += e_.sigma_wheel * std::sqrt(std::abs(truth.left)) * n(*rng);
    dr += e_.sigma_wheel * std::sqrt(std::abs(truth.right)) * n(*rng);
    const double turned = std::abs(truth.right - truth.left) / wheelbase_;
    extra_heading += e_.sigma_turn * std::sqrt(turned) * n(*rng);
    const double rolled = 0.5 * (std::abs(truth.left) + std::abs(truth.right));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (u(*rng) < e_.slip_rate * rolled) {
      extra_heading += e_.slip_sigma * n(*rng);
      ++reading_.slips;
    }
  }
  // Heading noise and slips appear as a differential wheel error, so that the published wheel
  // travels and the published pose agree.
  dl -= 0.5 * wheelbase_ * extra_heading;
  dr += 0.5 * wheelbase_ * extra_heading;
  const double d = 0.5 * (dl + dr);
  const double dth = (dr - dl) / wheelbase_;
  const common::Pose2& p = reading_.pose;
  const double mid = p.theta + 0.5 * dth;
  reading_.pose = common::Pose2(p.x + d * std::cos(mid), p.y + d * std::sin(mid), p.theta + dth);
  reading_.d_left = dl;
  reading_.d_right = dr;
  reading_.distance += std::abs(d);
}

}  // namespace tether::sim
