// What the final guided search saw (LocalizationResult::sightings) and its drawing
// (sighting_overlay.h).
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <stdexcept>

#include "localization/sighting_overlay.h"
#include "tests/localization/test_localization_fixture.h"

using namespace tether::landmarks;
using namespace tether::localization;
using tether::common::Pose2;
using tether::testing::labMap;
using tether::testing::renderAt;

namespace {

Pose2 poseIn(std::mt19937_64& rng, double theta) {
  const auto& f = labMap();
  std::uniform_real_distribution<double> ux(f.x_min + 0.1, f.x_max - 0.1),
      uy(f.y_min + 0.1, f.y_max - 0.1);
  return Pose2(ux(rng), uy(rng), theta);
}

}  // namespace

TEST_CASE("sightings are the guided search's landmarks in view, found within their windows",
          "[localizer][sightings]") {
  const auto& f = labMap();
  std::mt19937_64 rng(31);
  const auto& cam = f.map.camera;
  for (int k = 0; k < 4; ++k) {
    const Pose2 truth = poseIn(rng, f.theta);
    const LocalizationResult r = f.localizer->localize(renderAt(f.world, truth, &rng));
    REQUIRE(r.accepted);
    CHECK(static_cast<int>(r.sightings.size()) == r.landmarks_in_view);
    int found = 0;
    std::set<int> ids;
    for (const LandmarkSighting& s : r.sightings) {
      CHECK(s.view == 0);
      CHECK(s.heading_id == r.heading_id);
      ids.insert(s.landmark_id);
      CHECK(s.predicted.x() >= 0.0);
      CHECK(s.predicted.x() < cam.width);
      CHECK(s.predicted.y() >= 0.0);
      CHECK(s.predicted.y() < cam.height);
      CHECK(s.radius_px > 0);
      CHECK(s.detection_probability > 0.0);
      CHECK(s.detection_probability <= 1.0);
      if (!s.found) continue;
      ++found;
      // Within the window (and the sub-pixel peak's half pixel).
      CHECK((s.at - s.predicted).norm() <= std::sqrt(2.0) * (s.radius_px + 0.5));
      CHECK(s.correlation >= MatcherParams{}.min_correlation);
    }
    CHECK(found == r.landmarks_found);
    CHECK(ids.size() == r.sightings.size());  // each landmark once
  }
}

TEST_CASE("the sightings of a fix of four views name their views", "[localizer][sightings]") {
  const auto& f = labMap();
  std::mt19937_64 rng(32);
  const Pose2 truth = poseIn(rng, f.theta);
  // North and east are mapped: views 0 (north) and 1 (east, turned by -90 degrees).
  const std::vector<LocalizationView> views{
      {renderAt(f.world, truth, &rng), 0.0},
      {renderAt(f.world, Pose2(truth.x, truth.y, truth.theta - tether::common::kPi / 2), &rng),
       -tether::common::kPi / 2}};
  const LocalizationResult r = f.localizer->localizeViews(views);
  REQUIRE(r.accepted);
  int per_view[2] = {0, 0};
  for (const LandmarkSighting& s : r.sightings) {
    REQUIRE((s.view == 0 || s.view == 1));
    ++per_view[s.view];
  }
  CHECK(per_view[0] > 5);
  CHECK(per_view[1] > 5);
  CHECK(per_view[0] + per_view[1] == r.landmarks_in_view);
}

TEST_CASE("the overlay draws windows, found and missed landmarks and the verdict",
          "[localizer][sightings][overlay]") {
  const cv::Mat gray(60, 80, CV_8UC1, cv::Scalar(128));
  LocalizationResult r;
  r.accepted = true;
  LandmarkSighting found;
  found.predicted = {20.0, 30.0};
  found.radius_px = 6;
  found.found = true;
  found.at = {23.0, 30.0};
  LandmarkSighting missed;
  missed.predicted = {60.0, 40.0};
  missed.radius_px = 5;
  LandmarkSighting other_view = missed;
  other_view.view = 1;
  other_view.predicted = {60.0, 15.0};
  r.sightings = {found, missed, other_view};
  const cv::Mat out = drawSightings(gray, r, 0, 2);
  REQUIRE(out.type() == CV_8UC3);
  REQUIRE(out.size() == cv::Size(160, 120));
  auto px = [&](double u, double v) {
    return out.at<cv::Vec3b>(cv::Point(int(2 * u + 1), int(2 * v + 1)));
  };
  auto green = [](cv::Vec3b c) { return c[1] > 150 && c[0] < 80 && c[2] < 80; };
  auto red = [](cv::Vec3b c) { return c[2] > 150 && c[0] < 80 && c[1] < 80; };
  auto grey = [](cv::Vec3b c) { return c[0] == 128 && c[1] == 128 && c[2] == 128; };
  CHECK(green(px(23.0, 30.0)));  // where it was found
  CHECK(red(px(60.0, 40.0)));    // the missed one's prediction
  CHECK(grey(px(60.0, 15.0)));   // another view's sighting is not drawn here
  CHECK(grey(px(10.0, 50.0)));   // nothing elsewhere
  // The window: yellow (blue channel low, red and green high) on the circle of radius 6 px.
  const cv::Vec3b ring = out.at<cv::Vec3b>(cv::Point(2 * 20 + 1, 2 * (30 + 6) + 1));
  CHECK((ring[0] < 100 && ring[1] > 120 && ring[2] > 150));
  // The header: a black band across the top with text in it.
  const cv::Mat band = out(cv::Rect(0, 0, out.cols, 6));
  CHECK(cv::countNonZero(band.reshape(1)) < static_cast<int>(band.total()) * 3);
  CHECK_THROWS_AS(drawSightings(cv::Mat(), r), std::invalid_argument);
  CHECK_THROWS_AS(drawSightings(gray, r, 0, 0), std::invalid_argument);
}
