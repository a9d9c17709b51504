// Images of a distorting lens: the localizer undistorts them with the map's calibration into the
// pinhole camera the map was learned in, and learning undistorts training images the same way.
#include <catch2/catch.hpp>
#include <cmath>

#include "common/angle.h"
#include "landmarks/map_file.h"
#include "learning/training_set.h"
#include "sim/camera_errors.h"
#include "sim/camera_renderer.h"
#include "sim/chessboard_views.h"
#include "tests/localization/test_localization_fixture.h"

using namespace tether;
using tether::common::Pose2;

namespace {

// The lab map's camera with the realistic lens (distortion and principal point only).
sim::CameraModel lensCamera(const sim::World& w) {
  sim::CameraModel m = w.explorer_camera;
  const sim::CameraErrors real = sim::realisticCameraErrors(m.width, m.height);
  m.errors.distortion = real.distortion;
  m.errors.principal_offset_px = real.principal_offset_px;
  return m;
}

}  // namespace

TEST_CASE("a map with the lens's calibration localizes the lens's images as pinhole ones",
          "[landmarks][localization][calibration]") {
  const auto& f = testing::labMap();
  const sim::CameraModel lens = lensCamera(f.world);
  landmarks::LandmarkMap calibrated = f.map;
  calibrated.calibration = sim::trueCalibration(lens);
  // Through the map file, as a learned map would come.
  const localization::MapLocalizer with(
      landmarks::parseMap(landmarks::serializeMap(calibrated), "calibrated.tlm"));
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> ux(1.6, 2.4), uy(1.6, 2.4);
  double err_with = 0, err_pinhole = 0, err_without = 0;
  int ok_with = 0, ok_pinhole = 0, ok_without = 0;
  const int n = 6;
  for (int i = 0; i < n; ++i) {
    const Pose2 truth(ux(rng), uy(rng), f.theta);
    sim::RenderEffects fx;
    fx.noise_sigma = 2.0;
    const cv::Mat distorted = sim::renderCamera(f.world, truth, lens, {}, fx, &rng);
    const cv::Mat pinhole = testing::renderAt(f.world, truth, &rng);
    auto score = [&](const localization::MapLocalizer& loc, const cv::Mat& img, double* sum,
                     int* ok) {
      const auto r = loc.localize(img);
      if (!r.accepted) return;
      *sum += std::hypot(r.pose.x - truth.x, r.pose.y - truth.y);
      ++*ok;
    };
    score(with, distorted, &err_with, &ok_with);
    score(*f.localizer, pinhole, &err_pinhole, &ok_pinhole);
    score(*f.localizer, distorted, &err_without, &ok_without);
  }
  const double mean_with = ok_with ? err_with / ok_with : 1e9;
  const double mean_pinhole = ok_pinhole ? err_pinhole / ok_pinhole : 1e9;
  const double mean_without = ok_without ? err_without / ok_without : 1e9;
  INFO("accepted / mean error: calibrated "
       << ok_with << " / " << mean_with << " m, pinhole " << ok_pinhole << " / " << mean_pinhole
       << " m, lens ignored " << ok_without << " / " << mean_without << " m");
  CHECK(ok_with >= n - 1);
  CHECK(ok_with >= ok_pinhole - 1);
  CHECK(mean_with < mean_pinhole + 0.02);
  CHECK(mean_with < 0.05);
  // Ignoring the lens is worse: fewer images placed, or placed farther off.
  CHECK((ok_without < ok_with || mean_without > mean_with + 0.01));
}

TEST_CASE("training images are undistorted into the calibration's pinhole camera",
          "[landmarks][calibration]") {
  const auto& f = testing::labMap();
  const sim::CameraModel lens = lensCamera(f.world);
  const common::CameraCalibration cal = sim::trueCalibration(lens);
  learning::TrainingSet set;
  learning::TrainingImage ti;
  ti.pose = Pose2(2.0, 2.0, f.theta);
  ti.image = sim::renderCamera(f.world, ti.pose, lens, {}, {}, nullptr);
  ti.source = "view";
  set.images.push_back(ti);
  learning::undistortTrainingSet(set, cal);
  REQUIRE(set.calibration);
  const common::CameraIntrinsics k = common::undistortedIntrinsics(cal);
  CHECK(set.camera.fx == k.fx);
  CHECK(set.camera.cx == k.cx);
  // The undistorted image is the pinhole camera k's view: compare with a render through it.
  sim::CameraModel pin = f.world.explorer_camera;
  pin.hfov = 2.0 * std::atan(0.5 * pin.width / k.fx);
  pin.errors.principal_offset_px = {k.cx - 0.5 * (pin.width - 1), k.cy - 0.5 * (pin.height - 1)};
  const cv::Mat expected = sim::renderCamera(f.world, ti.pose, pin, {}, {}, nullptr);
  cv::Mat d;
  cv::absdiff(set.images[0].image, expected, d);
  // Two resamplings of one scene: equal but for interpolation at texture edges.
  CHECK(cv::mean(d)[0] < 4.0);
  cv::Mat raw_d;
  cv::absdiff(ti.image, expected, raw_d);
  CHECK(cv::mean(raw_d)[0] > 3.0 * cv::mean(d)[0]);
  CHECK_THROWS_AS(learning::undistortTrainingSet(set, cal), learning::TrainingSetError);
}
