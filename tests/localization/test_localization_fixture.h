#pragma once
// A small learned map of the simulator's `lab` world, shared by the localization tests: 9 x 9
// poses 12.5 cm apart over [1.5, 2.5] x [1.5, 2.5] m, looking north (+y, heading id 1) and east
// (+x, heading id 2), headings jittered by up to 0.5 degree (the tracker predicts from (x, y) only,
// so larger jitter breaks tracks on near walls), rendered with sensor noise; learned once per test
// binary.

#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "common/pose2.h"
#include "landmarks/camera_info.h"
#include "localization/map_localizer.h"
#include "sim/world.h"

namespace tether::testing {

struct LabMapFixture {
  sim::World world;
  landmarks::CameraInfo camera;
  landmarks::LandmarkMap map;
  std::unique_ptr<localization::MapLocalizer> localizer;
  double x_min = 1.5, x_max = 2.5, y_min = 1.5, y_max = 2.5,
         theta = 1.5707963267948966;  // north; east is theta - pi/2
};

const LabMapFixture& labMap();

landmarks::CameraInfo cameraInfo(const sim::CameraModel& m);
// The explorer camera's image at `pose` in `world`, with sensor noise when rng is given.
cv::Mat renderAt(const sim::World& world, const common::Pose2& pose, std::mt19937_64* rng);

}  // namespace tether::testing
