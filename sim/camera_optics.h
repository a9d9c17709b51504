#pragma once
// The geometric optics of a simulated camera: its 3-D pose (nominal, or true with the mount
// error and the robot rocking on the floor), the ray each pixel sees through the distorted lens,
// vignetting, and the warp from a level pinhole view of the scene to the camera's image.
//
// The renderer rasterises the scene for a level camera (walls are vertical, so it works per
// column); a camera that is tilted, rolled or distorted sees the same rays from the same
// optical centre, so its image is the level view resampled along those rays: exact for a
// pinhole, whatever the rotation, as long as the level view covers every ray (levelWarp sizes
// it so).

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "common/camera_intrinsics.h"
#include "common/pose2.h"
#include "sim/camera_model.h"

namespace tether::sim {

struct CameraPose3 {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m, optical centre (z above the floor)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world from camera (OpenCV axes)
};

// `camera` is the planar pose of the camera's mount (robot pose composed with any pan).
// Nominal: the nominal mount height and tilt on a level floor (what the robot software assumes).
CameraPose3 nominalCameraPose(const common::Pose2& camera, const CameraModel& model);
// True: the mount error and the floor's slope at the camera's place applied, and the robot
// body tilted further by body_tilt = (pitch up, roll left side up) in rad.
CameraPose3 trueCameraPose(const common::Pose2& camera, const CameraModel& model,
                           const Eigen::Vector2d& body_tilt = Eigen::Vector2d::Zero());

// Where the world point p appears in the image of a camera at `pose`, through the model's true
// intrinsics and lens distortion (cv::projectPoints); nothing when p is not in front of it.
std::optional<Eigen::Vector2d> projectPoint(const CameraPose3& pose, const CameraModel& model,
                                            const Eigen::Vector3d& p);

// Per image pixel: the direction it sees in the camera frame, (x, y, 1) with x, y the
// undistorted normalized coordinates, and the vignetting factor (empty when there is none).
struct PixelRays {
  cv::Mat x, y;        // CV_32F, height x width
  cv::Mat vignetting;  // CV_32F or empty
};
// Computed once per distinct camera (cached; safe to call from several threads).
std::shared_ptr<const PixelRays> pixelRays(const CameraModel& model);

// A level pinhole view (square pixels of the camera's focal length) from `position` looking
// along `yaw`, large enough for the warp.
struct LevelView {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;  // rad
  common::CameraIntrinsics k;
  int width = 0, height = 0;
};
struct LevelWarp {
  LevelView view;
  cv::Mat map_u, map_v;  // CV_32F, per image pixel: where to sample the level view
};
// yaw_rate (rad/s) turns the rows of a rolling shutter against each other (the travel during
// the readout, millimetres, is neglected). Throws std::invalid_argument if the camera looks so
// far up or down that no level view can cover it.
LevelWarp levelWarp(const CameraPose3& pose, const CameraModel& model, double yaw_rate = 0.0);

}  // namespace tether::sim
