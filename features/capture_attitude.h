#pragma once
// One capture's camera attitude refined against points triangulated from its neighbours. A
// robot rocking on an uneven floor turns its camera by about a degree per capture (pitch and
// roll; the mount adds a fixed error), several pixels at this focal length, while the tether
// knows only the planar pose. The optical centre is taken as the tether gives it (millimetres
// matter little at metres of depth); the rotation is refined by a few Gauss-Newton steps on the
// pixel error, robust (Huber), with a Gaussian prior towards the nominal attitude so a capture
// seeing few points stays near it.

#include <Eigen/Core>
#include <vector>

#include "features/camera_geometry.h"
#include "landmarks/camera_info.h"

namespace tether::features {

struct PointSighting {
  Eigen::Vector3d point;  // world, m
  Eigen::Vector2d uv;     // px
};

struct AttitudeParams {
  double prior_sigma_rad = 0.035;  // 2°: rocking and mount error together stay within it
  double huber_px = 2.0;
  int iterations = 6;
  int min_sightings = 8;  // fewer: left at the start
};

struct AttitudeRefinement {
  CameraPose camera;                                   // start, rotated about its centre
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();  // rad, camera frame (x right, y down)
  double rms_before_px = 0.0, rms_after_px = 0.0;      // over the sightings in front
  int sightings = 0;                                   // used
};

AttitudeRefinement refineCaptureAttitude(const CameraPose& start,
                                         const std::vector<PointSighting>& sightings,
                                         const landmarks::CameraInfo& camera,
                                         const AttitudeParams& params = {});

}  // namespace tether::features
