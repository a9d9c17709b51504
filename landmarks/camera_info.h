#pragma once
// The camera a map was learned with: resolution and pinhole intrinsics (px). The landmark models
// need the intrinsics only to move an image position between two headings (heading_warp.h).

#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::landmarks {

struct CameraInfo {
  int width = 0;   // px
  int height = 0;  // px
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // px

  // A centred pinhole camera of horizontal field of view `hfov` (rad) with square pixels.
  static CameraInfo fromHfov(int width, int height, double hfov) {
    if (width <= 0 || height <= 0 || !(hfov > 0.0 && hfov < 3.1)) {
      throw std::invalid_argument("CameraInfo::fromHfov: bad size " + std::to_string(width) + "x" +
                                  std::to_string(height) + " or hfov " + std::to_string(hfov));
    }
    CameraInfo c;
    c.width = width;
    c.height = height;
    c.fx = c.fy = 0.5 * width / std::tan(0.5 * hfov);
    c.cx = 0.5 * (width - 1);  // pixel centres at integers (as sim/camera_model.h)
    c.cy = 0.5 * (height - 1);
    return c;
  }
  bool valid() const { return width > 0 && height > 0 && fx > 0.0 && fy > 0.0; }
};

}  // namespace tether::landmarks
