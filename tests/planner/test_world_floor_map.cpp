#include <catch2/catch.hpp>
#include <limits>
#include <string>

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

namespace {
// Smallest distance from `c` to the polyline through the waypoints' positions.
double routeDistance(const std::vector<planner::Waypoint>& wps, const Eigen::Vector2d& c,
                     const Eigen::Vector2d* from = nullptr) {
  double d = std::numeric_limits<double>::infinity();
  Eigen::Vector2d prev = from ? *from : wps.front().position;
  for (const auto& w : wps) {
    d = std::min(d, planner::pointSegmentDistance(c, prev, w.position));
    prev = w.position;
  }
  return d;
}
}  // namespace

TEST_CASE("explorer routes keep clear of the base and move ahead before it relocates",
          "[planner][world]") {
  for (const std::string name : {"two_rooms", "lab", "open_lab", "tiny", "hall"}) {
    for (const double spacing : {0.4, 0.25}) {
      INFO(name << " spacing " << spacing);
      const sim::World w = sim::loadWorld(name);
      const planner::CoverageParams p = planner::coverageParamsFor(w, spacing, 4);
      const auto plan = planner::planCoverage(planner::floorMapFromWorld(w), p);
      REQUIRE(plan.legs.size() == w.rooms.size());
      // Bodies never touch: base radius + explorer radius, with the planner's margin mostly kept.
      const double contact = w.base.radius + w.explorer.radius;
      for (size_t k = 0; k < plan.legs.size(); ++k) {
        const auto& leg = plan.legs[k];
        REQUIRE_FALSE(leg.waypoints.empty());
        const Eigen::Vector2d s = leg.base_station.translation();
        // The first leg is entered from where the explorer starts.
        const Eigen::Vector2d start = w.explorer_start.translation();
        const Eigen::Vector2d* entry = k > 0 ? &plan.legs[k - 1].waypoints.back().position : &start;
        CHECK(routeDistance(leg.waypoints, s, entry) >= contact + 0.08);
        Eigen::Vector2d prev = entry ? *entry : leg.waypoints.front().position;
        for (const auto& wp : leg.waypoints) {
          // Straight moves keep the explorer's body off walls and boxes (sampled every 2 cm).
          const double len = (wp.position - prev).norm();
          for (double t = 0; t <= len; t += 0.02) {
            const Eigen::Vector2d q = prev + (len > 0 ? t / len : 0.0) * (wp.position - prev);
            CHECK(w.clearance(q) >= w.explorer.radius + 0.05);
            // The tracker keeps seeing the explorer all the way where the world allows it (the
            // hall's pillars cast shadows from pillar to wall that no route can go around).
            INFO("at " << q.transpose());
            if (name != "hall") CHECK(w.lineOfSight(s, q));
          }
          prev = wp.position;
        }
        if (k + 1 < plan.legs.size()) {
          // The transfer point: in the next room, seen from both stations, off the base's way.
          const auto& next = plan.legs[k + 1];
          const Eigen::Vector2d t = leg.waypoints.back().position;
          CHECK_FALSE(leg.waypoints.back().isCapture());
          CHECK(w.roomAt(t) == static_cast<int>(k + 1));
          CHECK(w.lineOfSight(s, t));
          CHECK(w.lineOfSight(next.base_station.translation(), t));
          CHECK(planner::pointSegmentDistance(t, s, next.base_station.translation()) >=
                contact + 0.08);
        }
      }
      int id = 0;
      for (const auto& leg : plan.legs)
        for (const auto& wp : leg.waypoints) CHECK(wp.id == id++);
    }
  }
}

TEST_CASE("the plan leads the explorer from its start around the base", "[planner][world]") {
  // The open lab with the explorer started east of the base: the straight drive to the first
  // waypoint (the floor's south-west corner) would run through the base's body.
  sim::World w = sim::loadWorld("open_lab");
  w.explorer_start = common::Pose2(3.4, 2.2, 0.0);
  const Eigen::Vector2d start = w.explorer_start.translation();
  const Eigen::Vector2d base = w.rooms[0].base_station.translation();
  const double contact = w.base.radius + w.explorer.radius;
  planner::CoverageParams p = planner::coverageParamsFor(w, 0.25, 4);
  p.explorer_start.reset();
  const auto straight = planner::planCoverage(planner::floorMapFromWorld(w), p);
  REQUIRE_FALSE(straight.legs[0].waypoints.empty());
  CHECK(planner::pointSegmentDistance(base, start, straight.legs[0].waypoints.front().position) <
        contact);
  const auto plan =
      planner::planCoverage(planner::floorMapFromWorld(w), planner::coverageParamsFor(w, 0.25, 4));
  const auto& wps = plan.legs[0].waypoints;
  REQUIRE_FALSE(wps.empty());
  CHECK_FALSE(wps.front().isCapture());  // a via-point first
  CHECK(routeDistance(wps, base, &start) >= contact + 0.08);
  // The same captures: only the way in differs (but for a few in pockets off the explorer's
  // way, which a plan from the start leaves out as unreachable).
  CHECK(plan.numCaptures() <= straight.numCaptures());
  CHECK(plan.numCaptures() >= 0.99 * straight.numCaptures());
  CHECK(plan.numWaypoints() > straight.numWaypoints());
}
