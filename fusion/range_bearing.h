#pragma once
// Range-bearing observation model: an observer at pose o measures range and bearing (from its
// heading, counter-clockwise) of a point p.

#include <Eigen/Core>

#include "common/pose2.h"

namespace tether::fusion {

struct RangeBearing {
  double range = 0.0;    // m
  double bearing = 0.0;  // rad, from the observer's heading, counter-clockwise
  Eigen::Vector2d vector() const { return {range, bearing}; }
};

// Predicted [range, bearing] with Jacobians with respect to the observer pose and the point.
// The bearing is wrapped to (-pi, pi]. Undefined (throws) when p coincides with the observer.
Eigen::Vector2d predictRangeBearing(const common::Pose2& observer, const Eigen::Vector2d& p,
                                    Eigen::Matrix<double, 2, 3>* J_observer = nullptr,
                                    Eigen::Matrix2d* J_point = nullptr);

// z - h with the bearing difference wrapped.
Eigen::Vector2d rangeBearingResidual(const RangeBearing& z, const Eigen::Vector2d& predicted);

}  // namespace tether::fusion
