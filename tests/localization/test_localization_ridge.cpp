// The ridge walk (LocalizerParams::ridge_steps): a view of far surfaces hardly tells a sideways
// step from a turn, and the refinement can stop at a local optimum along that line.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "common/angle.h"
#include "tests/localization/test_localization_fixture.h"

using namespace tether;
using namespace tether::landmarks;
using namespace tether::localization;

namespace {

double positionError(const LocalizationResult& r, const common::Pose2& truth) {
  return std::hypot(r.pose.x - truth.x, r.pose.y - truth.y);
}

}  // namespace

TEST_CASE("views of a far wall stuck sideways and turned are walked back along the ridge",
          "[localizer][ridge]") {
  const auto& f = testing::labMap();
  // The views are level renders; without the attitude nuisance, whose extra freedom changes
  // where these two views settle, the walk alone is tested.
  LocalizerParams walk;
  walk.likelihood.tilt_sigma_deg = 0.0;
  walk.likelihood.roll_sigma_deg = 0.0;
  LocalizerParams off = walk;
  off.refiners.ridge_steps = 0;
  const MapLocalizer without(f.map, off);
  const MapLocalizer with(f.map, walk);  // the defaults walk the ridge
  // East views (the wall 3.4-4.4 m away) at random poses over the map, as a robot that turned
  // east would take them (heading error sigma 1.5 degrees).
  std::mt19937_64 pose_rng(11);
  std::uniform_real_distribution<double> ux(f.x_min - 0.1, f.x_max + 0.1);
  std::uniform_real_distribution<double> uy(f.y_min - 0.1, f.y_max + 0.1);
  std::normal_distribution<double> jitter(0.0, common::deg2rad(1.5));
  std::vector<common::Pose2> poses;
  for (int i = 0; i < 22; ++i) poses.emplace_back(ux(pose_rng), uy(pose_rng), jitter(pose_rng));
  // Two of them that the refinement leaves 50-54 cm sideways and 7.5-9 degrees turned (scanned
  // over 120 such views: the walk changed 4, these two and one more to within 12 cm, and one
  // from rejected 73 cm off to accepted 46 cm off).
  for (const int i : {12, 21}) {
    std::mt19937_64 rng(1000 + i);
    const cv::Mat image = testing::renderAt(f.world, poses[i], &rng);
    LocalizeOptions o;
    o.heading_hint = 0.0;
    const LocalizationResult a = without.localize(image, o);
    const LocalizationResult b = with.localize(image, o);
    INFO("view " << i << ": without the walk " << 100 * positionError(a, poses[i])
                 << " cm, with it " << 100 * positionError(b, poses[i]) << " cm");
    CHECK(positionError(a, poses[i]) > 0.3);
    CHECK(std::abs(common::angleDiff(a.pose.theta, poses[i].theta)) > common::deg2rad(5.0));
    CHECK(b.accepted);
    CHECK(positionError(b, poses[i]) < 0.1);
    CHECK(std::abs(common::angleDiff(b.pose.theta, poses[i].theta)) < common::deg2rad(2.0));
  }
}

TEST_CASE("an estimate facing where the robot turned is not walked", "[localizer][ridge]") {
  const auto& f = testing::labMap();
  LocalizerParams off;
  off.refiners.ridge_steps = 0;
  const MapLocalizer without(f.map, off);
  const common::Pose2 truth(2.0, 2.0, f.theta);  // north, the wall 3 m ahead
  std::mt19937_64 rng(7);
  const cv::Mat image = testing::renderAt(f.world, truth, &rng);
  LocalizeOptions o;
  o.heading_hint = f.theta;
  const LocalizationResult a = without.localize(image, o);
  const LocalizationResult b = f.localizer->localize(image, o);
  REQUIRE(a.accepted);
  CHECK(std::abs(common::angleDiff(a.pose.theta, f.theta)) < common::deg2rad(3.0));
  // Turned under ridge_min_turn_deg from the hint: the same poses verified, the same estimate.
  CHECK(b.hypotheses == a.hypotheses);
  CHECK(b.pose.x == a.pose.x);
  CHECK(b.pose.y == a.pose.y);
  CHECK(b.pose.theta == a.pose.theta);
}
