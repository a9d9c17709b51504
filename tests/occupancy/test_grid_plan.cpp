// A leg planned on the base's own grid: every capture waypoint lies on free floor, in the
// tracker's view, and the free floor it sees is covered.
#include <catch2/catch.hpp>

#include "grid_fixture.h"
#include "planner/coverage_plan.h"
#include "planner/grid_floor.h"
#include "planner/router.h"

using namespace tether;
using Eigen::Vector2d;

TEST_CASE("a leg on the base's grid stays on seen free floor and covers it",
          "[occupancy][planner]") {
  const sim::World world = sim::loadWorld("tiny");
  const common::OccupancyGrid g = testing::baseGridOf(world, 10, world.explorer_start);
  planner::FloorMap map;
  map.grid = std::make_shared<planner::GridFloor>(g);
  planner::CoverageParams p;
  p.spacing = 0.4;
  p.base_radius = 0.2;
  p.sight_margin = 0.25;
  planner::LegSpec spec;
  spec.base_station = world.base_start;
  spec.start = world.explorer_start.translation();
  std::vector<planner::DroppedWaypoint> dropped;
  const planner::Leg leg = planner::planLeg(map, spec, p, &dropped);
  int captures = 0;
  for (const auto& w : leg.waypoints) {
    INFO("waypoint at " << w.position.transpose());
    CHECK(g.freeAt(w.position));
    // Truth: clear of the world's walls and box by the explorer's clearance.
    CHECK(world.clearance(w.position) >= p.clearance - 0.06);
    CHECK_FALSE(world.insideBox(w.position));
    if (w.isCapture()) {
      ++captures;
      CHECK(planner::visibilityProblem(map, world.base_start, w.position, p).empty());
      CHECK(world.lineOfSight(world.base_start.translation(), w.position));
    }
  }
  CHECK(captures >= 4);
  // The free floor the grid knows, clear enough to stand on, in view and reachable from where
  // the explorer stands, is within half a spacing (plus the planner's sampling tolerance) of a
  // capture waypoint along both axes. (What the explorer's own target hides from the laser at
  // first may cut the floor in parts: the other parts are planned on a later, fuller grid.)
  planner::FloorMap with_base = map;
  with_base.keep_out.push_back({world.base_start.translation(), p.base_radius});
  const planner::Router router(with_base, world.base_start, p,
                               [&](const Vector2d& q) { return with_base.isFree(q, p.clearance); });
  const auto reachable = router.reachableFrom(*spec.start);
  int checked = 0;
  for (double y = 0.02; y < 2.0; y += 0.07) {
    for (double x = 0.02; x < 2.5; x += 0.07) {
      const Vector2d q(x, y);
      // (Well inside the free floor: the planner samples it at a quarter spacing.)
      if (!map.isFree(q, p.clearance + p.spacing / 4.0) || !reachable(q) ||
          (q - world.base_start.translation()).norm() < p.base_radius + p.clearance ||
          !planner::visibilityProblem(map, world.base_start, q, p).empty()) {
        continue;
      }
      double best = 1e9;
      for (const auto& w : leg.waypoints)
        if (w.isCapture()) best = std::min(best, (w.position - q).cwiseAbs().maxCoeff());
      INFO("uncovered free cell at " << q.transpose());
      CHECK(best <= 0.5 * p.spacing + p.spacing / 8.0);
      ++checked;
    }
  }
  CHECK(checked > 20);
}

// Distance from c to the segment a-b.
static double segmentDistance(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  const Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

TEST_CASE("a leg that starts where the explorer stands in its own shadow goes round the base",
          "[occupancy][planner]") {
  // A resumed session: the base maps the floor afresh while the explorer stands near it, so the
  // floor around the explorer is unknown, and what is left to cover lies beyond the base.
  const sim::World world = sim::loadWorld("tiny");
  const common::Pose2 explorer(1.03, 1.08, 1.59);
  const common::OccupancyGrid g = testing::baseGridOf(world, 10, explorer);
  planner::FloorMap map;
  map.grid = std::make_shared<planner::GridFloor>(g);
  planner::CoverageParams p;
  p.spacing = 0.2;
  p.headings = 4;
  p.base_radius = 0.2;
  planner::LegSpec spec;
  spec.base_station = world.base_start;
  spec.start = explorer.translation();
  spec.excluded = [](const Vector2d& q) { return q.y() > 0.65 || q.x() > 1.0; };
  const planner::Leg leg = planner::planLeg(map, spec, p, nullptr);
  REQUIRE(leg.waypoints.size() >= 2);
  Vector2d at = explorer.translation();
  for (const auto& w : leg.waypoints) {
    INFO("move " << at.transpose() << " -> " << w.position.transpose());
    // The bodies never touch (the simulator's collision), with a margin for the controller.
    CHECK(segmentDistance(at, w.position, world.base_start.translation()) >=
          world.base.radius + world.explorer.radius + 0.03);
    at = w.position;
  }
}

TEST_CASE("a grid's unknown cells are filled in where an earlier grid saw them free",
          "[occupancy]") {
  common::OccupancyGrid live(4, 1, 0.5, Vector2d(0, 0));
  live.at(0, 0) = common::OccupancyGrid::kFree;
  live.at(1, 0) = common::OccupancyGrid::kOccupied;  // unknown: cells 2 and 3
  common::OccupancyGrid prior(8, 2, 0.25, Vector2d(0, 0), common::OccupancyGrid::kFree);
  for (int j = 0; j < 2; ++j)  // around cell 3's centre (1.75, 0.25)
    for (int i = 6; i < 8; ++i) prior.at(i, j) = common::OccupancyGrid::kOccupied;
  const common::OccupancyGrid merged = live.withPriorFree(prior);
  CHECK(merged.freeCell(0, 0));
  CHECK(merged.occupiedCell(1, 0));  // what the sensor sees now stands
  CHECK(merged.freeCell(2, 0));      // hidden now, seen free before
  CHECK(merged.unknownCell(3, 0));   // the earlier grid did not see it free either
}
