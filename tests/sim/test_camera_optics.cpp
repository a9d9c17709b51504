// The simulated camera's geometry: tilt, roll, mount error and lens distortion in rendered
// images against independent projections (cv::projectPoints) of known 3-D points.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calibration/chessboard_calibration.h"
#include "common/angle.h"
#include "sim/camera_errors.h"
#include "sim/camera_optics.h"
#include "sim/camera_renderer.h"
#include "sim/chessboard_views.h"
#include "sim/floor_rocking.h"
#include "sim/world.h"

using tether::common::deg2rad;
using tether::common::Pose2;
using namespace tether::sim;
namespace fs = std::filesystem;

namespace {

// A dark room whose wall x = 3 is bright and carries small black squares (posters of a black
// texture) at known places: their centres are the known 3-D points.
struct MarkerWorld {
  World world;
  std::vector<Eigen::Vector3d> centres;
};

MarkerWorld markerWorld() {
  const fs::path dir = fs::temp_directory_path() / "tether_test_markers";
  fs::create_directories(dir);
  cv::imwrite((dir / "black.png").string(), cv::Mat(8, 8, CV_8UC1, cv::Scalar(0)));
  std::string posters;
  MarkerWorld m;
  // Along the wall from a = (3, 2) towards b = (3, -2): at = 2 - y. One poster per column
  // range (the renderer shows one poster at a place along a wall).
  for (int i = 0; i < 12; ++i) {
    const double y = -1.1 + 0.2 * i, z = 0.15 + 0.35 * (i % 3);
    const double at = 2.0 - y - 0.04, bottom = z - 0.04;
    posters += "{at: " + std::to_string(at) + ", width: 0.08, bottom: " + std::to_string(bottom) +
               ", height: 0.08, texture: black.png}, ";
    m.centres.emplace_back(3.0, y, z);
  }
  posters.resize(posters.size() - 2);
  m.world = worldFromYaml("texture_dir: " + dir.string() + R"(
appearance: {floor_intensity: 0.05, ceiling_intensity: 0.05, floor_tile: 0, ceiling_lights: false}
walls:
  - {a: [3, 2], b: [3, -2], height: 2.5, intensity: 0.9, posters: [)" +
                              posters + R"(]}
  - {a: [3, -2], b: [-3, -2], height: 2.5, intensity: 0.05}
  - {a: [-3, -2], b: [-3, 2], height: 2.5, intensity: 0.05}
  - {a: [-3, 2], b: [3, 2], height: 2.5, intensity: 0.05}
rooms:
  - {name: r, polygon: [[-3, -2], [3, -2], [3, 2], [-3, 2]], base_station: [-1, 0, 0]}
base: {start: [-1, 0, 0]}
explorer: {start: [-2, 1, 0]}
)",
                          "markers.yaml");
  return m;
}

// Darkness-weighted centroid of the pixels within `r` of `at` that are darker than the wall.
std::optional<Eigen::Vector2d> darkCentroid(const cv::Mat& img, const Eigen::Vector2d& at, int r) {
  double sw = 0, su = 0, sv = 0;
  for (int v = static_cast<int>(at.y()) - r; v <= static_cast<int>(at.y()) + r; ++v)
    for (int u = static_cast<int>(at.x()) - r; u <= static_cast<int>(at.x()) + r; ++u) {
      if (u < 0 || v < 0 || u >= img.cols || v >= img.rows) return std::nullopt;
      const double w = std::max(0.0, 150.0 - img.at<uint8_t>(v, u));
      sw += w;
      su += w * u;
      sv += w * v;
    }
  if (sw <= 0) return std::nullopt;
  return Eigen::Vector2d(su / sw, sv / sw);
}

// Largest distance between the rendered markers and their projections through the true camera.
// The renderer samples walls at pixel centres (no anti-aliasing), so the centroid of a hard-edged
// square is only good to half a pixel.
double markerError(const MarkerWorld& m, const Pose2& camera, const CameraModel& model, int* seen) {
  const cv::Mat img = renderCamera(m.world, camera, model, {}, {}, nullptr);
  const CameraPose3 pose = trueCameraPose(camera, model);
  double worst = 0;
  *seen = 0;
  for (const auto& c : m.centres) {
    const auto p = projectPoint(pose, model, c);
    if (!p || p->x() < 12 || p->y() < 12 || p->x() > model.width - 13 || p->y() > model.height - 13)
      continue;
    const auto q = darkCentroid(img, *p, 10);
    INFO("at " << p->transpose());
    REQUIRE(q);
    worst = std::max(worst, (*q - *p).norm());
    ++*seen;
  }
  return worst;
}

}  // namespace

