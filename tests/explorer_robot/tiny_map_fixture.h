#pragma once
// A learned landmark map of the simulator's `tiny` world without a mapping session: the
// explorer camera rendered (with sensor noise) on a grid of known poses over the room's free
// floor, at the four world headings of a 4-heading session, then learned as tether-learn does.
// The parked base robot is drawn where the simulator puts it, as it is part of the scene.

#include <string>

#include "learning/map_learner.h"
#include "learning/training_set.h"

namespace tether::testing {

struct TinyMapOptions {
  double spacing_m = 0.1;     // grid step
  double clearance_m = 0.25;  // from walls, the box and the base (the robot's radius + margin)
  uint64_t seed = 5;
};

struct TinyMap {
  landmarks::LandmarkMap map;
  int images = 0;
  int landmarks = 0;
  double seconds = 0.0;  // to render and learn
};

TinyMap learnTinyMap(const TinyMapOptions& options = {});

// The rendered captures learnTinyMap learns from (poses, heading ids and the camera set).
learning::TrainingSet renderTinyCaptures(const TinyMapOptions& options = {});

}  // namespace tether::testing
