#pragma once
// Multi-view triangulation of one feature from cameras at known poses: the linear (DLT)
// solution refined by Gauss-Newton on the pixel reprojection error. The poses come from the
// virtual tether, so no structure from motion is needed.

#include <Eigen/Core>
#include <vector>

#include "features/camera_geometry.h"
#include "landmarks/camera_info.h"

namespace tether::features {

struct Observation {
  CameraPose camera;
  Eigen::Vector2d uv;  // px
};

struct Triangulated {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::vector<double> errors_px;  // per observation; infinity when behind that camera
  double rms_px = 0.0;
  double max_angle_rad = 0.0;  // the widest angle between two viewing rays (baseline)
  bool ok = false;             // in front of every camera, solved
};

// Needs two observations at least.
Triangulated triangulate(const std::vector<Observation>& obs, const landmarks::CameraInfo& camera,
                         int gauss_newton_iterations = 5);

}  // namespace tether::features
