#pragma once
// The camera a map was learned with: resolution and pinhole intrinsics (px). The landmark models
// need the intrinsics only to move an image position between two headings (heading_warp.h).

#include <stdexcept>
#include <string>

#include "common/camera_intrinsics.h"

namespace tether::landmarks {

struct CameraInfo : common::CameraIntrinsics {
  int width = 0;   // px
  int height = 0;  // px

  static CameraInfo of(int width, int height, const common::CameraIntrinsics& k) {
    CameraInfo c;
    static_cast<common::CameraIntrinsics&>(c) = k;
    c.width = width;
    c.height = height;
    return c;
  }
  // A centred pinhole camera of horizontal field of view `hfov` (rad) with square pixels.
  static CameraInfo fromHfov(int width, int height, double hfov) {
    if (width <= 0 || height <= 0 || !(hfov > 0.0 && hfov < 3.1)) {
      throw std::invalid_argument("CameraInfo::fromHfov: bad size " + std::to_string(width) + "x" +
                                  std::to_string(height) + " or hfov " + std::to_string(hfov));
    }
    return of(width, height, common::CameraIntrinsics::centred(width, height, hfov));
  }
  bool valid() const { return width > 0 && height > 0 && fx > 0.0 && fy > 0.0; }
};

}  // namespace tether::landmarks
