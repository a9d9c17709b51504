#include "calibration/chessboard_calibration.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

namespace tether::calibration {

using common::CalibrationError;
namespace fs = std::filesystem;

namespace {

cv::Matx33d matrixOf(const common::CameraIntrinsics& k) {
  return {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
}

// The shortest distance between neighbouring corners of the detected grid (px).
double smallestSquarePx(const std::vector<cv::Point2f>& c, const ChessboardPattern& p) {
  double best = 1e9;
  for (int r = 0; r < p.rows; ++r)
    for (int k = 0; k < p.cols; ++k) {
      const cv::Point2f& q = c[r * p.cols + k];
      if (k + 1 < p.cols) best = std::min(best, cv::norm(q - c[r * p.cols + k + 1]));
      if (r + 1 < p.rows) best = std::min(best, cv::norm(q - c[(r + 1) * p.cols + k]));
    }
  return best;
}

}  // namespace

std::vector<cv::Point3f> boardPoints(const ChessboardPattern& p) {
  std::vector<cv::Point3f> out;
  for (int r = 0; r < p.rows; ++r)
    for (int k = 0; k < p.cols; ++k)
      out.emplace_back(static_cast<float>(k * p.square_m), static_cast<float>(r * p.square_m), 0.f);
  return out;
}

std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& gray,
                                                       const ChessboardPattern& p) {
  // The classic detector with an adaptive threshold, then with the image normalized first,
  // then the sector-based detector (which finds boards of small squares under noise and JPEG
  // that the classic one misses).
  const cv::Size size(p.cols, p.rows);
  std::vector<cv::Point2f> corners;
  const bool found =
      cv::findChessboardCorners(gray, size, corners, cv::CALIB_CB_ADAPTIVE_THRESH) ||
      cv::findChessboardCorners(gray, size, corners,
                                cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE) ||
      cv::findChessboardCornersSB(gray, size, corners);
  if (!found) return std::nullopt;
  // A window of about a third of the smallest square: large enough to average the noise, small
  // enough to stay within the square's own two edges.
  const int half = std::clamp(static_cast<int>(smallestSquarePx(corners, p) / 3.0), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 60, 1e-3));
  return corners;
}

