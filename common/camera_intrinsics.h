#pragma once
// Pinhole intrinsics of an image (px; pixel centres at integers), as carried by image_t and
// used by the trackers, the simulator's cameras and the landmark map.

#include <cmath>

namespace tether::common {

struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // px

  // A centred pinhole of horizontal field of view `hfov` (rad) spanning the outer pixel edges,
  // square pixels: what a camera's datasheet gives.
  static CameraIntrinsics centred(int width, int height, double hfov) {
    CameraIntrinsics k;
    k.fx = k.fy = 0.5 * width / std::tan(0.5 * hfov);
    k.cx = 0.5 * (width - 1);
    k.cy = 0.5 * (height - 1);
    return k;
  }
};

}  // namespace tether::common
