#pragma once
// Angle helpers. All angles are radians.

#include <cmath>

namespace tether::common {

constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// Signed smallest difference a - b, wrapped to (-pi, pi].
inline double angleDiff(double a, double b) { return wrapAngle(a - b); }

inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

}  // namespace tether::common
