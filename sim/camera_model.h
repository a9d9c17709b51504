#pragma once
// A pinhole camera on a robot. Camera frame (OpenCV): x right, y down, z along the optical
// axis. Pixel centres are at integer (u, v); the nominal principal point is the image centre
// ((width-1)/2, (height-1)/2) and the horizontal field of view spans the outer pixel edges, so
// fx = fy = (width/2) / tan(hfov/2) (square pixels). `errors` says how the real device differs
// from this nominal camera (camera_errors.h); the robot software only knows the nominal one.

#include <cmath>

#include "common/angle.h"
#include "common/camera_intrinsics.h"
#include "sim/camera_errors.h"

namespace tether::sim {

struct CameraModel {
  int width = 320;                      // px
  int height = 240;                     // px
  double hfov = common::deg2rad(60.0);  // rad, horizontal field of view
  double height_m = 0.35;               // m, optical centre above the floor
  double tilt = 0.0;                    // rad, up positive (nominal mount)
  CameraErrors errors;                  // none: the exact nominal pinhole

  // What the camera's datasheet says (and the image messages carry).
  common::CameraIntrinsics intrinsics() const {
    return common::CameraIntrinsics::centred(width, height, hfov);
  }
  // The device's own pinhole part (lens distortion apart): the principal point offset applied.
  common::CameraIntrinsics trueIntrinsics() const {
    common::CameraIntrinsics k = intrinsics();
    k.cx += errors.principal_offset_px.x();
    k.cy += errors.principal_offset_px.y();
    return k;
  }
};

}  // namespace tether::sim
