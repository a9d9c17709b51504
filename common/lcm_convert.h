#pragma once
// Conversions between the geometry types of common/ and the LCM message fields.

#include <Eigen/Core>
#include <cstdint>

#include "common/pose2.h"
#include "tether/pose2_t.hpp"
#include "tether/visual_fix_t.hpp"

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

// The VISUAL_FIX of one image's estimate, whichever localizer made it.
inline tether::visual_fix_t visualFix(int64_t utime, const Pose2& pose, const Eigen::Matrix3d& cov,
                                      double log_likelihood, int landmarks_matched, bool accepted) {
  tether::visual_fix_t m{};
  m.utime = utime;
  m.pose = toLcm(pose);
  covToArray(cov, m.cov);
  m.log_likelihood = log_likelihood;
  m.landmarks_matched = landmarks_matched;
  m.accepted = accepted;
  return m;
}

}  // namespace tether::common
