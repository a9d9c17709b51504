#include "tracker/helix_levelling.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace tether::tracker {

namespace {

cv::Matx33d matrixOf(const common::CameraIntrinsics& k) {
  return {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
}

}  // namespace

cv::Matx33d levelFromCamera(const HelixMount& m) {
  // In the base's axes (x forward, y left, z up) the camera is turned by
  // Rz(yaw) Ry(-pitch) Rx(roll) (pitching up turns forward towards +z); A maps OpenCV's camera
  // axes into the base's.
  const double cy = std::cos(m.yaw), sy = std::sin(m.yaw);
  const double cp = std::cos(-m.pitch), sp = std::sin(-m.pitch);
  const double cr = std::cos(m.roll), sr = std::sin(m.roll);
  const cv::Matx33d rz(cy, -sy, 0, sy, cy, 0, 0, 0, 1);
  const cv::Matx33d ry(cp, 0, sp, 0, 1, 0, -sp, 0, cp);
  const cv::Matx33d rx(1, 0, 0, 0, cr, -sr, 0, sr, cr);
  const cv::Matx33d a(0, 0, 1, -1, 0, 0, 0, -1, 0);
  return a.t() * rz * ry * rx * a;
}

HelixLevelling::HelixLevelling(const std::optional<common::CameraCalibration>& lens,
                               const HelixMount& mount, const common::CameraIntrinsics& level,
                               int width, int height) {
  const bool level_mount = mount.yaw == 0.0 && mount.pitch == 0.0 && mount.roll == 0.0;
  if (!lens && level_mount) return;
  if (lens && (lens->width != width || lens->height != height)) {
    throw std::invalid_argument("helix levelling: the lens calibration is for " +
                                std::to_string(lens->width) + "x" + std::to_string(lens->height) +
                                ", the images are " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  const common::CameraIntrinsics k = lens ? lens->intrinsics : level;
  cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);
  if (lens) {
    for (int i = 0; i < 5; ++i) dist.at<double>(0, i) = lens->distortion[i];
  }
  // OpenCV's R takes the camera's rays into the rectified (here: level) camera.
  cv::initUndistortRectifyMap(matrixOf(k), dist, cv::Mat(levelFromCamera(mount)), matrixOf(level),
                              cv::Size(width, height), CV_16SC2, map1_, map2_);
}

cv::Mat HelixLevelling::operator()(const cv::Mat& image) const {
  if (map1_.empty()) return image;
  if (image.size() != map1_.size()) {
    throw std::invalid_argument("helix levelling: image is " + std::to_string(image.cols) + "x" +
                                std::to_string(image.rows) + ", expected " +
                                std::to_string(map1_.cols) + "x" + std::to_string(map1_.rows));
  }
  cv::Mat out;
  cv::remap(image, out, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace tether::tracker
