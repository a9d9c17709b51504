#pragma once
// The simulator's World as a planner FloorMap, and a plan drawn on the World's top-down map.
// (Library tether_planner_world: the planner proper knows nothing of the simulator.)

#include <opencv2/core.hpp>

#include "planner/coverage_plan.h"
#include "planner/floor_map.h"
#include "sim/world.h"

namespace tether::planner {

// Rooms (polygon, base station, in mapping order), blocking = World::blockingSegments(),
// obstacles = the boxes' footprints.
FloorMap floorMapFromWorld(const sim::World& world);

// Coverage parameters for the world's robots: tracker range = the base laser's range, the
// base's body radius kept clear of, clearance = explorer radius + 10 cm, sight margin = the
// three-plane target's fin length, the route starting where the explorer starts.
CoverageParams coverageParamsFor(const sim::World& world, double spacing, int headings);

// The world's top-down map with the plan over it: each leg's route (a colour per leg), capture
// waypoints (dots, with heading ticks), via-points (small rings), dropped waypoints (red
// crosses) and the base stations.
cv::Mat drawPlan(const sim::World& world, const Plan& plan, double px_per_m = 80.0);

}  // namespace tether::planner
