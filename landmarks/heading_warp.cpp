#include "landmarks/heading_warp.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::landmarks {

Eigen::Vector2d warpPixelByTurn(const Eigen::Vector2d& uv, double dtheta, const CameraInfo& cam,
                                Eigen::Matrix2d* J_uv, Eigen::Vector2d* J_dtheta) {
  const double a = (uv.x() - cam.cx) / cam.fx;
  const double b = (uv.y() - cam.cy) / cam.fy;
  const double c = std::cos(dtheta), s = std::sin(dtheta);
  const double den = c - a * s;  // depth of the point along the new optical axis (per unit Z)
  if (!(den > 1e-3)) {
    throw std::domain_error("warpPixelByTurn: a turn of " + std::to_string(dtheta) +
                            " rad puts pixel (" + std::to_string(uv.x()) + ", " +
                            std::to_string(uv.y()) + ") behind the camera");
  }
  const double num = a * c + s;
  const double a2 = num / den;
  const double b2 = b / den;
  if (J_uv) {
    // d a2/d a = (c*den + num*s)/den^2 = 1/den^2 ; d b2/d a = b s / den^2 ; d b2/d b = 1/den.
    const double inv2 = 1.0 / (den * den);
    (*J_uv)(0, 0) = inv2;  // fx * (1/den^2) / fx
    (*J_uv)(0, 1) = 0.0;
    (*J_uv)(1, 0) = cam.fy * b * s * inv2 / cam.fx;
    (*J_uv)(1, 1) = 1.0 / den;
  }
  if (J_dtheta) {
    // d num/dd = -a s + c ; d den/dd = -s - a c.
    const double dnum = -a * s + c, dden = -s - a * c;
    const double da2 = (dnum * den - num * dden) / (den * den);
    const double db2 = -b * dden / (den * den);
    (*J_dtheta) << cam.fx * da2, cam.fy * db2;
  }
  return {cam.cx + cam.fx * a2, cam.cy + cam.fy * b2};
}

}  // namespace tether::landmarks
