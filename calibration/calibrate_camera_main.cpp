// tether-calibrate-camera: estimates a camera's intrinsics and lens distortion from a folder of
// chessboard images (real photographs, or tether-sim --chessboard-images) and writes the
// calibration file that tether-learn and tether-localize read (--calibration).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calibration/chessboard_calibration.h"
#include "common/camera_calibration.h"

namespace fs = std::filesystem;
using namespace tether;

namespace {

// Each image with its detected corners, undistorted beside it; and the distortion field: for a
// grid of pixels of the undistorted image, an arrow to where the lens puts that ray (x5).
void writePreview(const calibration::CalibrationReport& rep,
                  const std::vector<std::pair<std::string, cv::Mat>>& images,
                  const calibration::ChessboardPattern& pattern, const std::string& dir) {
  fs::create_directories(dir);
  const common::CameraCalibration& c = rep.calibration;
  const common::CameraIntrinsics target = common::undistortedIntrinsics(c);
  const common::Undistorter undistort(c, target);
  for (size_t i = 0; i < images.size(); ++i) {
    cv::Mat left, right, both;
    cv::cvtColor(images[i].second, left, cv::COLOR_GRAY2BGR);
    if (rep.views[i].found) {
      cv::drawChessboardCorners(left, cv::Size(pattern.cols, pattern.rows), rep.views[i].corners,
                                true);
    }
    cv::cvtColor(undistort(images[i].second), right, cv::COLOR_GRAY2BGR);
    cv::hconcat(left, right, both);
    cv::imwrite(
        (fs::path(dir) / (fs::path(images[i].first).stem().string() + "_check.png")).string(),
        both);
  }
  cv::Mat field(c.height, c.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Matx33d k(c.intrinsics.fx, 0, c.intrinsics.cx, 0, c.intrinsics.fy, c.intrinsics.cy, 0,
                      0, 1);
  std::vector<cv::Point3d> rays;
  std::vector<cv::Point2d> ideal;
  for (int v = c.height / 24; v < c.height; v += c.height / 12)
    for (int u = c.width / 32; u < c.width; u += c.width / 16) {
      const double x = (u - c.intrinsics.cx) / c.intrinsics.fx;
      const double y = (v - c.intrinsics.cy) / c.intrinsics.fy;
      rays.emplace_back(x, y, 1.0);
      ideal.emplace_back(u, v);
    }
  std::vector<cv::Point2d> seen;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, cv::Mat(c.distortion), seen);
  for (size_t i = 0; i < rays.size(); ++i) {
    cv::arrowedLine(field, ideal[i], ideal[i] + 5.0 * (seen[i] - ideal[i]), cv::Scalar(160, 0, 0),
                    1, cv::LINE_AA, 0, 0.2);
  }
  cv::putText(field, "lens displacement x5", {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::imwrite((fs::path(dir) / "distortion_field.png").string(), field);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-calibrate-camera: estimate a camera's intrinsics and lens distortion from a folder "
      "of images of a printed chessboard (OpenCV: findChessboardCorners, cornerSubPix, "
      "calibrateCamera). Take 15-30 images with the board filling different parts of the image, "
      "the corners too, tilted up to about 40 degrees. Writes an OpenCV FileStorage YAML "
      "(calibration/README.md) for tether-learn / tether-localize --calibration."};
  std::string dir, out, board = "9x6", preview;
  double square = 0.025;
  calibration::CalibrationOptions opt;
  bool quiet = false;
  app.add_option("images", dir, "folder of chessboard images (png, jpg, bmp, tif, pgm)")
      ->required();
  app.add_option("--out", out, "calibration file to write (YAML)")->required();
  app.add_option("--board", board, "inner corners COLSxROWS (a 10x7-square board has 9x6)")
      ->capture_default_str();
  app.add_option("--square", square, "square size in metres (only scales the board poses)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--fix-aspect", opt.fix_aspect_ratio, "estimate one focal length (fx = fy)");
  app.add_flag("--zero-tangential", opt.zero_tangential, "no tangential distortion (p1 = p2 = 0)");
  app.add_flag("--fix-k3", opt.fix_k3, "no sixth-order radial term (k3 = 0)");
  app.add_option("--min-views", opt.min_views, "images the board must be found in")
      ->check(CLI::Range(3, 10000))
      ->capture_default_str();
  app.add_option("--preview", preview,
                 "write each image with its corners and undistorted, and the distortion field, "
                 "into this folder");
  app.add_flag("--quiet", quiet, "no progress");
  CLI11_PARSE(app, argc, argv);

  try {
    calibration::ChessboardPattern pattern;
    pattern.square_m = square;
    if (std::sscanf(board.c_str(), "%dx%d", &pattern.cols, &pattern.rows) != 2 ||
        pattern.cols < 2 || pattern.rows < 2) {
      throw common::CalibrationError("--board '" + board + "': expected COLSxROWS, e.g. 9x6");
    }
    const auto images = calibration::loadImageFolder(dir);
    std::vector<cv::Mat> mats;
    std::vector<std::string> names;
    for (const auto& [name, img] : images) {
      names.push_back(name);
      mats.push_back(img);
    }
    const auto rep =
        calibration::calibrateCamera(mats, names, pattern, opt, [&](size_t d, size_t t) {
          if (!quiet) std::fprintf(stderr, "\rtether-calibrate-camera: corners %zu/%zu", d, t);
        });
    if (!quiet) std::fputc('\n', stderr);
    common::CameraCalibration cal = rep.calibration;
    cal.source = "tether-calibrate-camera " + dir + " (" + board + " board, " +
                 std::to_string(rep.used) + " of " + std::to_string(images.size()) + " images)";
    common::saveCalibration(cal, out);
    for (const auto& v : rep.views) {
      if (v.found) {
        std::cout << "  " << v.name << ": " << v.rms_px << " px"
                  << (v.dropped ? " (dropped: over 3x the median)" : "") << "\n";
      } else {
        std::cout << "  " << v.name << ": board not found\n";
      }
    }
    const auto& k = cal.intrinsics;
    std::cout << "tether-calibrate-camera: " << rep.used << " of " << images.size()
              << " images used, RMS reprojection error " << cal.rms_px << " px\n"
              << "  " << cal.width << "x" << cal.height << "  fx " << k.fx << "  fy " << k.fy
              << "  cx " << k.cx << "  cy " << k.cy << "\n  k1 " << cal.distortion[0] << "  k2 "
              << cal.distortion[1] << "  p1 " << cal.distortion[2] << "  p2 " << cal.distortion[3]
              << "  k3 " << cal.distortion[4] << "\n  wrote " << out << "\n";
    if (!preview.empty()) {
      writePreview(rep, images, pattern, preview);
      std::cout << "  preview images in " << preview << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "\ntether-calibrate-camera: error: " << e.what() << "\n";
    return 1;
  }
}
