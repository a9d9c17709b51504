#include <catch2/catch.hpp>
#include <cmath>

#include "common/angle.h"
#include "floor_fixture.h"
#include "planner/coverage_plan.h"

using namespace tether;
using Eigen::Vector2d;

namespace {

// Checks the plan against the floor; returns the number of free visible samples checked.
int checkCoverage(const planner::FloorMap& m, const planner::Plan& plan,
                  const planner::CoverageParams& p) {
  const double d = p.spacing;
  REQUIRE(plan.legs.size() == m.rooms.size());
  for (size_t k = 0; k < plan.legs.size(); ++k) {
    const auto& leg = plan.legs[k];
    for (const auto& w : leg.waypoints) {
      INFO("leg " << k << " waypoint " << w.id << " at " << w.position.transpose());
      CHECK(m.isFree(w.position, p.clearance - 1e-9));  // no waypoint in collision
      if (w.isCapture()) {
        CHECK(planner::visibilityProblem(m, leg.base_station, w.position, p).empty());
      }
    }
    for (size_t i = 1; i < leg.waypoints.size(); ++i) {
      INFO("move " << leg.waypoints[i - 1].position.transpose() << " -> "
                   << leg.waypoints[i].position.transpose());
      CHECK(m.segmentFree(leg.waypoints[i - 1].position, leg.waypoints[i].position,
                          p.clearance - 1e-9));
    }
  }
  // Every free, visible cell (a grid of d/5 offset from the planner's own samples) lies within
  // d/2 of a capture waypoint of its room's leg along both axes, up to the planner's sampling
  // resolution (d/8 along lanes): tolerance d/8.
  int checked = 0;
  const double res = d / 5.0;
  for (double y = 0.013; y < 4.0; y += res) {
    for (double x = 0.017; x < 8.0; x += res) {
      const Vector2d q(x, y);
      const int room = m.roomAt(q);
      if (room < 0 || !m.isFree(q, p.clearance)) continue;
      const auto& leg = plan.legs[room];
      if (!planner::visibilityProblem(m, leg.base_station, q, p).empty()) continue;
      double best = 1e9;
      for (const auto& w : leg.waypoints) {
        if (w.isCapture()) best = std::min(best, (w.position - q).cwiseAbs().maxCoeff());
      }
      INFO("uncovered free cell at " << q.transpose());
      CHECK(best <= 0.5 * d + d / 8.0);
      ++checked;
    }
  }
  return checked;
}

}  // namespace

TEST_CASE("seed-spreader plan covers the free space at 40 cm", "[planner][coverage]") {
  const auto m = testing::twoRooms();
  planner::CoverageParams p;
  p.spacing = 0.4;
  const auto plan = planner::planCoverage(m, p);
  CHECK(checkCoverage(m, plan, p) > 500);
  // Room 1 free extent 3.4 m x 3.4 m: 9 lanes of 9 waypoints minus the box and the station.
  CHECK(plan.legs[0].waypoints.size() > 60);
  CHECK(plan.legs[0].waypoints.size() < 110);
  // The box in room 2 hides cells from the station: dropped as occluded, and waypoints within
  // min_range of a station are dropped too.
  bool occluded = false, too_close = false;
  for (const auto& d : plan.dropped) {
    occluded = occluded || (d.reason == "occluded" && d.leg == 1);
    too_close = too_close || d.reason == "too_close";
  }
  CHECK(occluded);
  CHECK(too_close);
  // Boustrophedon: consecutive capture waypoints mostly one spacing apart (short travel).
  CHECK(plan.pathLength() < 1.6 * plan.numCaptureWaypoints() * p.spacing);
}

TEST_CASE("seed-spreader plan at 25 cm with 4 headings", "[planner][coverage]") {
  const auto m = testing::twoRooms();
  planner::CoverageParams p;
  p.spacing = 0.25;
  p.headings = 4;
  const auto plan = planner::planCoverage(m, p);
  CHECK(checkCoverage(m, plan, p) > 500);
  for (const auto& leg : plan.legs) {
    for (const auto& w : leg.waypoints) {
      if (!w.isCapture()) continue;
      REQUIRE(w.headings.size() == 4);
      CHECK(w.headings[1] == Approx(common::kPi / 2));
    }
  }
  CHECK(plan.numCaptures() == 4 * plan.numCaptureWaypoints());
}

TEST_CASE("forward heading points along the route, range limits drop waypoints",
          "[planner][coverage]") {
  auto m = testing::twoRooms();
  planner::CoverageParams p;
  p.tracker_range = 2.0;  // the corners of room 1 are 2.8 m from its station
  const auto plan = planner::planCoverage(m, p);
  int out_of_range = 0;
  for (const auto& d : plan.dropped) out_of_range += d.reason == "out_of_range";
  CHECK(out_of_range > 10);
  checkCoverage(m, plan, p);
  const auto& w = plan.legs[0].waypoints;
  for (size_t k = 0; k + 1 < w.size(); ++k) {
    if (!w[k].isCapture()) continue;
    const Vector2d dir = w[k + 1].position - w[k].position;
    CHECK(w[k].headings.at(0) == Approx(std::atan2(dir.y(), dir.x())));
  }
  planner::CoverageParams no_spacing;
  no_spacing.spacing = 0.0;
  CHECK_THROWS(planner::planCoverage(m, no_spacing));
  planner::CoverageParams bad;
  bad.headings = 2;
  CHECK_THROWS(planner::planCoverage(m, bad));
}

TEST_CASE("obstacle cutting a lane gets a via-point detour", "[planner][coverage]") {
  planner::FloorMap m;
  m.rooms.push_back({"hall", testing::rect(0, 0, 6, 2), common::Pose2(0.5, 1.0, 0.0)});
  const auto outer = testing::rect(0, 0, 6, 2);
  for (size_t i = 0; i < 4; ++i) m.blocking.push_back({outer[i], outer[(i + 1) % 4]});
  // A wall across most of the hall: lanes on either side of its tip.
  m.blocking.push_back({{3.0, 0.0}, {3.0, 1.4}});
  planner::CoverageParams p;
  p.spacing = 0.4;
  p.clearance = 0.2;
  const auto plan = planner::planCoverage(m, p);
  int via = 0;
  for (const auto& w : plan.legs[0].waypoints) via += !w.isCapture();
  CHECK(via >= 1);
  // The wall hides the region behind it from the station.
  CHECK_FALSE(plan.dropped.empty());
  for (size_t i = 1; i < plan.legs[0].waypoints.size(); ++i) {
    CHECK(m.segmentFree(plan.legs[0].waypoints[i - 1].position, plan.legs[0].waypoints[i].position,
                        p.clearance - 1e-9));
  }
}