TEST_CASE("the nominal 3-D pose projects as the level pinhole with tilt", "[sim][camera]") {
  CameraModel m;
  m.tilt = deg2rad(7.0);
  const Pose2 cam(0.4, -0.3, deg2rad(25.0));
  for (const Eigen::Vector3d& p :
       std::vector<Eigen::Vector3d>{Eigen::Vector3d(3, 1, 0.2), Eigen::Vector3d(2, -0.5, 1.4),
                                    Eigen::Vector3d(4, 2.5, 0.35)}) {
    const auto a = projectPoint(cam, m, p);
    const auto b = projectPoint(nominalCameraPose(cam, m), m, p);
    REQUIRE(a);
    REQUIRE(b);
    CHECK((*a - *b).norm() < 1e-9);
  }
  // With no errors the true pose is the nominal one.
  const CameraPose3 t = trueCameraPose(cam, m), n = nominalCameraPose(cam, m);
  CHECK((t.rotation - n.rotation).norm() < 1e-12);
  CHECK((t.position - n.position).norm() < 1e-12);
}

TEST_CASE("a tilted, rolled, mis-mounted camera renders known points where they project",
          "[sim][camera]") {
  const MarkerWorld m = markerWorld();
  const Pose2 cam(0.0, 0.1, deg2rad(2.0));
  CameraModel model;
  int seen = 0;
  // Level: the markers' centroids are where the pinhole puts them.
  CHECK(markerError(m, cam, model, &seen) < 0.55);
  CHECK(seen == 12);
  SECTION("tilt and roll") {
    model.tilt = deg2rad(4.0);
    model.errors.mount.roll = deg2rad(3.0);
    const double e = markerError(m, cam, model, &seen);
    CHECK(seen >= 10);
    CHECK(e < 0.6);
    // The roll is visible: the nominal projection misses by pixels.
    const auto p = projectPoint(nominalCameraPose(cam, model), model, m.centres[0]);
    const auto q = projectPoint(trueCameraPose(cam, model), model, m.centres[0]);
    CHECK((*p - *q).norm() > 3.0);
  }
  SECTION("mount error and a rocking floor") {
    model.errors.mount = {0.01, -0.01, 0.01, deg2rad(1.0), deg2rad(-1.0), deg2rad(1.0)};
    model.errors.rocking.floor_tilt = deg2rad(1.0);
    CHECK(markerError(m, cam, model, &seen) < 0.6);
    CHECK(seen >= 10);
  }
  SECTION("lens distortion and principal point") {
    model.errors = realisticCameraErrors(model.width, model.height);
    // Geometry only: the photometric sources would move a centroid of dark pixels too.
    for (auto s : {CameraErrorSource::kVignetting, CameraErrorSource::kExposure,
                   CameraErrorSource::kJpeg, CameraErrorSource::kRocking})
      turnOff(model.errors, s);
    CHECK(markerError(m, cam, model, &seen) < 0.6);
    CHECK(seen >= 8);
  }
}

TEST_CASE("a known grid of points lands where OpenCV's model of the configured lens puts it",
          "[sim][camera]") {
  const World w = loadWorld("tiny");
  CameraModel model = w.explorer_camera;
  model.errors.distortion = realisticCameraErrors(320, 240).distortion;
  model.errors.principal_offset_px = {6.0, -3.0};
  SECTION("lens only") {}
  SECTION("lens, tilt, roll, mount error, rocking floor") {
    model.tilt = deg2rad(3.0);
    model.errors.mount = {0.01, -0.01, 0.01, deg2rad(1.0), deg2rad(-1.0), deg2rad(2.0)};
    model.errors.rocking.floor_tilt = deg2rad(1.0);
  }
  const Chessboard board;
  const Pose2 at = w.explorer_start;
  // The board is held where the nominal camera would see it; the true camera renders it.
  const auto placements = chessboardPlacements(at, model, board, 12, 7);
  REQUIRE(placements.size() == 12);
  const auto images = renderChessboardViews(w, at, model, board, placements, {}, nullptr);
  const CameraPose3 cam = trueCameraPose(at, model);
  const auto k = model.trueIntrinsics();
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const auto& d = model.errors.distortion;
  const cv::Vec<double, 5> D(d.k1, d.k2, d.p1, d.p2, d.k3);
  tether::calibration::ChessboardPattern pattern;
  double sum2 = 0, pinhole_worst = 0;
  std::vector<double> errors;
  int n = 0, found = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    const auto corners = tether::calibration::findChessboard(images[i], pattern);
    if (!corners) continue;
    ++found;
    // The board in the true camera's frame, projected by OpenCV with the configured lens.
    const Eigen::Matrix3d r = cam.rotation.transpose() * placements[i].rotation;
    const Eigen::Vector3d t = cam.rotation.transpose() * (placements[i].origin - cam.position);
    cv::Matx33d rm;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) rm(a, b) = r(a, b);
    cv::Vec3d rvec;
    cv::Rodrigues(rm, rvec);
    std::vector<cv::Point2f> expected, pinhole;
    const auto obj = tether::calibration::boardPoints(pattern);
    cv::projectPoints(obj, rvec, cv::Vec3d(t.x(), t.y(), t.z()), K, D, expected);
    cv::projectPoints(obj, rvec, cv::Vec3d(t.x(), t.y(), t.z()), K, cv::noArray(), pinhole);
    // A 9x6 board looks the same turned by 180 deg: a detector may number its corners from
    // either end.
    if (cv::norm(corners->front() - expected.front()) >
        cv::norm(corners->back() - expected.front())) {
      std::reverse(expected.begin(), expected.end());
      std::reverse(pinhole.begin(), pinhole.end());
    }
    for (size_t c = 0; c < obj.size(); ++c) {
      const double e = cv::norm((*corners)[c] - expected[c]);
      sum2 += e * e;
      errors.push_back(e);
      pinhole_worst =
          std::max(pinhole_worst, static_cast<double>(cv::norm((*corners)[c] - pinhole[c])));
      ++n;
    }
  }
  INFO("found in " << found << " views, " << n << " corners");
  // The boards were placed for the nominal camera: the true one sees a few of them cut off.
  CHECK(found >= 8);
  CHECK(std::sqrt(sum2 / n) < 0.15);
  // Corner detection on steeply tilted boards has its own outliers (one corner of 500 was 2 px
  // off where a 5x5 refinement window met the board's edge): 99 % are within 0.4 px.
  std::sort(errors.begin(), errors.end());
  CHECK(errors[errors.size() * 99 / 100] < 0.4);
  // The lens matters: without it the corners would be pixels away.
  CHECK(pinhole_worst > 5.0);
}

