#pragma once
// Conversions between the geometry types of common/ and the LCM message fields.

#include <Eigen/Core>

#include "common/pose2.h"
#include "tether/pose2_t.hpp"

namespace tether::common {

inline tether::pose2_t toLcm(const Pose2& p) {
  tether::pose2_t m;
  m.x = p.x;
  m.y = p.y;
  m.theta = p.theta;
  return m;
}

inline Pose2 fromLcm(const tether::pose2_t& m) { return {m.x, m.y, m.theta}; }

// 3x3 covariance <-> row-major double[9].
inline void covToArray(const Eigen::Matrix3d& c, double out[9]) {
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) out[3 * r + k] = c(r, k);
}

inline Eigen::Matrix3d covFromArray(const double in[9]) {
  Eigen::Matrix3d c;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c(r, k) = in[3 * r + k];
  return c;
}

}  // namespace tether::common
