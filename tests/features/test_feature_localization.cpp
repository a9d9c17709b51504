// The structure-based peer end to end on rendered captures of the tiny world: a map built from
// the tiny-map fixture's captures (known poses, as the tether gives them), then views rendered
// at random free poses, each localized alone.
#include <catch2/catch.hpp>
#include <random>

#include "common/angle.h"
#include "features/feature_localizer.h"
#include "features/feature_map_builder.h"
#include "planner/world_floor_map.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"
#include "tests/explorer_robot/tiny_map_fixture.h"

using namespace tether;

namespace {

struct Views {
  std::vector<common::Pose2> truth;
  std::vector<cv::Mat> images;
};

// Views at free poses of the mapped area, looking along one of the four headings (±5°).
Views tinyViews(int n, uint64_t seed) {
  const sim::World world = sim::loadWorld("tiny");
  planner::FloorMap floor = planner::floorMapFromWorld(world);
  floor.keep_out = {{world.base_start.translation(), world.base.radius}};
  sim::RobotBody base;
  base.pose = world.base_start;
  base.radius = world.base.radius;
  base.height = world.base.body_height;
  std::mt19937_64 rng(seed);
  const auto [lo, hi] = floor.bounds();
  std::uniform_real_distribution<double> ux(lo.x() + 0.3, hi.x() - 0.3),
      uy(lo.y() + 0.3, hi.y() - 0.3), turn(-common::deg2rad(5), common::deg2rad(5));
  std::uniform_int_distribution<int> heading(0, 3);
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  Views v;
  while (static_cast<int>(v.truth.size()) < n) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    if (!floor.isFree(p, 0.3)) continue;
    const common::Pose2 pose(p.x(), p.y(), heading(rng) * common::kPi / 2 + turn(rng));
    v.truth.push_back(pose);
    v.images.push_back(sim::renderCamera(world, pose, world.explorer_camera, {base}, fx, &rng));
  }
  return v;
}

}  // namespace

TEST_CASE("the peer localizes views of the tiny world within 5 cm", "[features]") {
  testing::TinyMapOptions o;
  o.spacing_m = 0.2;
  const landmarks::TrainingSet set = testing::renderTinyCaptures(o);
  features::BuildParams bp;
  features::BuildStats stats;
  const features::FeatureMap map = features::buildFeatureMap(set, set.camera, bp, &stats);
  INFO(stats.images << " images, " << stats.keypoints << " keypoints, " << stats.pairs << " pairs, "
                    << stats.matches << " matches, " << stats.tracks << " tracks, " << stats.points
                    << " points");
  REQUIRE(map.points.size() > 500);
  // The mapped points lie in the room (2.5 m x 2 m, walls 2.5 m high), none far outside.
  int outside = 0;
  for (const auto& p : map.points) {
    const auto& x = p.position;
    outside +=
        x.x() < -0.1 || x.x() > 2.6 || x.y() < -0.1 || x.y() > 2.1 || x.z() < -0.5 || x.z() > 2.3;
  }
  CHECK(outside < static_cast<int>(map.points.size()) / 50);

  const Views views = tinyViews(16, 11);
  for (const auto solver : {features::Solver::kPlanar, features::Solver::kP3p}) {
    features::FeatureLocalizerParams lp;
    lp.solver = solver;
    const features::FeatureLocalizer loc(map, lp);
    int accepted = 0, within = 0;
    for (size_t k = 0; k < views.truth.size(); ++k) {
      const auto fix = loc.localize(views.images[k], views.truth[k].theta);
      if (!fix.accepted) continue;
      ++accepted;
      const double err = common::poseError(fix.pose, views.truth[k]).head<2>().norm();
      INFO(features::solverName(solver)
           << " view " << k << ": " << fix.inliers << " inliers, " << 100 * err << " cm");
      CHECK(err < 0.05);
      within += err < 0.05;
    }
    INFO(features::solverName(solver) << ": " << accepted << " of 16 accepted");
    CHECK(accepted >= 13);
  }
  // Without a hint too, and a view of another world's size is refused.
  const features::FeatureLocalizer loc(map);
  const auto fix = loc.localize(views.images[0]);
  CHECK(fix.accepted);
  CHECK(common::poseError(fix.pose, views.truth[0]).head<2>().norm() < 0.05);
  CHECK_THROWS_AS(loc.localize(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}
