#include <catch2/catch.hpp>

#include "planner/coverage_plan.h"
#include "planner/world_floor_map.h"
#include "sim/world.h"

using namespace tether;

TEST_CASE("plans for the shipped two_rooms world", "[planner][world]") {
  const sim::World w = sim::loadWorld("two_rooms");
  const planner::FloorMap m = planner::floorMapFromWorld(w);
  CHECK(m.rooms.size() == w.rooms.size());
  CHECK(m.obstacles.size() == w.boxes.size());
  planner::CoverageParams p;
  const auto plan = planner::planCoverage(m, p);
  REQUIRE(plan.legs.size() == 2);
  for (const auto& leg : plan.legs) {
    CHECK(leg.waypoints.size() > 40);
    for (const auto& wp : leg.waypoints) {
      CHECK(w.clearance(wp.position) >= p.clearance - 1e-9);  // the simulator agrees
      CHECK_FALSE(w.insideBox(wp.position));
      if (wp.isCapture()) CHECK(w.lineOfSight(leg.base_station.translation(), wp.position));
    }
  }
  const cv::Mat img = planner::drawPlan(w, plan, 40.0);
  CHECK(img.cols > 8 * 40);
  CHECK(img.type() == CV_8UC3);
}
