#include "tests/explorer_robot/tiny_map_fixture.h"

#include <chrono>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "landmarks/camera_info.h"
#include "learning/training_set.h"
#include "planner/world_floor_map.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"

namespace tether::testing {

learning::TrainingSet renderTinyCaptures(const TinyMapOptions& o) {
  const sim::World world = sim::loadWorld("tiny");
  planner::FloorMap floor = planner::floorMapFromWorld(world);
  floor.keep_out = {{world.base_start.translation(), world.base.radius}};
  const sim::RobotBody base = sim::robotBody(world.base, world.base_start);

  const sim::CameraModel& cam = world.explorer_camera;
  learning::TrainingSet set;
  set.camera = landmarks::CameraInfo::fromHfov(cam.width, cam.height, cam.hfov);
  std::mt19937_64 rng(o.seed);
  // The tracker's fixes put a mapping session's capture headings within a fraction of a degree.
  std::uniform_real_distribution<double> jitter(-common::deg2rad(0.5), common::deg2rad(0.5));
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  const auto [lo, hi] = floor.bounds();
  for (int h = 0; h < 4; ++h) {
    for (double y = lo.y() + o.clearance_m; y <= hi.y() - o.clearance_m + 1e-9; y += o.spacing_m) {
      for (double x = lo.x() + o.clearance_m; x <= hi.x() - o.clearance_m + 1e-9;
           x += o.spacing_m) {
        if (!floor.isFree({x, y}, o.clearance_m)) continue;
        learning::TrainingImage ti;
        ti.pose = common::Pose2(x, y, h * common::kPi / 2 + jitter(rng));
        ti.image = sim::renderCamera(world, ti.pose, cam, {base}, fx, &rng);
        ti.heading_id = h;
        set.images.push_back(std::move(ti));
      }
    }
  }
  return set;
}

TinyMap learnTinyMap(const TinyMapOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const learning::TrainingSet set = renderTinyCaptures(o);
  TinyMap out;
  out.images = static_cast<int>(set.images.size());
  out.map = learning::learnMap(set, learning::groupByHeading(set.images), set.camera,
                               learning::LearnParams{})
                .map;
  out.landmarks = static_cast<int>(out.map.landmarkCount());
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tether::testing
