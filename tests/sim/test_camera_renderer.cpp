#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/angle.h"
#include "common/target_geometry.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"

using tether::common::deg2rad;
using tether::common::Pose2;
using namespace tether::sim;

namespace {

// A dark room with one bright plain wall panel from (4, -0.5) to (4, 1.0), 1.2 m high, in front
// of a camera at the origin looking along +x.
World panelWorld() {
  return worldFromYaml(R"(
appearance: {floor_intensity: 0.1, ceiling_intensity: 0.1, floor_tile: 0, ceiling_lights: false}
walls:
  - {a: [-5, -5], b: [5, -5], intensity: 0.1}
  - {a: [5, -5], b: [5, 5], intensity: 0.1}
  - {a: [5, 5], b: [-5, 5], intensity: 0.1}
  - {a: [-5, 5], b: [-5, -5], intensity: 0.1}
  - {a: [4, -0.5], b: [4, 1.0], height: 1.2, intensity: 1.0}
rooms:
  - {name: r, polygon: [[-5, -5], [5, -5], [5, 5], [-5, 5]], base_station: [0, 0, 0]}
base: {start: [0, 0, 0]}
explorer: {start: [-2, -2, 0]}
)",
                       "panel.yaml");
}

}  // namespace

TEST_CASE("projectPoint follows the pinhole model exactly", "[sim][camera]") {
  CameraModel m;  // 320x240, 60°
  const auto k = m.intrinsics();
  CHECK(k.fx == Approx(160.0 / std::tan(deg2rad(30.0))));
  CHECK(k.cx == Approx(159.5));
  CHECK(k.cy == Approx(119.5));
  const Pose2 cam(1.0, 2.0, deg2rad(90.0));  // looking along +y
  // On the optical axis.
  auto p = projectPoint(cam, m, {1.0, 5.0, m.height_m});
  REQUIRE(p);
  CHECK(p->x() == Approx(k.cx));
  CHECK(p->y() == Approx(k.cy));
  // 1 m to the right (world +x when looking along +y) and 0.5 m up at 4 m depth.
  p = projectPoint(cam, m, {2.0, 6.0, m.height_m + 0.5});
  REQUIRE(p);
  CHECK(p->x() == Approx(k.cx + k.fx * 1.0 / 4.0));
  CHECK(p->y() == Approx(k.cy - k.fy * 0.5 / 4.0));
  // Behind the camera.
  CHECK_FALSE(projectPoint(cam, m, {1.0, 1.0, 0.3}));
  // The image corner rays span the field of view.
  const double edge = std::tan(0.5 * m.hfov);
  p = projectPoint(Pose2(0, 0, 0), m, {1.0, -edge, m.height_m});
  CHECK(p->x() == Approx(m.width - 0.5));
  // Tilt up by 10°: a point on the tilted axis lands on the principal point.
  m.tilt = deg2rad(10.0);
  p = projectPoint(Pose2(0, 0, 0), m, {3.0, 0.0, m.height_m + 3.0 * std::tan(m.tilt)});
  CHECK(p->x() == Approx(k.cx));
  CHECK(p->y() == Approx(k.cy));
}

TEST_CASE("rendered wall panel edges land on the projected pixels", "[sim][camera]") {
  const World w = panelWorld();
  CameraModel m;
  const Pose2 cam(0, 0, deg2rad(5.0));
  const cv::Mat img = renderCamera(w, cam, m, {}, {}, nullptr);
  REQUIRE(img.cols == 320);
  REQUIRE(img.rows == 240);
  const auto left = projectPoint(cam, m, {4.0, 1.0, 0.6});
  const auto right = projectPoint(cam, m, {4.0, -0.5, 0.6});
  const auto top = projectPoint(cam, m, {4.0, 0.2, 1.2});
  const auto bottom = projectPoint(cam, m, {4.0, 0.2, 0.0});
  REQUIRE(left);
  REQUIRE(right);
  // Along the row through the panel's middle, bright pixels span exactly the projected columns.
  const int row = static_cast<int>(std::lround(0.5 * (top->y() + bottom->y())));
  int first = -1, last = -1;
  for (int u = 0; u < img.cols; ++u) {
    if (img.at<uint8_t>(row, u) > 150) {
      if (first < 0) first = u;
      last = u;
    }
  }
  CHECK(first == static_cast<int>(std::ceil(left->x())));
  CHECK(last == static_cast<int>(std::floor(right->x())));
  // Down the column through the panel: bright rows between the projected top and bottom edges.
  const int col = static_cast<int>(std::lround(projectPoint(cam, m, {4.0, 0.2, 0.6})->x()));
  first = last = -1;
  for (int v = 0; v < img.rows; ++v) {
    if (img.at<uint8_t>(v, col) > 150) {
      if (first < 0) first = v;
      last = v;
    }
  }
  CHECK(std::abs(first - top->y()) <= 1.0);
  CHECK(std::abs(last - bottom->y()) <= 1.0);
}

