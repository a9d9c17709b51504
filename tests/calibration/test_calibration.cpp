// Camera calibration as a user does it: OpenCV's own sample images and calibration, simulated
// chessboard images of a realistic camera, calibration files and undistortion.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calibration/chessboard_calibration.h"
#include "common/camera_calibration.h"
#include "sim/camera_errors.h"
#include "sim/chessboard_views.h"
#include "sim/texture.h"
#include "sim/world.h"

using namespace tether;
namespace fs = std::filesystem;

namespace {

// opencv-doc's sample data (the world textures' directory).
fs::path samples() { return fs::path(sim::defaultTextureDir()); }

std::string tempFile(const std::string& name) {
  return (fs::temp_directory_path() / ("tether_test_" + name)).string();
}

// The realistic explorer camera of `tiny` and the images of a board held in front of it.
struct SimulatedViews {
  sim::World world;
  std::vector<cv::Mat> images;
};

SimulatedViews simulatedViews(int count, uint64_t seed) {
  SimulatedViews s{sim::loadWorld("tiny"), {}};
  sim::applyCameraProfile(s.world, sim::SensorProfile::kRealistic);
  const sim::Chessboard board;
  const auto& cam = s.world.explorer_camera;
  const auto placements =
      sim::chessboardPlacements(s.world.explorer_start, cam, board, count, seed);
  REQUIRE(static_cast<int>(placements.size()) == count);
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  std::mt19937_64 rng(seed);
  s.images =
      sim::renderChessboardViews(s.world, s.world.explorer_start, cam, board, placements, fx, &rng);
  return s;
}

}  // namespace

TEST_CASE("OpenCV's sample calibration file loads as it is", "[calibration]") {
  const auto c = common::loadCalibration((samples() / "left_intrinsics.yml").string());
  CHECK(c.width == 640);
  CHECK(c.height == 480);
  CHECK(c.intrinsics.fx == Approx(535.9157339616));
  CHECK(c.intrinsics.cy == Approx(235.5708290979));
  CHECK(c.distortion[0] == Approx(-0.2663726091));
  CHECK(c.distortion[4] == Approx(0.2383915308));
  CHECK(c.views == 13);
  CHECK(c.rms_px == Approx(0.3925909898));
  CHECK(c.distorted());
}

TEST_CASE("calibration files round-trip and bad ones are refused by name", "[calibration]") {
  common::CameraCalibration c;
  c.width = 320;
  c.height = 240;
  c.intrinsics = {277.1, 276.9, 170.8, 117.6};
  c.distortion = {-0.26, -0.04, 0.0018, -0.0003, 0.24};
  c.rms_px = 0.14;
  c.views = 24;
  c.source = "a test";
  const std::string file = tempFile("calibration.yaml");
  common::saveCalibration(c, file);
  const auto back = common::loadCalibration(file);
  CHECK(back.intrinsics.fx == c.intrinsics.fx);
  CHECK(back.intrinsics.cy == c.intrinsics.cy);
  CHECK(back.distortion == c.distortion);
  CHECK(back.views == 24);
  CHECK(back.source == "a test");

  auto write = [&](const std::string& text) {
    std::ofstream(file) << text;
    return file;
  };
  CHECK_THROWS_WITH(common::loadCalibration(tempFile("absent.yaml")),
                    Catch::Contains("absent.yaml") && Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(common::loadCalibration(write("%YAML:1.0\nimage_width: 320\n")),
                    Catch::Contains("image_height"));
  CHECK_THROWS_WITH(common::loadCalibration(write(
                        "%YAML:1.0\nimage_width: 320\nimage_height: 240\ncamera_matrix: "
                        "!!opencv-matrix\n  rows: 2\n  cols: 2\n  dt: d\n  data: [1, 0, 0, 1]\n")),
                    Catch::Contains("camera_matrix"));
  CHECK_THROWS_WITH(
      common::loadCalibration(write(
          "%YAML:1.0\nimage_width: 320\nimage_height: 240\ncamera_matrix: !!opencv-matrix\n  "
          "rows: 3\n  cols: 3\n  dt: d\n  data: [277, 0, 160, 0, 277, 120, 0, 0, 1]\n"
          "distortion_coefficients: !!opencv-matrix\n  rows: 8\n  cols: 1\n  dt: d\n  data: [0, "
          "0, 0, 0, 0, 0, 0, 0]\n")),
      Catch::Contains("distortion_coefficients") && Catch::Contains("8"));
  std::remove(file.c_str());
}

TEST_CASE(
    "tether-calibrate-camera's estimate from OpenCV's real sample images agrees with "
    "OpenCV's",
    "[calibration]") {
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[16];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    images.push_back(cv::imread((samples() / name).string(), cv::IMREAD_GRAYSCALE));
    REQUIRE_FALSE(images.back().empty());
    names.push_back(name);
  }
  const auto rep = calibration::calibrateCamera(images, names, {});
  CHECK(rep.used == 13);
  CHECK(rep.calibration.rms_px < 0.3);
  const auto opencv = common::loadCalibration((samples() / "left_intrinsics.yml").string());
  // OpenCV's file was made with fx = fy fixed and one view at 1.2 px: the two agree on the
  // focal length to 1 % and on how the lens moves every corner seen to within 2 px.
  CHECK(rep.calibration.intrinsics.fx == Approx(opencv.intrinsics.fx).epsilon(0.01));
  CHECK(calibration::maxLensDifferencePx(rep.calibration, opencv,
                                         calibration::observedCorners(rep)) < 2.0);
}

