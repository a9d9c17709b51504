#include "explorer_robot/plan_from_world.h"

#include <algorithm>
#include <stdexcept>

#include "common/lcm_convert.h"
#include "planner/coverage_plan.h"
#include "planner/world_floor_map.h"

namespace tether::explorer_robot {

PlannedMission planMission(const sim::World& world, double spacing, int headings) {
  const planner::Plan plan = planner::planCoverage(
      planner::floorMapFromWorld(world), planner::coverageParamsFor(world, spacing, headings));
  PlannedMission out;
  for (const auto& leg : plan.legs) {
    out.stations.push_back(leg.base_station);
    for (const auto& w : leg.waypoints) {
      MissionWaypoint m;
      m.id = static_cast<int>(out.waypoints.size());
      m.leg = static_cast<int>(out.stations.size()) - 1;
      m.x = w.position.x();
      m.y = w.position.y();
      m.headings = w.headings;
      out.waypoints.push_back(m);
    }
  }
  if (std::none_of(out.waypoints.begin(), out.waypoints.end(),
                   [](const MissionWaypoint& w) { return !w.headings.empty(); })) {
    throw std::runtime_error("world '" + world.name + "': the plan at spacing " +
                             std::to_string(spacing) + " m has no capture waypoint");
  }
  return out;
}

tether::plan_t toPlanMessage(const PlannedMission& p, const std::string& world_name, double spacing) {
  tether::plan_t m;
  m.utime = 0;
  m.world = world_name;
  m.spacing = spacing;
  for (const auto& s : p.stations) m.base_stations.push_back(common::toLcm(s));
  m.num_legs = static_cast<int32_t>(m.base_stations.size());
  for (const auto& w : p.waypoints) {
    tether::waypoint_t wt;
    wt.id = w.id;
    wt.leg = w.leg;
    wt.x = w.x;
    wt.y = w.y;
    wt.headings = w.headings;
    wt.num_headings = static_cast<int32_t>(w.headings.size());
    m.waypoints.push_back(wt);
  }
  m.num_waypoints = static_cast<int32_t>(m.waypoints.size());
  m.waypoints_done = 0;
  return m;
}

}  // namespace tether::explorer_robot
