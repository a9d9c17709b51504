#pragma once
// The explorer's plan for a world: the planner's seed-spreader legs turned into the mission's
// waypoints, and into the PLAN message that tells the base and the viewer about it.

#include <string>
#include <vector>

#include "common/pose2.h"
#include "explorer_robot/mission.h"
#include "sim/world.h"
#include "tether/plan_t.hpp"

namespace tether::explorer_robot {

struct PlannedMission {
  std::vector<MissionWaypoint> waypoints;  // all legs, in order; ids are indices
  std::vector<common::Pose2> stations;     // base station of each leg
};

// Throws std::runtime_error when the plan has no waypoint.
PlannedMission planMission(const sim::World& world, double spacing, int headings);
tether::plan_t toPlanMessage(const PlannedMission& p, const std::string& world_name, double spacing);

}  // namespace tether::explorer_robot
