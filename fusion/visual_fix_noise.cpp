#include "fusion/visual_fix_noise.h"

#include <stdexcept>
#include <string>

namespace tether::fusion {

common::PoseWithCovariance visualFixObservation(const common::Pose2& pose,
                                                const Eigen::Matrix3d& cov,
                                                const VisualFixNoise& noise) {
  if (!(noise.position_floor_m >= 0.0) || !(noise.heading_floor_rad >= 0.0)) {
    throw std::invalid_argument("VisualFixNoise: floors must be >= 0, got " +
                                std::to_string(noise.position_floor_m) + " m and " +
                                std::to_string(noise.heading_floor_rad) + " rad");
  }
  common::PoseWithCovariance z;
  z.pose = pose;
  z.cov = 0.5 * (cov + cov.transpose());
  z.cov(0, 0) += noise.position_floor_m * noise.position_floor_m;
  z.cov(1, 1) += noise.position_floor_m * noise.position_floor_m;
  z.cov(2, 2) += noise.heading_floor_rad * noise.heading_floor_rad;
  return z;
}

}  // namespace tether::fusion
