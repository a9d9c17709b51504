#pragma once
// Camera calibration from chessboard images, as with a real camera: the board's inner corners
// found in every image (cv::findChessboardCorners, refined by cv::cornerSubPix), then the
// intrinsics and OpenCV's 5-coefficient lens distortion estimated from all of them
// (cv::calibrateCamera). Works on any folder of images: photographs of a printed board taken
// with a real camera, or those `tether-sim --chessboard-images` renders.

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/camera_calibration.h"

namespace tether::calibration {

struct ChessboardPattern {
  int cols = 9, rows = 6;   // inner corners along a row and down a column
  double square_m = 0.025;  // side of a square (sets only the scale of the board poses)
};

struct CalibrationOptions {
  bool fix_aspect_ratio = false;  // fx = fy
  bool zero_tangential = false;   // p1 = p2 = 0
  bool fix_k3 = false;            // k3 = 0 (lenses with little distortion)
  int min_views = 5;              // images where the board must be found
  // A view whose reprojection error exceeds this many times the median (and 0.5 px) is dropped
  // and the camera calibrated again without it: a misdetected corner ruins an estimate.
  double outlier_factor = 3.0;
};

struct ViewResult {
  std::string name;
  bool found = false;
  bool dropped = false;              // found, but left out as an outlier
  std::vector<cv::Point2f> corners;  // px, OpenCV's order (row by row)
  double rms_px = 0.0;               // reprojection error of this view (found views)
};

struct CalibrationReport {
  common::CameraCalibration calibration;
  std::vector<ViewResult> views;
  int used = 0;  // views the board was found in and the estimate uses
};

// The pattern's inner corners in an 8-bit grey image (cv::findChessboardCorners, falling back
// on cv::findChessboardCornersSB), refined by cv::cornerSubPix with a window matched to the
// size of the squares; nothing when the whole board is not found.
std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& gray,
                                                       const ChessboardPattern& pattern);

// The pattern's corners in the board frame (z = 0), OpenCV's order.
std::vector<cv::Point3f> boardPoints(const ChessboardPattern& pattern);

using CalibrationProgress = std::function<void(size_t done, size_t total)>;

// Calibrates from images of one camera (all of one size; names for the report). Throws
// common::CalibrationError when the sizes differ or the board is found in fewer than
// options.min_views images.
CalibrationReport calibrateCamera(const std::vector<cv::Mat>& images,
                                  const std::vector<std::string>& names,
                                  const ChessboardPattern& pattern,
                                  const CalibrationOptions& options = {},
                                  const CalibrationProgress& progress = {});

// The image files of a folder (png, jpg, jpeg, bmp, tif, tiff, pgm; sorted by name), read as
// 8-bit grey. Throws common::CalibrationError naming the folder or a file that cannot be read.
std::vector<std::pair<std::string, cv::Mat>> loadImageFolder(const std::string& dir);

// How differently two calibrations of one camera see it: the largest difference between the
// rays they assign the given pixels (normalized coordinates, times a's focal length: px).
// Intrinsics and distortion errors together.
double maxRayDifferencePx(const common::CameraCalibration& a, const common::CameraCalibration& b,
                          const std::vector<cv::Point2f>& pixels);
// The same over a grid of the whole image: in the corners, where few boards reach, the
// estimates extrapolate their polynomial.
double maxRayDifferencePx(const common::CameraCalibration& a, const common::CameraCalibration& b,
                          int grid = 16);
// How differently two calibrations model the lens: the largest difference between how far
// they move the given pixels when undistorting them, each into its own pinhole camera (px).
// Unlike rays, this leaves out the trade between the focal length, the principal point and the
// boards' poses that the views do not settle.
double maxLensDifferencePx(const common::CameraCalibration& a, const common::CameraCalibration& b,
                           const std::vector<cv::Point2f>& pixels);
// Every corner found in the views the estimate used: where the calibration was observed.
std::vector<cv::Point2f> observedCorners(const CalibrationReport& report);

}  // namespace tether::calibration
