#pragma once
// A camera's calibration: its pinhole intrinsics and lens distortion at one resolution, as
// estimated from chessboard images (tether-calibrate-camera), and the undistortion of its
// images into an ideal pinhole camera.
//
// File format: OpenCV FileStorage YAML with the keys OpenCV's own calibration sample writes
// (image_width, image_height, camera_matrix, distortion_coefficients, avg_reprojection_error,
// nr_of_frames), so that a calibration made with OpenCV's tools loads as it is; tether adds
// `source` (what it was estimated from); other keys OpenCV's tools write are ignored. Distortion
// is OpenCV's model: k1, k2, p1, p2, k3.
//
// The calibration travels in a file (and in the map learned from that camera's images), not in
// image messages: image_t carries the driver's nominal pinhole intrinsics only, since distortion
// fields would change the message type and break every recorded log, and a calibration belongs
// to one camera unit and changes only when it is calibrated again.

#include <array>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "common/camera_intrinsics.h"

namespace tether::common {

class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CameraCalibration {
  int width = 0, height = 0;           // px, the resolution it holds for
  CameraIntrinsics intrinsics;         // px
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3
  double rms_px = 0.0;                 // reprojection error of the estimate (0: unknown)
  int views = 0;                       // chessboard images it was estimated from
  std::string source;                  // where it came from (a folder, a program)

  bool valid() const {
    return width > 0 && height > 0 && intrinsics.fx > 0.0 && intrinsics.fy > 0.0;
  }
  bool distorted() const;
};

// Throws CalibrationError naming the file and the key (missing file, unknown format, a missing
// or malformed camera_matrix, more than 5 distortion coefficients, non-positive sizes).
CameraCalibration loadCalibration(const std::string& file);
void saveCalibration(const CameraCalibration& calibration, const std::string& file);

// The pinhole camera that undistorted images are taken with: the same resolution, square pixels,
// every pixel inside the original image (from cv::getOptimalNewCameraMatrix with alpha 0).
CameraIntrinsics undistortedIntrinsics(const CameraCalibration& calibration);

// Resamples images of the calibrated camera into the pinhole camera `target` (same size).
class Undistorter {
 public:
  Undistorter() = default;
  Undistorter(const CameraCalibration& calibration, const CameraIntrinsics& target);
  // Throws CalibrationError if the image is not of the calibration's size.
  cv::Mat operator()(const cv::Mat& image) const;
  bool empty() const { return map1_.empty(); }

 private:
  cv::Mat map1_, map2_;
  cv::Size size_;
};

}  // namespace tether::common