CalibrationReport calibrateCamera(const std::vector<cv::Mat>& images,
                                  const std::vector<std::string>& names,
                                  const ChessboardPattern& pattern,
                                  const CalibrationOptions& options,
                                  const CalibrationProgress& progress) {
  if (images.empty()) throw CalibrationError("calibrateCamera: no images");
  if (pattern.cols < 2 || pattern.rows < 2 || !(pattern.square_m > 0)) {
    throw CalibrationError(
        "calibrateCamera: the pattern needs at least 2x2 inner corners and a "
        "positive square size");
  }
  const cv::Size size = images.front().size();
  CalibrationReport rep;
  std::vector<size_t> used_index;
  for (size_t i = 0; i < images.size(); ++i) {
    ViewResult v;
    v.name = i < names.size() ? names[i] : "image " + std::to_string(i);
    if (images[i].size() != size) {
      throw CalibrationError("calibrateCamera: '" + v.name + "' is " +
                             std::to_string(images[i].cols) + "x" + std::to_string(images[i].rows) +
                             ", the first image is " + std::to_string(size.width) + "x" +
                             std::to_string(size.height));
    }
    cv::Mat gray = images[i];
    if (gray.channels() == 3) cv::cvtColor(gray, gray, cv::COLOR_BGR2GRAY);
    if (const auto c = findChessboard(gray, pattern)) {
      v.found = true;
      v.corners = *c;
      used_index.push_back(i);
    }
    rep.views.push_back(v);
    if (progress) progress(i + 1, images.size());
  }
  if (static_cast<int>(used_index.size()) < options.min_views) {
    throw CalibrationError("calibrateCamera: the " + std::to_string(pattern.cols) + "x" +
                           std::to_string(pattern.rows) + " board was found in " +
                           std::to_string(used_index.size()) + " of " +
                           std::to_string(images.size()) + " images, at least " +
                           std::to_string(options.min_views) +
                           " are needed (is the pattern size right? it counts inner corners)");
  }
  int flags = 0;
  if (options.fix_aspect_ratio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (options.zero_tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (options.fix_k3) flags |= cv::CALIB_FIX_K3;
  cv::Mat k, d;
  double rms = 0.0;
  // Calibrates from the views in used_index and sets their errors in the report.
  auto solve = [&]() {
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    for (size_t i : used_index) {
      obj.push_back(boardPoints(pattern));
      img.push_back(rep.views[i].corners);
    }
    k = cv::Mat::eye(3, 3, CV_64F);
    d = cv::Mat::zeros(5, 1, CV_64F);
    std::vector<cv::Mat> rvecs, tvecs;
    cv::Mat std_intr, std_extr, per_view;
    rms = cv::calibrateCamera(
        obj, img, size, k, d, rvecs, tvecs, std_intr, std_extr, per_view, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
    for (size_t j = 0; j < used_index.size(); ++j) {
      rep.views[used_index[j]].rms_px = per_view.at<double>(static_cast<int>(j));
    }
  };
  solve();
  std::vector<double> errors;
  for (size_t i : used_index) errors.push_back(rep.views[i].rms_px);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double limit = std::max(0.5, options.outlier_factor * errors[errors.size() / 2]);
  std::vector<size_t> kept;
  for (size_t i : used_index) {
    if (rep.views[i].rms_px > limit) {
      rep.views[i].dropped = true;
    } else {
      kept.push_back(i);
    }
  }
  if (kept.size() < used_index.size() && static_cast<int>(kept.size()) >= options.min_views) {
    used_index = kept;
    solve();
  } else {
    for (auto& v : rep.views) v.dropped = false;
  }
  rep.used = static_cast<int>(used_index.size());
  common::CameraCalibration& c = rep.calibration;
  c.width = size.width;
  c.height = size.height;
  c.intrinsics = {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2)};
  for (int i = 0; i < 5; ++i) c.distortion[i] = d.at<double>(i);
  c.rms_px = rms;
  c.views = rep.used;
  return rep;
}

std::vector<std::pair<std::string, cv::Mat>> loadImageFolder(const std::string& dir) {
  if (!fs::is_directory(dir)) throw CalibrationError("'" + dir + "' is not a folder of images");
  static const std::set<std::string> kExt = {".png", ".jpg",  ".jpeg", ".bmp",
                                             ".tif", ".tiff", ".pgm"};
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (e.is_regular_file() && kExt.count(ext)) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw CalibrationError("'" + dir + "' holds no image files");
  std::vector<std::pair<std::string, cv::Mat>> out;
  for (const auto& f : files) {
    cv::Mat img = cv::imread(f, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw CalibrationError("'" + f + "' cannot be read as an image");
    out.emplace_back(fs::path(f).filename().string(), img);
  }
  return out;
}

namespace {

const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200,
                                          1e-12);

// Where undistorting moves each pixel, in the calibration's own pinhole camera (px).
std::vector<cv::Point2f> lensDisplacement(const common::CameraCalibration& c,
                                          const std::vector<cv::Point2f>& pixels) {
  const cv::Matx33d k = matrixOf(c.intrinsics);
  std::vector<cv::Point2f> out;
  cv::undistortPoints(pixels, out, k, cv::Mat(c.distortion), cv::noArray(), k, kUndistortCriteria);
  for (size_t i = 0; i < out.size(); ++i) out[i] -= pixels[i];
  return out;
}

}  // namespace

double maxLensDifferencePx(const common::CameraCalibration& a, const common::CameraCalibration& b,
                           const std::vector<cv::Point2f>& pixels) {
  if (pixels.empty()) return 0.0;
  const auto da = lensDisplacement(a, pixels), db = lensDisplacement(b, pixels);
  double worst = 0.0;
  for (size_t i = 0; i < da.size(); ++i) worst = std::max(worst, cv::norm(da[i] - db[i]));
  return worst;
}

std::vector<cv::Point2f> observedCorners(const CalibrationReport& report) {
  std::vector<cv::Point2f> out;
  for (const auto& v : report.views) {
    if (v.found && !v.dropped) out.insert(out.end(), v.corners.begin(), v.corners.end());
  }
  return out;
}

double maxRayDifferencePx(const common::CameraCalibration& a, const common::CameraCalibration& b,
                          int grid) {
  std::vector<cv::Point2f> pixels;
  for (int j = 0; j <= grid; ++j)
    for (int i = 0; i <= grid; ++i)
      pixels.emplace_back(static_cast<float>((a.width - 1.0) * i / grid),
                          static_cast<float>((a.height - 1.0) * j / grid));
  return maxRayDifferencePx(a, b, pixels);
}

double maxRayDifferencePx(const common::CameraCalibration& a, const common::CameraCalibration& b,
                          const std::vector<cv::Point2f>& pixels) {
  if (pixels.empty()) return 0.0;
  std::vector<cv::Point2f> na, nb;
  cv::undistortPoints(pixels, na, matrixOf(a.intrinsics), cv::Mat(a.distortion), cv::noArray(),
                      cv::noArray(), kUndistortCriteria);
  cv::undistortPoints(pixels, nb, matrixOf(b.intrinsics), cv::Mat(b.distortion), cv::noArray(),
                      cv::noArray(), kUndistortCriteria);
  double worst = 0.0;
  for (size_t i = 0; i < na.size(); ++i) worst = std::max(worst, cv::norm(na[i] - nb[i]));
  return worst * a.intrinsics.fx;
}

}  // namespace tether::calibration
