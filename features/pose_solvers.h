#pragma once
// Camera pose from 2-D/3-D correspondences, two ways:
//  - planar: the robot's (x, y, theta) directly, the camera's height and tilt fixed by the
//    mount. A hypothesis needs 2 correspondences: with the height known, each ray's elevation
//    gives the point's horizontal range, so each correspondence is a point in the robot's own
//    floor frame, and two such points fix a 2-D rigid motion. Scored by reprojection in RANSAC,
//    then refined by Gauss-Newton on the inliers' pixel errors.
//  - p3p: cv::solvePnPRansac (SOLVEPNP_AP3P) and Levenberg-Marquardt refinement, 6 DoF; the
//    planar pose is read from it (planarFromCamera), with its out-of-plane residual.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/pose2.h"
#include "features/camera_geometry.h"
#include "landmarks/camera_info.h"

namespace tether::features {

struct Correspondence {
  Eigen::Vector3d point;  // world, m
  Eigen::Vector2d uv;     // px
};

struct RansacParams {
  int iterations = 500;
  double inlier_px = 4.0;
  uint64_t seed = 1;
  // Planar hypotheses farther than this from the hint's heading are discarded (rad).
  std::optional<double> heading_hint;
  double heading_window_rad = 0.35;  // 20°
  // Planar: also estimate the camera's pitch and roll beyond its mount (a robot rocking on an
  // uneven floor) in the refinement, marginalized out of the covariance.
  bool estimate_attitude = false;
};

struct PoseSolution {
  bool ok = false;
  common::Pose2 pose;
  std::vector<int> inliers;                                  // indices into the correspondences
  double rms_px = 0.0;                                       // of the inliers at `pose`
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // of (x, y, theta)
  // p3p: the 6-DoF result read onto the plane; planar with estimate_attitude: the attitude.
  std::optional<PlanarReading> six_dof;
};

// Pixel error of a correspondence under a planar robot pose; infinity when behind the camera.
double reprojectionError(const common::Pose2& pose, const Correspondence& c,
                         const CameraMount& mount, const landmarks::CameraInfo& camera);

// Gauss-Newton on (x, y, theta) over `use`; returns the refined pose, sets *information
// (J^T J / sigma^2 with sigma the rms, at least 0.5 px) when given.
common::Pose2 refinePlanar(const common::Pose2& start, const std::vector<Correspondence>& cs,
                           const std::vector<int>& use, const CameraMount& mount,
                           const landmarks::CameraInfo& camera, Eigen::Matrix3d* covariance,
                           double* rms_px);

PoseSolution solvePlanarRansac(const std::vector<Correspondence>& cs, const CameraMount& mount,
                               const landmarks::CameraInfo& camera, const RansacParams& params);
PoseSolution solveP3pRansac(const std::vector<Correspondence>& cs, const CameraMount& mount,
                            const landmarks::CameraInfo& camera, const RansacParams& params);

}  // namespace tether::features
