#include "features/camera_geometry.h"

#include <algorithm>
#include <cmath>

namespace tether::features {

CameraPose cameraPose(const common::Pose2& robot, const CameraMount& mount) {
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const double cp = std::cos(mount.tilt_rad), sp = std::sin(mount.tilt_rad);
  CameraPose out;
  // Rows: the camera's x (right), y (down) and z (optical axis) in world coordinates.
  out.R.row(0) << s, -c, 0.0;
  out.R.row(1) << sp * c, sp * s, -cp;
  out.R.row(2) << cp * c, cp * s, sp;
  const Eigen::Vector3d centre(robot.x, robot.y, mount.height_m);
  out.t = -out.R * centre;
  return out;
}

std::optional<Eigen::Vector2d> projectCamera(const Eigen::Vector3d& p,
                                             const landmarks::CameraInfo& camera) {
  if (!(p.z() > 0.01)) return std::nullopt;
  return Eigen::Vector2d(camera.cx + camera.fx * p.x() / p.z(),
                         camera.cy + camera.fy * p.y() / p.z());
}

Eigen::Vector3d pixelRay(const Eigen::Vector2d& uv, const landmarks::CameraInfo& camera) {
  return {(uv.x() - camera.cx) / camera.fx, (uv.y() - camera.cy) / camera.fy, 1.0};
}

PlanarReading planarFromCamera(const CameraPose& camera, const CameraMount& mount) {
  const Eigen::Vector3d centre = camera.centre();
  const Eigen::Vector3d axis = camera.R.row(2).transpose();   // optical axis, world
  const Eigen::Vector3d right = camera.R.row(0).transpose();  // camera x, world
  PlanarReading r;
  r.pose = common::Pose2(centre.x(), centre.y(), std::atan2(axis.y(), axis.x()));
  r.height_error_m = centre.z() - mount.height_m;
  r.tilt_error_rad = std::asin(std::clamp(axis.z(), -1.0, 1.0)) - mount.tilt_rad;
  // A level camera's x axis is horizontal; its height is the roll.
  r.roll_rad = -std::asin(std::clamp(right.z(), -1.0, 1.0));
  return r;
}

}  // namespace tether::features
