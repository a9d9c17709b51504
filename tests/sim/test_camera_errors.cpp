// The simulated camera's photometric error sources against their settings, the world-file keys
// and the sensor profiles.
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "common/angle.h"
#include "common/param_reader.h"
#include "sim/camera_errors.h"
#include "sim/camera_optics.h"
#include "sim/camera_renderer.h"
#include "sim/simulation.h"
#include "sim/world.h"

using tether::common::deg2rad;
using tether::common::Pose2;
using namespace tether::sim;

namespace {

double blockMean(const cv::Mat& img, int u, int v, int half) {
  const cv::Rect r(u - half, v - half, 2 * half + 1, 2 * half + 1);
  cv::Mat f;
  img(r).convertTo(f, CV_64F);
  return cv::mean(f)[0];
}

}  // namespace

TEST_CASE("vignetting darkens the corners by the configured fraction", "[sim][camera]") {
  const World w = loadWorld("tiny");
  CameraModel ideal = w.explorer_camera, vig = ideal;
  vig.errors.vignetting = 0.3;
  const Pose2 cam(0.6, 1.0, 0.1);
  RenderEffects fx;
  fx.gain = 0.8;  // nothing saturates
  const cv::Mat a = renderCamera(w, cam, ideal, {}, fx, nullptr);
  const cv::Mat b = renderCamera(w, cam, vig, {}, fx, nullptr);
  // The farthest corner from the (centred) principal point: 1 - 0.3; the centre: 1.
  const double centre = blockMean(b, 160, 120, 3) / blockMean(a, 160, 120, 3);
  CHECK(centre == Approx(1.0).margin(0.02));
  for (auto [u, v] : {std::pair{3, 3}, {316, 3}, {3, 236}, {316, 236}}) {
    // Ratio of means over a 7x7 block 3 px from the corner: r^2 / r_max^2 = 0.96 there.
    const double expected = 1.0 - 0.3 * (std::pow(u - 159.5, 2) + std::pow(v - 119.5, 2)) /
                                      (159.5 * 159.5 + 119.5 * 119.5);
    INFO("corner at " << u << ", " << v);
    CHECK(blockMean(b, u, v, 3) / blockMean(a, u, v, 3) == Approx(expected).margin(0.03));
  }
  // The factor map itself: exactly 1 - vignetting at the far corner.
  const auto rays = pixelRays(vig);
  CHECK(rays->vignetting.at<float>(0, 0) == Approx(0.7).margin(1e-6));
  CHECK(rays->vignetting.at<float>(120, 160) == Approx(1.0).margin(1e-4));
}

TEST_CASE("automatic exposure drives the metered mean to its target in 1/3-stop steps",
          "[sim][camera]") {
  World w = loadWorld("tiny");
  CameraModel m = w.explorer_camera;
  m.errors.exposure.enabled = true;
  const Pose2 cam(0.6, 1.0, 0.1);
  auto metered = [](const cv::Mat& img) {
    const cv::Rect c(img.cols / 4, img.rows / 4, img.cols / 2, img.rows / 2);
    return 0.6 * cv::mean(img(c))[0] + 0.4 * cv::mean(img)[0];
  };
  const cv::Mat bright = renderCamera(w, cam, m, {}, {}, nullptr);
  w.appearance.light_intensity = 0.4;  // the room much darker
  const cv::Mat dark = renderCamera(w, cam, m, {}, {}, nullptr);
  m.errors.exposure.enabled = false;
  const cv::Mat dark_fixed = renderCamera(w, cam, m, {}, {}, nullptr);
  // Within half a step (2^(1/6) = 12 %) of the target, whatever the light; saturated pixels
  // (the ceiling lamps) clip and lower the metered value a little more.
  CHECK(metered(bright) == Approx(118.0).epsilon(0.15));
  CHECK(metered(dark) == Approx(118.0).epsilon(0.15));
  CHECK(metered(dark_fixed) < 0.6 * metered(dark));
  // The gain it chose is a whole number of 1/3 stops: the ratio of two images of one view,
  // over the pixels that neither clip nor drown in quantization.
  double sa = 0, sb = 0;
  for (int v = 0; v < dark.rows; ++v)
    for (int u = 0; u < dark.cols; ++u) {
      const int a = dark.at<uint8_t>(v, u), b = dark_fixed.at<uint8_t>(v, u);
      if (a < 250 && b > 20) {
        sa += a;
        sb += b;
      }
    }
  const double stops = 3.0 * std::log2(sa / sb);
  CHECK(stops > 2.5);
  CHECK(std::abs(stops - std::round(stops)) < 0.08);
}

TEST_CASE(
    "the camera's JPEG compression is lossy by about its quality, and Simulation sends its "
    "bytes",
    "[sim][camera]") {
  World w = loadWorld("tiny");
  CameraModel m = w.explorer_camera;
  const Pose2 cam(0.6, 1.0, 0.1);
  const cv::Mat raw = renderCamera(w, cam, m, {}, {}, nullptr);
  m.errors.jpeg_quality = 75;
  const cv::Mat jpeg = renderCamera(w, cam, m, {}, {}, nullptr);
  const double psnr = cv::PSNR(raw, jpeg);
  CHECK(psnr > 30.0);  // quality 75 on textured 320x240 images
  CHECK(psnr < 45.0);  // but not lossless
  m.errors.jpeg_quality = 20;
  CHECK(cv::PSNR(raw, renderCamera(w, cam, m, {}, {}, nullptr)) < psnr - 2.0);

  w.explorer_camera.errors.jpeg_quality = 75;
  Simulation sim(w);
  std::vector<uint8_t> bytes;
  const cv::Mat delivered = sim.renderExplorerCamera(&bytes);
  REQUIRE(bytes.size() > 2);
  CHECK(bytes[0] == 0xFF);
  CHECK(bytes[1] == 0xD8);
  CHECK(cv::norm(cv::imdecode(bytes, cv::IMREAD_GRAYSCALE), delivered, cv::NORM_INF) == 0.0);
  w.explorer_camera.errors.jpeg_quality = 0;
  Simulation lossless(w);
  lossless.renderExplorerCamera(&bytes);
  CHECK(bytes.empty());
}

