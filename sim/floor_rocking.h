#pragma once
// An uneven floor: a smooth random height field (a sum of plane waves of about the configured
// wavelength), scaled so that its slope along any direction has the configured RMS. A robot
// standing at (x, y) tilts with the floor's slope there, the same every time it comes back.

#include <Eigen/Core>
#include <vector>

#include "sim/camera_errors.h"

namespace tether::sim {

class FloorSurface {
 public:
  explicit FloorSurface(const FloorRocking& params);
  double height(double x, double y) const;          // m
  Eigen::Vector2d slope(double x, double y) const;  // (dh/dx, dh/dy)
  // Unit normal of the floor at (x, y) (z up).
  Eigen::Vector3d normal(double x, double y) const;

 private:
  struct Wave {
    Eigen::Vector2d k;  // rad/m
    double phase = 0.0;
  };
  std::vector<Wave> waves_;
  double amplitude_ = 0.0;  // m
};

}  // namespace tether::sim
