#include "common/camera_calibration.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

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

// OpenCV writes "%YAML:1.0", which no YAML parser accepts as a directive; the rest of its
// FileStorage YAML is plain YAML 1.1 with `!!opencv-matrix` tags.
std::string yamlText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "", "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  if (s.rfind("%YAML:", 0) == 0) s.erase(0, std::min(s.find('\n'), s.size()));
  return s;
}

template <typename T>
T scalar(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsDefined() || !n.IsScalar()) fail(file, key, "must be a number");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(file, key, "must be a number, not '" + n.Scalar().substr(0, 40) + "'");
  }
}

// An !!opencv-matrix mapping (rows, cols, data) of at most `max_elements`, row-major.
std::vector<double> matrix(const YAML::Node& n, int max_elements, const std::string& file,
                           const std::string& key, int* rows_out, int* cols_out) {
  if (!n.IsDefined() || !n.IsMap()) fail(file, key, "must be a matrix (rows, cols, dt, data)");
  const long rows = scalar<long>(n["rows"], file, key + ".rows");
  const long cols = scalar<long>(n["cols"], file, key + ".cols");
  if (rows < 0 || cols < 0 || rows * cols > max_elements) {
    fail(file, key,
         "must be a matrix of at most " + std::to_string(max_elements) + " elements, not " +
             std::to_string(rows) + "x" + std::to_string(cols));
  }
  const YAML::Node data = n["data"];
  if (!data.IsDefined() || !data.IsSequence() || static_cast<long>(data.size()) != rows * cols) {
    fail(file, key + ".data", "must list rows x cols = " + std::to_string(rows * cols) + " values");
  }
  std::vector<double> values;
  for (const auto& v : data) {
    values.push_back(scalar<double>(v, file, key + ".data"));
    if (!std::isfinite(values.back())) fail(file, key + ".data", "is not finite");
  }
  *rows_out = static_cast<int>(rows);
  *cols_out = static_cast<int>(cols);
  return values;
}

void readIntrinsics(const YAML::Node& root, const std::string& file, CameraCalibration* c) {
  int rows = 0, cols = 0;
  const auto k = matrix(root["camera_matrix"], 9, file, "camera_matrix", &rows, &cols);
  if (rows != 3 || cols != 3) fail(file, "camera_matrix", "must be a 3x3 matrix");
  c->intrinsics = {k[0], k[4], k[2], k[5]};
  if (!(c->intrinsics.fx > 0) || !(c->intrinsics.fy > 0) || k[1] != 0.0) {
    fail(file, "camera_matrix", "must hold fx > 0, fy > 0, finite cx, cy and no skew");
  }
  if (!root["distortion_coefficients"]) return;
  const auto d =
      matrix(root["distortion_coefficients"], 5, file, "distortion_coefficients", &rows, &cols);
  if (d.size() != 4 && d.size() != 5) {
    fail(file, "distortion_coefficients",
         "must hold 4 or 5 values (k1 k2 p1 p2 [k3]), got " + std::to_string(d.size()));
  }
  std::copy(d.begin(), d.end(), c->distortion.begin());
}

}  // namespace

// Read with yaml-cpp rather than cv::FileStorage: OpenCV 4.6's parser hangs on some malformed
// files and allocates whatever size a matrix declares.
CameraCalibration loadCalibration(const std::string& file) {
  if (!std::filesystem::exists(file)) fail(file, "", "does not exist");
  YAML::Node root;
  try {
    root = YAML::Load(yamlText(file));
  } catch (const YAML::Exception& e) {
    fail(file, "", std::string("is not YAML: ") + e.what());
  }
  if (!root.IsMap()) fail(file, "", "must be a mapping of calibration keys");
  CameraCalibration c;
  if (!root["image_width"] || !root["image_height"]) {
    fail(file, "image_width", "and image_height are required");
  }
  c.width = scalar<int>(root["image_width"], file, "image_width");
  c.height = scalar<int>(root["image_height"], file, "image_height");
  if (c.width <= 0 || c.height <= 0) {
    fail(file, "image_width",
         "/image_height must be positive, got " + std::to_string(c.width) + "x" +
             std::to_string(c.height));
  }
  readIntrinsics(root, file, &c);
  if (root["avg_reprojection_error"]) {
    c.rms_px = scalar<double>(root["avg_reprojection_error"], file, "avg_reprojection_error");
  }
  if (root["nr_of_frames"]) c.views = scalar<int>(root["nr_of_frames"], file, "nr_of_frames");
  if (root["nframes"]) c.views = scalar<int>(root["nframes"], file, "nframes");  // older sample
  if (root["source"]) {
    if (!root["source"].IsScalar()) fail(file, "source", "must be text");
    c.source = root["source"].Scalar();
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
