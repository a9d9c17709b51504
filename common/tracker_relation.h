#pragma once
// The robot-tracker relation of the paper's eq. 1.1, with first-order covariance propagation.
//
// Definitions (paper 1.4.1): the observing (base) robot at pose s = [xs ys θs] measures
// T = [ρ φ θ] of the observed (explorer) robot m:
//   ρ  distance between the robots,
//   φ  bearing at which s sees m, measured from s's heading,
//   θ  heading of m as measured by s, relative to s's heading.
// From these definitions alone:
//   xm = xs + ρ cos(θs + φ)
//   ym = ys + ρ sin(θs + φ)
//   θm = θs + θ
// The paper typesets eq. 1.1 as xm = xs + ρ cos(θs + θ̂), θm = π + θs + θ̂ − φ̂. That form is the
// same relation with its symbols used differently: there θ̂ is the bearing of m from s and φ̂ the
// bearing of s seen from m (relative to m's heading), so that θm = (θs + θ̂ + π) − φ̂ is the
// direction from m back to s, turned by φ̂. With the definitions of the text the relative
// heading θ = π + θ̂ − φ̂ and the two forms agree; tests check that identity.
//
// The inverse recovers the base pose from a known explorer pose and the same triplet:
//   θs = θm − θ,  xs = xm − ρ cos(θs + φ),  ys = ym − ρ sin(θs + φ).

#include <Eigen/Core>

#include "common/pose2.h"

namespace tether::common {

struct TrackerTriplet {
  double rho = 0.0;    // m
  double phi = 0.0;    // rad
  double theta = 0.0;  // rad
  Eigen::Vector3d vector() const { return {rho, phi, theta}; }
};

struct PoseWithCovariance {
  Pose2 pose;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
};

// Explorer pose from base pose and triplet (eq. 1.1), with Jacobians.
Pose2 explorerFromBase(const Pose2& base, const TrackerTriplet& t,
                       Eigen::Matrix3d* J_base = nullptr, Eigen::Matrix3d* J_triplet = nullptr);

// Base pose from explorer pose and triplet (inverse of eq. 1.1), with Jacobians.
Pose2 baseFromExplorer(const Pose2& explorer, const TrackerTriplet& t,
                       Eigen::Matrix3d* J_explorer = nullptr, Eigen::Matrix3d* J_triplet = nullptr);

// The triplet a perfect tracker at `base` would measure of `explorer`.
TrackerTriplet tripletBetween(const Pose2& base, const Pose2& explorer);

// Eq. 1.1 with first-order propagation: cov = Jb Σb Jbᵀ + Jt Σt Jtᵀ (independent errors).
PoseWithCovariance explorerFromBase(const PoseWithCovariance& base, const TrackerTriplet& t,
                                    const Eigen::Matrix3d& triplet_cov);
PoseWithCovariance baseFromExplorer(const PoseWithCovariance& explorer, const TrackerTriplet& t,
                                    const Eigen::Matrix3d& triplet_cov);

}  // namespace tether::common