TEST_CASE("renders are repeatable for a seed and change with gain, noise and blur",
          "[sim][camera]") {
  const World w = loadWorld("tiny");
  CameraModel m;
  const Pose2 cam(0.5, 0.8, 0.2);
  RobotBody ex;
  ex.pose = Pose2(1.6, 1.0, 0.0);
  ex.helix_target = true;
  RenderEffects fx;
  fx.noise_sigma = 3.0;
  std::mt19937_64 r1(5), r2(5);
  const cv::Mat a = renderCamera(w, cam, m, {ex}, fx, &r1);
  const cv::Mat b = renderCamera(w, cam, m, {ex}, fx, &r2);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0.0);
  const cv::Mat clean = renderCamera(w, cam, m, {ex}, {}, nullptr);
  cv::Mat diff;
  cv::absdiff(a, clean, diff);
  CHECK(cv::mean(diff)[0] > 1.5);
  CHECK(cv::mean(diff)[0] < 4.0);
  RenderEffects bright;
  bright.gain = 1.2;
  CHECK(cv::mean(renderCamera(w, cam, m, {ex}, bright, nullptr))[0] > 1.1 * cv::mean(clean)[0]);
  // Textured walls: the image is far from flat.
  cv::Scalar mean, sd;
  cv::meanStdDev(clean, mean, sd);
  CHECK(sd[0] > 25.0);
  RenderEffects blur;
  blur.blur_px = 9;
  // Motion blur is a horizontal box filter of blur_px over the sharp image.
  const cv::Mat blurred = renderCamera(w, cam, m, {ex}, blur, nullptr);
  cv::Mat expected;
  cv::blur(clean, expected, cv::Size(9, 1), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  CHECK(cv::norm(blurred, expected, cv::NORM_INF) <= 1.0);
  CHECK(cv::norm(blurred, clean, cv::NORM_L1) > 3.0 * blurred.total());
  // A camera looking nearly straight up has no level view to be resampled from.
  m.tilt = deg2rad(80.0);
  CHECK_THROWS_AS(renderCamera(w, cam, m, {}, {}, nullptr), std::invalid_argument);
}

TEST_CASE("the helix target appears where its stripes project", "[sim][camera]") {
  const World w = panelWorld();
  CameraModel m;
  m.width = 640;
  m.height = 480;
  m.height_m = 0.5;
  const Pose2 cam(0, 0, 0);
  RobotBody ex;
  ex.pose = Pose2(2.0, 0.0, 0.0);
  ex.helix_target = true;
  const cv::Mat img = renderCamera(w, cam, m, {ex}, {}, nullptr);
  const tether::common::HelixTarget h;
  // The cylinder's front point (facing the camera) lies at x = 2 - r.
  const int col = static_cast<int>(
      std::lround(projectPoint(cam, m, Eigen::Vector3d(2.0 - h.radius, 0, 0.4))->x()));
  for (const auto& s : h.stripes) {
    const double z = 0.5 * (s[0] + s[1]);
    const int row = static_cast<int>(
        std::lround(projectPoint(cam, m, Eigen::Vector3d(2.0 - h.radius, 0, z))->y()));
    INFO("stripe at " << z);
    CHECK(img.at<uint8_t>(row, col) < 60);
  }
  // Between the first two stripes the cylinder is white.
  const double zg = 0.5 * (h.stripes[0][1] + h.stripes[1][0]);
  const int row = static_cast<int>(
      std::lround(projectPoint(cam, m, Eigen::Vector3d(2.0 - h.radius, 0, zg))->y()));
  CHECK(img.at<uint8_t>(row, col) > 150);
}
