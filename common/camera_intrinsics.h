#pragma once
// Pinhole intrinsics of an image (px; pixel centres at integers), as carried by image_t and
// used by the trackers and the simulator's cameras.

namespace tether::common {

struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // px
};

}  // namespace tether::common
