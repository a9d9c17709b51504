#pragma once
// Where one-view localization fails (paper §1.6.2: "these outliers corresponded to observations
// where the robot was very close to the wall it was facing"): the distance from the camera to
// the surface it faces, and the one-view results of the test positions grouped by it.

#include <nlohmann/json.hpp>
#include <vector>

#include "common/pose2.h"
#include "experiments/experiment_rejections.h"
#include "experiments/experiment_stats.h"
#include "sim/world.h"

namespace tether::experiments {

struct PositionTrial;

// Distance (m) from `camera` along its optical axis to the first wall or box at least as tall as
// the camera is high (a lower box does not hide what is behind it); +infinity if none.
double facingDistance(const sim::World& world, const common::Pose2& camera);

struct FacingDistanceBand {
  double from_m = 0.0, to_m = 0.0;  // [from, to); to may be +infinity
  int views = 0;
  Rejections rejections;
  ErrorStats vs_tracker;  // accepted estimates
};

// View 0 of every trial, grouped by PositionTrial::facing_distance_m into the bands the
// increasing `edges` (m) delimit: [0, e0), [e0, e1), ..., [e_last, inf). Throws
// std::invalid_argument if the edges are not positive and increasing.
std::vector<FacingDistanceBand> byFacingDistance(const std::vector<PositionTrial>& trials,
                                                 const std::vector<double>& edges);

// The bands the experiment report uses.
const std::vector<double>& facingDistanceEdges();

nlohmann::json toJson(const std::vector<FacingDistanceBand>& bands);

}  // namespace tether::experiments
