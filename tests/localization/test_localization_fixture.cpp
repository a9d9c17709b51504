#include "tests/localization/test_localization_fixture.h"

#include "common/angle.h"
#include "learning/map_learner.h"
#include "learning/training_set.h"
#include "sim/camera_renderer.h"

namespace tether::testing {

landmarks::CameraInfo cameraInfo(const sim::CameraModel& m) {
  // The simulator's camera is a centred pinhole with square pixels.
  return landmarks::CameraInfo::fromHfov(m.width, m.height, m.hfov);
}

cv::Mat renderAt(const sim::World& world, const common::Pose2& pose, std::mt19937_64* rng) {
  sim::RenderEffects fx;
  fx.noise_sigma = rng ? 2.0 : 0.0;
  return sim::renderCamera(world, pose, world.explorer_camera, {}, fx, rng);
}

namespace {

LabMapFixture build() {
  LabMapFixture f;
  f.world = sim::loadWorld("lab");
  f.camera = cameraInfo(f.world.explorer_camera);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-common::deg2rad(0.5), common::deg2rad(0.5));
  learning::TrainingSet set;
  set.camera = f.camera;
  const int n = 9;
  for (int heading = 0; heading < 2; ++heading) {
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) {
        learning::TrainingImage ti;
        ti.pose = common::Pose2(f.x_min + (f.x_max - f.x_min) * ix / (n - 1),
                                f.y_min + (f.y_max - f.y_min) * iy / (n - 1),
                                f.theta - heading * common::kPi / 2 + jitter(rng));
        ti.image = renderAt(f.world, ti.pose, &rng);
        ti.heading_id = 1 + heading;
        set.images.push_back(ti);
      }
    }
  }
  learning::LearnParams p;
  f.map = learning::learnMap(set, learning::groupByHeading(set.images), f.camera, p).map;
  f.localizer = std::make_unique<localization::MapLocalizer>(f.map);
  return f;
}

}  // namespace

const LabMapFixture& labMap() {
  static const LabMapFixture f = build();
  return f;
}

}  // namespace tether::testing
