#pragma once
// How well a session covered a world's floor and how well the base mapped it, against the
// world's own geometry (evaluation only).

#include <Eigen/Core>
#include <vector>

#include "common/occupancy_grid.h"
#include "common/pose2.h"
#include "sim/world.h"

namespace tether::session {

// The share of the world's free floor (in a room, outside every box, at least `clearance` from
// walls and boxes, sampled every `step`) lying within `spacing` of a capture position.
double floorCoverage(const sim::World& world, const std::vector<Eigen::Vector2d>& captures,
                     double spacing, double clearance = 0.3, double step = 0.05);

// Intersection over union of the grid's free cells and the world's free floor (its floor plan)
// that a laser at one of `stations` sees (line of sight within `range`), over the grid's cells.
double visibleFreeIou(const sim::World& world, const common::OccupancyGrid& grid,
                      const std::vector<common::Pose2>& stations, double range);

}  // namespace tether::session