TEST_CASE("the floor's slope has the configured RMS and is the same at the same place",
          "[sim][camera]") {
  FloorRocking r;
  r.floor_tilt = deg2rad(0.8);
  const FloorSurface floor(r);
  double sx = 0, sy = 0;
  int n = 0;
  for (double x = 0; x < 20; x += 0.37)
    for (double y = 0; y < 20; y += 0.41) {
      const Eigen::Vector2d g = floor.slope(x, y);
      sx += g.x() * g.x();
      sy += g.y() * g.y();
      ++n;
    }
  const double rms = std::sqrt(0.5 * (sx + sy) / n);
  CHECK(rms == Approx(std::tan(r.floor_tilt)).epsilon(0.3));
  CHECK((floor.slope(1.3, 2.7) - FloorSurface(r).slope(1.3, 2.7)).norm() == 0.0);
  // The slope is the height's gradient.
  const double e = 1e-5;
  CHECK((floor.height(1.3 + e, 2.7) - floor.height(1.3 - e, 2.7)) / (2 * e) ==
        Approx(floor.slope(1.3, 2.7).x()).margin(1e-8));
  CameraModel m;
  m.errors.rocking = r;
  const Pose2 p(1.3, 2.7, 0.4);
  const double tilt =
      std::acos(trueCameraPose(p, m).rotation.col(1).dot(-Eigen::Vector3d::UnitZ()));
  CHECK(tilt == Approx(std::atan(floor.slope(1.3, 2.7).norm())).margin(1e-9));
}

TEST_CASE("a rolling shutter slants a vertical edge by the turn during the readout",
          "[sim][camera]") {
  const World w = worldFromYaml(R"(
appearance: {floor_intensity: 0.1, ceiling_intensity: 0.1, floor_tile: 0, ceiling_lights: false}
walls:
  - {a: [-5, -5], b: [5, -5], intensity: 0.1}
  - {a: [5, -5], b: [5, 5], intensity: 0.1}
  - {a: [5, 5], b: [-5, 5], intensity: 0.1}
  - {a: [-5, 5], b: [-5, -5], intensity: 0.1}
  - {a: [4, -0.5], b: [4, 1.0], height: 2.4, intensity: 1.0}
rooms:
  - {name: r, polygon: [[-5, -5], [5, -5], [5, 5], [-5, 5]], base_station: [0, 0, 0]}
base: {start: [0, 0, 0]}
explorer: {start: [-2, -2, 0]}
)",
                                "edge.yaml");
  CameraModel m;
  m.errors.rolling_shutter_s = 1.0 / 30.0;
  RenderEffects fx;
  fx.yaw_rate = 1.0;  // rad/s, turning left
  const cv::Mat img = renderCamera(w, Pose2(0, 0, 0), m, {}, fx, nullptr);
  // The panel's left edge (first bright pixel, sub-pixel by the grey level) in rows 10 and 135.
  auto edge = [](const cv::Mat& img, int v) {
    for (int u = 1; u < img.cols; ++u) {
      const double a = img.at<uint8_t>(v, u - 1), b = img.at<uint8_t>(v, u);
      const double mid = 0.5 * (25.0 + 255.0 * 0.9);
      if (a < mid && b >= mid) return u - 1 + (mid - a) / (b - a) - 0.5;
    }
    return -1.0;
  };
  const double shift = edge(img, 135) - edge(img, 10);
  // Later rows see the camera turned further left: the scene further right.
  const double expected = m.intrinsics().fx * 1.0 * m.errors.rolling_shutter_s * 125.0 / 239.0;
  CHECK(shift == Approx(expected).margin(0.5));
  fx.yaw_rate = 0.0;
  const cv::Mat still = renderCamera(w, Pose2(0, 0, 0), m, {}, fx, nullptr);
  CHECK(std::abs(edge(still, 135) - edge(still, 10)) < 0.2);
}