TEST_CASE("calibration recovers the simulated camera's intrinsics and lens", "[calibration]") {
  const SimulatedViews s = simulatedViews(25, 11);
  const auto rep = calibration::calibrateCamera(s.images, {}, {});
  const common::CameraCalibration truth = sim::trueCalibration(s.world.explorer_camera);
  const auto& e = rep.calibration.intrinsics;
  const auto corners = calibration::observedCorners(rep);
  INFO("fx " << e.fx << " fy " << e.fy << " cx " << e.cx << " cy " << e.cy << " (truth "
             << truth.intrinsics.fx << ", " << truth.intrinsics.cx << ", " << truth.intrinsics.cy
             << "), rms " << rep.calibration.rms_px);
  CHECK(rep.used >= 20);
  // The truth explains the corners found as well as the estimate: the images are OpenCV's model.
  CHECK(rep.calibration.rms_px < 0.25);
  CHECK(e.fx == Approx(truth.intrinsics.fx).epsilon(0.01));
  CHECK(e.fy == Approx(truth.intrinsics.fy).epsilon(0.01));
  CHECK(std::abs(e.cx - truth.intrinsics.cx) < 3.0);
  CHECK(std::abs(e.cy - truth.intrinsics.cy) < 3.0);
  // The lens: undistorting moves every pixel the boards covered as the true lens does, to
  // within a pixel; a pinhole model would leave them up to 10 px off.
  CHECK(calibration::maxLensDifferencePx(rep.calibration, truth, corners) < 1.0);
  common::CameraCalibration pinhole = truth;
  pinhole.distortion = {};
  CHECK(calibration::maxLensDifferencePx(pinhole, truth, corners) > 10.0);
  // Fewer views than the minimum: an error naming the count.
  CHECK_THROWS_WITH(calibration::calibrateCamera({s.images[0], s.images[1]}, {}, {}),
                    Catch::Contains("found in 2 of 2"));
}

TEST_CASE("undistortion round trip: undistorted images are pinhole images", "[calibration]") {
  sim::World w = sim::loadWorld("tiny");
  sim::applyCameraProfile(w, sim::SensorProfile::kRealistic);
  const sim::CameraModel& cam = w.explorer_camera;
  const common::CameraCalibration truth = sim::trueCalibration(cam);
  const common::CameraIntrinsics k = common::undistortedIntrinsics(truth);
  const common::Undistorter undistort(truth, k);
  // Every pixel of the undistorted image comes from inside the original (alpha 0).
  const cv::Mat white(truth.height, truth.width, CV_8UC1, cv::Scalar(255));
  double lo = 0;
  cv::minMaxLoc(undistort(white), &lo);
  CHECK(lo == 255.0);
  // Points: through the lens and back.
  const cv::Matx33d K(truth.intrinsics.fx, 0, truth.intrinsics.cx, 0, truth.intrinsics.fy,
                      truth.intrinsics.cy, 0, 0, 1);
  const cv::Matx33d P(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<cv::Point3d> rays;
  std::vector<cv::Point2d> ideal;
  for (double v = 0; v < truth.height; v += 20)
    for (double u = 0; u < truth.width; u += 20) {
      ideal.emplace_back(u, v);
      rays.emplace_back((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
    }
  std::vector<cv::Point2d> lens, back;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Mat(truth.distortion),
                    lens);
  cv::undistortPoints(
      lens, back, K, cv::Mat(truth.distortion), cv::noArray(), P,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
  double worst = 0;
  for (size_t i = 0; i < ideal.size(); ++i) worst = std::max(worst, cv::norm(back[i] - ideal[i]));
  CHECK(worst < 1e-3);
  // Images: a board's corners in the undistorted image are where the pinhole camera k puts
  // them, not in the image as taken.
  const sim::Chessboard board;
  const auto placements = sim::chessboardPlacements(w.explorer_start, cam, board, 8, 5);
  const auto images =
      sim::renderChessboardViews(w, w.explorer_start, cam, board, placements, {}, nullptr);
  const sim::CameraPose3 pose = sim::trueCameraPose(w.explorer_start, cam);
  const calibration::ChessboardPattern pattern;
  const auto obj = calibration::boardPoints(pattern);
  double sum2 = 0, raw_worst = 0;
  int n = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    const auto flat = calibration::findChessboard(undistort(images[i]), pattern);
    const auto raw = calibration::findChessboard(images[i], pattern);
    if (!flat || !raw) continue;
    const Eigen::Vector3d t = pose.rotation.transpose() * (placements[i].origin - pose.position);
    const Eigen::Matrix3d r = pose.rotation.transpose() * placements[i].rotation;
    cv::Matx33d rm;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) rm(a, b) = r(a, b);
    cv::Vec3d rvec;
    cv::Rodrigues(rm, rvec);
    std::vector<cv::Point2f> expected;
    cv::projectPoints(obj, rvec, cv::Vec3d(t.x(), t.y(), t.z()), P, cv::noArray(), expected);
    // The board looks the same turned by 180 deg: corners may be numbered from either end.
    if (cv::norm(flat->front() - expected.front()) > cv::norm(flat->back() - expected.front()))
      std::reverse(expected.begin(), expected.end());
    for (size_t c = 0; c < obj.size(); ++c) {
      sum2 += std::pow(cv::norm((*flat)[c] - expected[c]), 2);
      ++n;
    }
    const bool same_end =
        cv::norm(raw->front() - expected.front()) < cv::norm(raw->back() - expected.front());
    for (size_t c = 0; c < obj.size(); ++c) {
      const cv::Point2f q = same_end ? (*raw)[c] : (*raw)[obj.size() - 1 - c];
      raw_worst = std::max(raw_worst, static_cast<double>(cv::norm(q - expected[c])));
    }
  }
  INFO(n << " corners");
  CHECK(n >= 6 * 54);
  CHECK(std::sqrt(sum2 / n) < 0.2);
  CHECK(raw_worst > 5.0);
}
