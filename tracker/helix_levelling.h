#pragma once
// The level view of a real base camera: each image resampled into the ideal pinhole camera the
// helix tracker measures in (the nominal intrinsics of the image messages, optical axis level
// and along the pan direction), through the camera's calibrated lens (intrinsics and
// distortion) and the rotation of its mount (HelixMount). A camera calibrated as an ideal
// pinhole on a level mount needs no resampling: the image is returned as it is.

#include <opencv2/core.hpp>
#include <optional>

#include "common/camera_calibration.h"
#include "common/camera_intrinsics.h"
#include "tracker/helix_calibration.h"

namespace tether::tracker {

// The rotation taking a ray of the mounted camera into the level camera, both in OpenCV's
// camera axes (x right, y down, z forward).
cv::Matx33d levelFromCamera(const HelixMount& mount);

class HelixLevelling {
 public:
  HelixLevelling() = default;
  // `lens`: the camera's calibration (none: the images are of the nominal pinhole `level`);
  // `level`: the nominal intrinsics (width x height) of the level view and of the images.
  HelixLevelling(const std::optional<common::CameraCalibration>& lens, const HelixMount& mount,
                 const common::CameraIntrinsics& level, int width, int height);
  // The level view of an 8-bit image of the calibration's size (the image itself when nothing
  // needs resampling). Pixels that see outside the image repeat its border.
  cv::Mat operator()(const cv::Mat& image) const;
  bool identity() const { return map1_.empty(); }

 private:
  cv::Mat map1_, map2_;
};

}  // namespace tether::tracker
