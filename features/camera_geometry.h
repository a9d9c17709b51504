#pragma once
// Where the camera is for a robot pose, and how a world point projects into it. The same
// convention as the landmark code (learning/landmark_tracker.cpp, heading_warp.h): the
// camera sits on the robot's rotation axis, its optical axis along the heading, u to the
// right, v down; world z is up. The mount adds the optical centre's height and an upward tilt,
// both fixed on the robot: that is what lets a planar solver need only 2 correspondences.

#include <Eigen/Core>
#include <optional>

#include "common/pose2.h"
#include "landmarks/camera_info.h"

namespace tether::features {

struct CameraMount {
  // m, optical centre above the floor. 0 is fine when unknown: the map's points are then
  // heights above the optical centre, and localization is unchanged (the height is constant).
  double height_m = 0.0;
  double tilt_rad = 0.0;  // up positive
};

// World-to-camera rigid transform: p_cam = R * p_world + t.
struct CameraPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre() const { return -R.transpose() * t; }
  Eigen::Vector3d toCamera(const Eigen::Vector3d& p) const { return R * p + t; }
};

CameraPose cameraPose(const common::Pose2& robot, const CameraMount& mount);

// The pixel of a camera-frame point; nullopt when it is not in front of the camera (z <= 1 cm).
std::optional<Eigen::Vector2d> projectCamera(const Eigen::Vector3d& p_cam,
                                             const landmarks::CameraInfo& camera);
// Normalized ray (a, b, 1) of a pixel.
Eigen::Vector3d pixelRay(const Eigen::Vector2d& uv, const landmarks::CameraInfo& camera);

// The planar pose read from a 6-DoF camera pose (e.g. from P3P), and how far the camera is
// from the mount's plane: the centre's height above the mount height, and the optical axis'
// tilt and the camera's roll beyond the mount's.
struct PlanarReading {
  common::Pose2 pose;
  double height_error_m = 0.0;
  double tilt_error_rad = 0.0;
  double roll_rad = 0.0;
};
PlanarReading planarFromCamera(const CameraPose& camera, const CameraMount& mount);

}  // namespace tether::features
