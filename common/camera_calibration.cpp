#include "common/camera_calibration.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace tether::common {

namespace {

cv::Matx33d matrixOf(const CameraIntrinsics& k) { return {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1}; }

cv::Mat distortionOf(const CameraCalibration& c) { return cv::Mat(c.distortion).clone(); }

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw CalibrationError("calibration file '" + file +
                         "': " + (key.empty() ? "" : "key '" + key + "' ") + what);
}

}  // namespace

bool CameraCalibration::distorted() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

namespace {
// An absent node passes; a matrix must declare at most `max_elements` (integer rows and cols).
void checkMatrixSize(const cv::FileNode& n, int max_elements, const std::string& file,
                     const std::string& key) {
  if (n.empty() || !n.isMap()) return;
  const cv::FileNode rows = n["rows"], cols = n["cols"];
  if (!rows.isInt() || !cols.isInt() || static_cast<int>(rows) < 0 || static_cast<int>(cols) < 0 ||
      static_cast<int64_t>(static_cast<int>(rows)) * static_cast<int>(cols) > max_elements) {
    const std::string declared =
        rows.isInt() && cols.isInt()
            ? std::to_string(static_cast<int>(rows)) + "x" + std::to_string(static_cast<int>(cols))
            : std::string("no integer rows and cols");
    fail(file, key,
         "must be a matrix of at most " + std::to_string(max_elements) + " elements, not " +
             declared);
  }
}
}  // namespace

CameraCalibration loadCalibration(const std::string& file) {
  if (!std::filesystem::exists(file)) fail(file, "", "does not exist");
  cv::FileStorage fs;
  try {
    fs.open(file, cv::FileStorage::READ);
  } catch (const std::exception& e) {  // OpenCV's parser also throws std::length_error
    fail(file, "", std::string("is not an OpenCV FileStorage file: ") + e.what());
  }
  if (!fs.isOpened()) fail(file, "", "cannot be read as an OpenCV FileStorage file");
  CameraCalibration c;
  try {
    if (fs["image_width"].empty() || fs["image_height"].empty()) {
      fail(file, "image_width", "and image_height are required");
    }
    fs["image_width"] >> c.width;
    fs["image_height"] >> c.height;
    if (c.width <= 0 || c.height <= 0) {
      fail(file, "image_width",
           "/image_height must be positive, got " + std::to_string(c.width) + "x" +
               std::to_string(c.height));
    }
    cv::Mat k, d;
    // OpenCV allocates the rows x cols a matrix node declares before reading its data.
    checkMatrixSize(fs["camera_matrix"], 9, file, "camera_matrix");
    checkMatrixSize(fs["distortion_coefficients"], 5, file, "distortion_coefficients");
    fs["camera_matrix"] >> k;
    if (k.rows != 3 || k.cols != 3) fail(file, "camera_matrix", "must be a 3x3 matrix");
    k.convertTo(k, CV_64F);
    c.intrinsics = {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2)};
    if (!(c.intrinsics.fx > 0) || !(c.intrinsics.fy > 0) || !std::isfinite(c.intrinsics.cx) ||
        !std::isfinite(c.intrinsics.cy) || k.at<double>(0, 1) != 0.0) {
      fail(file, "camera_matrix", "must hold fx > 0, fy > 0, finite cx, cy and no skew");
    }
    fs["distortion_coefficients"] >> d;
    if (!d.empty()) {
      d.convertTo(d, CV_64F);
      if (d.total() != 4 && d.total() != 5) {
        fail(file, "distortion_coefficients",
             "must hold 4 or 5 values (k1 k2 p1 p2 [k3]), got " + std::to_string(d.total()));
      }
      for (size_t i = 0; i < d.total(); ++i) {
        c.distortion[i] = d.at<double>(static_cast<int>(i));
        if (!std::isfinite(c.distortion[i])) fail(file, "distortion_coefficients", "is not finite");
      }
    }
    if (!fs["avg_reprojection_error"].empty()) fs["avg_reprojection_error"] >> c.rms_px;
    if (!fs["nr_of_frames"].empty()) fs["nr_of_frames"] >> c.views;
    if (!fs["nframes"].empty()) fs["nframes"] >> c.views;  // OpenCV's older sample
    if (!fs["source"].empty()) fs["source"] >> c.source;
  } catch (const CalibrationError&) {
    throw;
  } catch (const std::exception& e) {  // cv::Exception, and std::length_error from the parser
    fail(file, "", std::string("is malformed: ") + e.what());
  }
  if (c.source.empty()) c.source = file;
  return c;
}

void saveCalibration(const CameraCalibration& c, const std::string& file) {
  if (!c.valid())
    throw CalibrationError("saveCalibration: refusing to write an invalid calibration");
  cv::FileStorage fs(file, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw CalibrationError("cannot open '" + file + "' for writing");
  fs << "image_width" << c.width;
  fs << "image_height" << c.height;
  fs << "camera_matrix" << cv::Mat(matrixOf(c.intrinsics));
  fs << "distortion_coefficients" << distortionOf(c);
  fs << "avg_reprojection_error" << c.rms_px;
  fs << "nr_of_frames" << c.views;
  fs << "source" << c.source;
}

CameraIntrinsics undistortedIntrinsics(const CameraCalibration& c) {
  if (!c.distorted()) return c.intrinsics;
  // OpenCV's camera whose image holds only valid pixels stretches x and y differently; the
  // larger focal length for both keeps the pixels square and still valid, about the same centre.
  const cv::Mat k = cv::getOptimalNewCameraMatrix(matrixOf(c.intrinsics), distortionOf(c),
                                                  cv::Size(c.width, c.height), 0.0);
  const double fx = k.at<double>(0, 0), fy = k.at<double>(1, 1);
  const double f = std::max(fx, fy);
  const double mx = 0.5 * (c.width - 1), my = 0.5 * (c.height - 1);
  return {f, f, mx - f * (mx - k.at<double>(0, 2)) / fx, my - f * (my - k.at<double>(1, 2)) / fy};
}

Undistorter::Undistorter(const CameraCalibration& c, const CameraIntrinsics& target)
    : size_(c.width, c.height) {
  if (!c.valid()) throw CalibrationError("Undistorter: the calibration is not valid");
  cv::initUndistortRectifyMap(matrixOf(c.intrinsics), distortionOf(c), cv::noArray(),
                              matrixOf(target), size_, CV_16SC2, map1_, map2_);
}

cv::Mat Undistorter::operator()(const cv::Mat& image) const {
  if (map1_.empty()) return image;
  if (image.size() != size_) {
    throw CalibrationError("Undistorter: image is " + std::to_string(image.cols) + "x" +
                           std::to_string(image.rows) + ", the calibration is for " +
                           std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }
  cv::Mat out;
  cv::remap(image, out, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace tether::common