TEST_CASE("per-image rocking tilts each image differently, the floor the same at one place",
          "[sim][camera]") {
  const World w = loadWorld("tiny");
  CameraModel m = w.explorer_camera;
  m.errors.rocking.floor_tilt = deg2rad(1.0);
  const Pose2 cam(0.6, 1.0, 0.1);
  // The floor alone: the same image every time (no noise).
  std::mt19937_64 r1(3), r2(4);
  CHECK(cv::norm(renderCamera(w, cam, m, {}, {}, &r1), renderCamera(w, cam, m, {}, {}, &r2),
                 cv::NORM_INF) == 0.0);
  m.errors.rocking.per_image = deg2rad(1.0);
  CHECK(cv::norm(renderCamera(w, cam, m, {}, {}, &r1), renderCamera(w, cam, m, {}, {}, &r2),
                 cv::NORM_L1) > 5.0 * 320 * 240);
}

TEST_CASE("camera error keys: read, checked, and kept by the profiles", "[sim][camera]") {
  const std::string base = R"(
rooms:
  - {name: r, polygon: [[0, 0], [3, 0], [3, 3], [0, 3]], base_station: [1, 1, 0]}
walls:
  - {a: [0, 0], b: [3, 0]}
base: {start: [1, 1, 0]}
explorer: {start: [2, 2, 0]}
)";
  World w = worldFromYaml(base + R"(
explorer_camera:
  tilt_deg: 2
  distortion: {k1: -0.2, k2: 0.05}
  vignetting: 0.25
  jpeg_quality: 0
  mount_error: {yaw_deg: 0.5, x: 0.004}
  rocking: {floor_tilt_deg: 0.5, per_image_deg: 0.2, wavelength_m: 2, seed: 9}
  auto_exposure: {target: 100, step_ev: 0}
  rolling_shutter_s: 0.02
  principal_point_offset_px: [3, -2]
)",
                          "keys.yaml");
  const CameraErrors& e = w.explorer_camera.errors;
  CHECK(w.explorer_camera.tilt == Approx(deg2rad(2.0)));
  CHECK(e.distortion.k1 == -0.2);
  CHECK(e.distortion.k2 == 0.05);
  CHECK(e.vignetting == 0.25);
  CHECK(e.mount.yaw == Approx(deg2rad(0.5)));
  CHECK(e.mount.x == 0.004);
  CHECK(e.rocking.seed == 9);
  CHECK(e.exposure.enabled);
  CHECK(e.exposure.target == 100);
  CHECK(e.rolling_shutter_s == 0.02);
  CHECK(e.principal_offset_px.x() == 3);
  CHECK_FALSE(w.base_camera.errors.any());

  // Realistic fills in every source the file left alone; the file's own stay.
  applyCameraProfile(w, SensorProfile::kRealistic);
  CHECK(w.explorer_camera.errors.distortion.k1 == -0.2);
  CHECK(w.explorer_camera.errors.jpeg_quality == 0);
  CHECK(w.explorer_camera.errors.vignetting == 0.25);
  const CameraErrors real = realisticCameraErrors(640, 480);
  CHECK(w.base_camera.errors.distortion.k1 == real.distortion.k1);
  CHECK(w.base_camera.errors.jpeg_quality == 75);
  CHECK(w.base_camera.errors.principal_offset_px.x() == Approx(22.78).margin(0.01));
  CHECK(realisticCameraErrors(320, 240).principal_offset_px.x() == Approx(11.39).margin(0.01));
  CameraErrors none = real;
  for (CameraErrorSource s : cameraErrorSources()) {
    INFO(cameraErrorSourceName(s));
    CHECK(none.any());
    turnOff(none, s);
    CHECK(cameraErrorSourceFromName(cameraErrorSourceName(s)) == s);
  }
  CHECK_FALSE(none.any());
  // Ideal turns off what the file did not set.
  applyCameraProfile(w, SensorProfile::kIdeal);
  CHECK_FALSE(w.base_camera.errors.any());
  CHECK(w.explorer_camera.errors.vignetting == 0.25);

  // An ideal world is today's exact pinhole: the profile changes no pixel.
  World tiny = loadWorld("tiny");
  const cv::Mat before =
      renderCamera(tiny, Pose2(0.6, 1.0, 0.1), tiny.explorer_camera, {}, {}, nullptr);
  applyCameraProfile(tiny, SensorProfile::kIdeal);
  CHECK(cv::norm(before,
                 renderCamera(tiny, Pose2(0.6, 1.0, 0.1), tiny.explorer_camera, {}, {}, nullptr),
                 cv::NORM_INF) == 0.0);

  using tether::common::ParamError;
  CHECK_THROWS_WITH(worldFromYaml(base + "explorer_camera: {distortion: {k4: 0.1}}\n", "k.yaml"),
                    Catch::Contains("k4"));
  CHECK_THROWS_WITH(worldFromYaml(base + "base_camera: {vignetting: 1.5}\n", "v.yaml"),
                    Catch::Contains("vignetting"));
  CHECK_THROWS_WITH(
      worldFromYaml(base + "explorer_camera: {principal_point_offset_px: [1]}\n", "p.yaml"),
      Catch::Contains("principal_point_offset_px"));
  CHECK_THROWS_AS(cameraErrorSourceFromName("lens"), std::invalid_argument);
}
