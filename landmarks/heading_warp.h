#pragma once
// Where an image point moves when the camera turns about its vertical axis by dtheta (rad,
// counter-clockwise seen from above, i.e. the robot turns left). Exact for a pinhole camera on
// the robot's rotation axis; it is how a landmark model learned at one reference heading is
// evaluated at a nearby heading, and how training observations are brought to that heading.
//
// With the normalised ray a = (u - cx) / fx, b = (v - cy) / fy:
//   a' = (a cos d + sin d) / (cos d - a sin d),   b' = b / (cos d - a sin d).

#include <Eigen/Core>

#include "landmarks/camera_info.h"

namespace tether::landmarks {

// The image position after the turn. J_uv = d(uv')/d(uv), J_dtheta = d(uv')/d(dtheta).
// Throws std::domain_error when the point would end up behind the camera (|turn| too large).
Eigen::Vector2d warpPixelByTurn(const Eigen::Vector2d& uv, double dtheta, const CameraInfo& cam,
                                Eigen::Matrix2d* J_uv = nullptr,
                                Eigen::Vector2d* J_dtheta = nullptr);

}  // namespace tether::landmarks
