// An image's attitude (common shift and roll of its features) from landmark residuals, the
// posterior's attitude nuisance, and the localizer's on views taken with the camera tilted or
// rolled.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "common/angle.h"
#include "learning/image_attitude.h"
#include "localization/map_localizer.h"
#include "localization/pose_posterior.h"
#include "tests/localization/test_localization_fixture.h"

using namespace tether::landmarks;
using namespace tether::localization;
using namespace tether::learning;
using tether::common::Pose2;

TEST_CASE("an image's shift and roll are recovered from its residuals despite wrong matches",
          "[landmarks][attitude]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 640.0), v(0.0, 480.0);
  std::normal_distribution<double> noise(0.0, 0.7);
  const Eigen::Vector2d centre(320.0, 240.0);
  ImageAttitude truth;
  truth.shift_px = {0.0, 5.0};
  truth.roll_rad = tether::common::deg2rad(0.6);
  std::vector<Eigen::Vector2d> uv, res;
  for (int j = 0; j < 30; ++j) {
    uv.emplace_back(u(rng), v(rng));
    res.push_back(truth.motion(uv.back(), centre) + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  // A common sideways motion (a heading error, or a step along a wall) is the models' to keep.
  for (auto& e : res) e.x() += 2.0;
  for (int j = 0; j < 5; ++j) res[j] += Eigen::Vector2d(25.0, -30.0);  // wrong matches
  const ImageAttitude a = fitImageAttitude(uv, res, centre);
  CHECK(a.support >= 24);
  CHECK(a.support <= 25);
  CHECK(a.shift_px.x() == 0.0);
  CHECK(std::abs(a.shift_px.y() - truth.shift_px.y()) < 0.5);
  CHECK(std::abs(a.roll_rad - truth.roll_rad) < tether::common::deg2rad(0.1));
  // Levelling undoes the motion.
  CHECK((a.level(uv[10] + truth.motion(uv[10], centre), centre) - uv[10]).norm() < 0.5);
  // Too few residuals: no attitude.
  const ImageAttitude none = fitImageAttitude({uv[0], uv[1]}, {res[0], res[1]}, centre);
  CHECK(none.support == 0);
  CHECK(none.shift_px.norm() == 0.0);
}

namespace {

// Eight north views of the lab map at random poses, each moved by the affine `warp` (the
// camera's attitude), localized by a localizer without the nuisance and one with it.
struct WarpedViews {
  int both_accepted = 0, accepted_without = 0, accepted_with = 0;
  double error_without = 0.0, error_with = 0.0;  // m, summed over the views both accepted
};

WarpedViews localizeWarped(const MapLocalizer& without, const MapLocalizer& with, uint64_t seed,
                           const cv::Mat& warp) {
  const auto& f = tether::testing::labMap();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(f.x_min + 0.1, f.x_max - 0.1),
      uy(f.y_min + 0.1, f.y_max - 0.1);
  WarpedViews w;
  for (int k = 0; k < 8; ++k) {
    const Pose2 truth(ux(rng), uy(rng), f.theta);
    cv::Mat image = tether::testing::renderAt(f.world, truth, &rng), warped;
    cv::warpAffine(image, warped, warp, image.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    LocalizeOptions o;
    o.heading_hint = f.theta;
    const auto a = without.localize(warped, o), b = with.localize(warped, o);
    w.accepted_without += a.accepted;
    w.accepted_with += b.accepted;
    if (!a.accepted || !b.accepted) continue;
    w.error_without += std::hypot(a.pose.x - truth.x, a.pose.y - truth.y);
    w.error_with += std::hypot(b.pose.x - truth.x, b.pose.y - truth.y);
    ++w.both_accepted;
  }
  return w;
}

}  // namespace

TEST_CASE("a view with the camera tilted is placed better with the tilt nuisance",
          "[localizer][attitude]") {
  const auto& f = tether::testing::labMap();
  LocalizerParams level_params, tilt_params;
  level_params.likelihood.tilt_sigma_deg = 0.0;
  tilt_params.likelihood.tilt_sigma_deg = 1.0;
  const MapLocalizer level(f.map, level_params), tilt(f.map, tilt_params);
  // A camera pitched down by about 0.8 degrees moves the whole image up by f tan(0.8 deg).
  const double shift = f.camera.fy * std::tan(tether::common::deg2rad(0.8));
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 0, 0, 1, -shift);
  const WarpedViews w = localizeWarped(level, tilt, 11, m);
  const int n = w.both_accepted;
  REQUIRE(n >= 5);
  INFO("mean error level " << w.error_without / n << " m, with tilt " << w.error_with / n << " m");
  CHECK(w.error_with < 0.7 * w.error_without);
  CHECK(w.error_with / n < 0.03);
}

TEST_CASE("the posterior recovers a view's tilt and roll from its matches",
          "[localizer][attitude]") {
  const auto& f = tether::testing::labMap();
  const MapLocalizer& loc = *f.localizer;
  const ViewAttitudePrior prior = loc.attitudePrior();
  REQUIRE(prior.tilt_sigma_px > 0.0);
  REQUIRE(prior.roll_sigma_rad > 0.0);
  ViewAttitude truth;
  truth.shift_px = 3.0;
  truth.roll_rad = tether::common::deg2rad(0.8);
  const Eigen::Vector3d x(2.0, 2.0, f.theta);
  std::vector<PoseObservation> obs;
  const int h = 0;  // the north group
  REQUIRE(std::abs(f.map.headings[h].reference_theta - f.theta) < 0.1);
  for (size_t l = 0; l < f.map.headings[h].landmarks.size(); ++l) {
    const LandmarkPredictor& m = loc.predictor(h, static_cast<int>(l));
    Eigen::Vector2d uv;
    if (!m.predict(x(0), x(1), x(2), &uv, nullptr, nullptr, nullptr)) continue;
    if (uv.x() < 0 || uv.y() < 0 || uv.x() >= f.camera.width || uv.y() >= f.camera.height) continue;
    obs.push_back({&m, uv + truth.shiftAt(uv, prior), 0.0});
  }
  REQUIRE(obs.size() >= 20);
  const PosePosterior post(obs, 0.3, 320.0 * 240.0, 1.5, 0.15, std::nullopt, prior);
  const std::vector<ViewAttitude> a = post.attitudes(x);
  REQUIRE(a.size() == 1);
  CHECK(a[0].shift_px == Approx(truth.shift_px).margin(0.15));
  CHECK(a[0].roll_rad == Approx(truth.roll_rad).margin(tether::common::deg2rad(0.05)));
  // Without the nuisance the same matches fit worse at the true pose.
  const PosePosterior level(obs, 0.3, 320.0 * 240.0, 1.5, 0.15);
  CHECK(post.logPosterior(x) > level.logPosterior(x) + 10.0);
  CHECK(level.attitudes(x).empty());
}

TEST_CASE("a view with the camera rolled is placed better with the roll nuisance",
          "[localizer][attitude]") {
  const auto& f = tether::testing::labMap();
  LocalizerParams upright_params, roll_params;
  upright_params.likelihood.roll_sigma_deg = 0.0;
  roll_params.likelihood.roll_sigma_deg = 1.0;
  const MapLocalizer upright(f.map, upright_params), roll(f.map, roll_params);
  // The camera rolled by 1.2 degrees turns the image about its principal point.
  const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(f.camera.cx, f.camera.cy), 1.2, 1.0);
  const WarpedViews w = localizeWarped(upright, roll, 12, m);
  INFO("accepted upright " << w.accepted_without << ", with roll " << w.accepted_with);
  CHECK(w.accepted_with >= w.accepted_without);
  const int n = w.both_accepted;
  REQUIRE(n >= 5);
  INFO("mean error upright " << w.error_without / n << " m, with roll " << w.error_with / n
                             << " m");
  CHECK(w.error_with < 0.8 * w.error_without);
  CHECK(w.error_with / n < 0.03);
}
