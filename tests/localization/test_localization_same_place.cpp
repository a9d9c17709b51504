// The images of one place (localization/same_place_views.h): which earlier images join a new one
// for a multi-view fix, and that the heading offsets it derives from odometry localize.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "localization/same_place_views.h"
#include "test_localization_fixture.h"

using tether::common::kPi;
using tether::common::Pose2;
using tether::localization::SamePlaceViews;
using tether::localization::SamePlaceViewsParams;

namespace {
cv::Mat grey(int value) { return cv::Mat(24, 32, CV_8UC1, cv::Scalar(value)); }
int valueOf(const cv::Mat& m) { return m.at<uint8_t>(0, 0); }
}  // namespace

TEST_CASE("images taken at one place join the newest, each with its heading offset",
          "[localizer][same_place]") {
  SamePlaceViews s;
  CHECK(s.add(1'000'000, grey(1), {2.0, 1.0, 0.0}).size() == 1);
  // Turned a quarter to the left, then half a turn: the earlier views look right of the new one.
  const auto two = s.add(5'000'000, grey(2), {2.005, 1.0, kPi / 2});
  REQUIRE(two.size() == 2);
  CHECK(valueOf(two[0].image) == 2);
  CHECK(two[0].heading_offset == 0.0);
  CHECK(valueOf(two[1].image) == 1);
  CHECK(two[1].heading_offset == Approx(-kPi / 2));
  const auto three = s.add(9'000'000, grey(3), {2.0, 1.01, -kPi / 2});
  REQUIRE(three.size() == 3);
  CHECK(valueOf(three[1].image) == 2);  // newest first
  CHECK(std::abs(tether::common::angleDiff(three[1].heading_offset, kPi)) < 1e-9);
  CHECK(three[2].heading_offset == Approx(kPi / 2));

  // Looking the same way again: the older image of that direction drops out.
  const auto again = s.add(12'000'000, grey(4), {2.0, 1.0, 0.1});
  REQUIRE(again.size() == 3);
  for (const auto& v : again) CHECK(valueOf(v.image) != 1);

  // An accepted fix used these images: cleared, the next image of the place stands alone.
  s.clear();
  CHECK(s.add(13'000'000, grey(6), {2.0, 1.0, kPi / 2}).size() == 1);

  // The robot drove on: what it saw before is of another place.
  CHECK(s.add(20'000'000, grey(5), {2.3, 1.0, 0.0}).size() == 1);
  CHECK(s.size() == 1);
}

TEST_CASE("old images and views beyond max_views are left out", "[localizer][same_place]") {
  SamePlaceViewsParams p;
  p.max_views = 2;
  p.max_age_s = 10.0;
  SamePlaceViews s(p);
  s.add(0, grey(1), {0, 0, 0});
  s.add(1'000'000, grey(2), {0, 0, kPi / 2});
  const auto v = s.add(2'000'000, grey(3), {0, 0, kPi});
  REQUIRE(v.size() == 2);
  CHECK(valueOf(v[1].image) == 2);
  // Eleven seconds after image 2 (and 3's 10): only image 3 is recent enough to join.
  const auto late = s.add(12'000'000, grey(4), {0, 0, -kPi / 2});
  REQUIRE(late.size() == 2);
  CHECK(valueOf(late[1].image) == 3);

  CHECK_THROWS_WITH(s.add(11'000'000, grey(5), {0, 0, 0}), Catch::Contains("before the previous"));
  CHECK_THROWS_AS(s.add(13'000'000, cv::Mat(), {0, 0, 0}), std::invalid_argument);
  p.max_views = 0;
  CHECK_THROWS_WITH(SamePlaceViews(p), Catch::Contains("max_views"));
}

TEST_CASE("the offsets from odometry give a multi-view fix of the right pose",
          "[localizer][same_place]") {
  const auto& f = tether::testing::labMap();
  std::mt19937_64 rng(11);
  const Pose2 at(2.03, 1.91, f.theta);
  const Pose2 east(at.x, at.y, f.theta - kPi / 2);
  // Odometry in its own frame: the robot turned left by a quarter between the two images.
  SamePlaceViews s;
  s.add(1'000'000, tether::testing::renderAt(f.world, east, &rng), {0.4, -0.2, 1.0});
  const auto views =
      s.add(4'000'000, tether::testing::renderAt(f.world, at, &rng), {0.401, -0.2, 1.0 + kPi / 2});
  REQUIRE(views.size() == 2);
  tether::localization::LocalizeOptions o;
  o.heading_hint = f.theta;
  const auto r = f.localizer->localizeViews(views, o);
  INFO("estimate " << r.pose.x << ", " << r.pose.y << ", " << r.pose.theta << ": " << r.reason);
  REQUIRE(r.accepted);
  CHECK(std::hypot(r.pose.x - at.x, r.pose.y - at.y) < 0.05);
  CHECK(std::abs(tether::common::angleDiff(r.pose.theta, at.theta)) < 0.03);
  REQUIRE(r.matched_per_view.size() == 2);
  CHECK(r.matched_per_view[1] > 0);  // the east view contributed
}
