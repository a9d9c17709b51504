// The explorer's mapping logic closed-loop with the base's logic and the simulator library, no
// bus: the explorer plans each leg on the floor the base's laser mapped, covers it, and the two
// hand over between stations through the typed handshake.
#include <catch2/catch.hpp>
#include <cmath>

#include "base_robot/base_tracker_node.h"
#include "common/angle.h"
#include "common/target_geometry.h"
#include "explorer_robot/mapping_node.h"
#include "sim/floor_plan_export.h"
#include "sim/simulation.h"

using namespace tether;
using explorer_robot::MappingNode;
using sim::RobotId;

namespace {

struct ClosedLoop {
  sim::Simulation sim;
  base_robot::BaseTrackerNode base;
  MappingNode explorer;
  std::vector<explorer_robot::CaptureRecord> captures;
  std::vector<common::Pose2> truth_at_capture;

  static base_robot::BaseNodeParams baseParams(const sim::World& w, bool site) {
    base_robot::BaseNodeParams p;
    p.start.pose = w.base_start;
    if (site)
      for (const auto& r : w.rooms) p.site.push_back({r.name, r.base_station, r.polygon});
    return p;
  }
  static explorer_robot::MappingNodeParams explorerParams(const sim::World& w, double spacing) {
    explorer_robot::MappingNodeParams p;
    p.start = w.explorer_start;
    p.coverage.spacing = spacing;
    p.coverage.base_radius = w.base.radius;
    p.coverage.sight_margin = common::ThreePlaneTarget{}.fin_length;
    return p;
  }

  ClosedLoop(const std::string& world, double spacing, bool site,
             std::optional<common::OccupancyGrid> floor_plan = std::nullopt)
      : sim(sim::loadWorld(world)),
        base(baseParams(sim.world(), site)),
        explorer(explorerParams(sim.world(), spacing), {}, std::move(floor_plan)) {}

  void command(RobotId id, double v, double omega) {
    if (v == 0.0 && omega == 0.0) {
      sim.stop(id);
    } else {
      sim.command(id, {v, omega});
    }
  }

  // A crashed explorer started again on its session's captures, where it stands.
  void restartExplorer(double spacing) {
    explorer = MappingNode(explorerParams(sim.world(), spacing), captures);
  }

  // Runs until the mission is done, `limit_s` of simulated time has passed, or `max_captures`
  // were taken.
  void run(double limit_s, std::size_t max_captures = 1u << 30) {
    const auto& lp = sim.world().laser;
    while (sim.time() < limit_s && !explorer.mission().done() && captures.size() < max_captures) {
      const auto ev = sim.step();
      const int64_t now = sim.utime();
      if (ev.odom_due) {
        if (const auto cmd = base.onOdometry(now, sim.takeOdometry(RobotId::kBase).pose))
          command(RobotId::kBase, cmd->stop ? 0.0 : cmd->v, cmd->stop ? 0.0 : cmd->omega);
        explorer.onOdometry(now, sim.takeOdometry(RobotId::kExplorer).pose);
        if (explorer.ekf().initialized()) base.onExplorerPose(now, explorer.ekf().estimate());
      }
      if (ev.laser_due) {
        const auto scan =
            tracker::LaserScan::uniform(sim.laserScan(), sim::laserAngleMin(),
                                        sim::laserIncrement(lp), lp.range_min, lp.range_max);
        const auto rep = base.onLaserScan(now, scan);
        base.mapFloor(now, scan);
        if (rep.valid) explorer.onTracker(now, rep.explorer);
      }
      if (const auto a = base.announcement(now)) explorer.onBase(*a);
      if (const auto g = base.floorGrid(now)) explorer.onFloorGrid(*g);
      if (!ev.odom_due) continue;
      const auto out = explorer.step(now);
      command(RobotId::kExplorer, out.cmd.v, out.cmd.omega);
      if (out.request) base.onExplorerRequest(*out.request);
      if (out.image_request) {
        // The camera answers at once; the logic needs no pixels.
        captures.push_back(explorer.captureRecord(now));
        truth_at_capture.push_back(sim.truePose(RobotId::kExplorer));
        explorer.captureStored();
      }
    }
  }

  // The share of the world's free floor (clear of walls and boxes by `clearance`) lying within
  // one spacing of a capture.
  double coverage(double spacing, double clearance) const {
    const auto& w = sim.world();
    const auto [lo, hi] = w.bounds();
    int free = 0, covered = 0;
    for (double y = lo.y() + 0.025; y < hi.y(); y += 0.05) {
      for (double x = lo.x() + 0.025; x < hi.x(); x += 0.05) {
        const Eigen::Vector2d q(x, y);
        if (w.roomAt(q) < 0 || w.insideBox(q) || w.clearance(q) < clearance) continue;
        ++free;
        for (const auto& c : captures) {
          if ((c.fused.translation() - q).norm() <= spacing) {
            ++covered;
            break;
          }
        }
      }
    }
    return free ? double(covered) / free : 0.0;
  }
};

}  // namespace

TEST_CASE("the explorer maps the floor the base's laser saw, and finishes", "[explorer][mapping]") {
  ClosedLoop loop("tiny", 0.4, /*site=*/true);
  loop.run(900.0);
  REQUIRE(loop.explorer.mission().done());
  CHECK(loop.explorer.legsPlanned() == 1);
  CHECK(loop.captures.size() >= 14);
  // The floor the explorer hid from the laser at first was mapped on a second pass.
  CHECK(loop.explorer.counters().count("completion_passes"));
  double worst = 0.0;
  for (std::size_t k = 0; k < loop.captures.size(); ++k) {
    worst = std::max(
        worst,
        (loop.captures[k].fused.translation() - loop.truth_at_capture[k].translation()).norm());
  }
  CHECK(worst < 0.01);
  CHECK(loop.coverage(0.4, 0.3) > 0.9);
}

TEST_CASE("an explorer restarted on its captures does not take them again", "[explorer][mapping]") {
  ClosedLoop whole("tiny", 0.4, /*site=*/true);
  whole.run(900.0);
  REQUIRE(whole.explorer.mission().done());
  ClosedLoop loop("tiny", 0.4, /*site=*/true);
  loop.run(900.0, 7);
  REQUIRE(loop.captures.size() == 7);
  loop.restartExplorer(0.4);
  loop.run(1800.0);
  REQUIRE(loop.explorer.mission().done());
  // No place and heading taken twice, and about as many captures as an uninterrupted run.
  for (std::size_t a = 0; a < loop.captures.size(); ++a) {
    for (std::size_t b = a + 1; b < loop.captures.size(); ++b) {
      const auto& p = loop.captures[a].fused;
      const auto& q = loop.captures[b].fused;
      const bool same = (p.translation() - q.translation()).norm() < 0.05 &&
                        std::abs(common::angleDiff(p.theta, q.theta)) < 0.2;
      INFO("captures " << a << " and " << b);
      CHECK_FALSE(same);
    }
  }
  CHECK(std::abs(static_cast<int>(loop.captures.size()) -
                 static_cast<int>(whole.captures.size())) <= 3);
  CHECK(loop.coverage(0.4, 0.3) > 0.9);
}

TEST_CASE("two rooms: the base chooses the doorway and the explorer follows",
          "[explorer][mapping][stations]") {
  ClosedLoop loop("two_rooms", 0.5, /*site=*/false);
  loop.run(4000.0);
  INFO("phase " << loop.explorer.phaseName() << ", mission "
                << explorer_robot::Mission::stateName(loop.explorer.mission().state()) << ", base "
                << common::stateName(loop.base.state()) << " at " << loop.base.station()
                << ", captures " << loop.captures.size() << ", sim " << loop.sim.time() << " s"
                << ", collisions " << loop.sim.counters().collisions[1] << ", truth "
                << loop.sim.truePose(RobotId::kExplorer).vector().transpose() << ", est "
                << loop.explorer.ekf().pose().vector().transpose());
  REQUIRE(loop.explorer.mission().done());
  CHECK(loop.explorer.legsPlanned() == 2);
  const auto& st = loop.explorer.stations();
  REQUIRE(st.size() == 2);
  CHECK(std::abs(st[1].x - 4.0) < 0.5);  // at the doorway (x = 4, y 1.5 to 2.5)
  CHECK(std::abs(st[1].y - 2.0) < 0.5);
  CHECK(loop.coverage(0.5, 0.3) > 0.9);
  CHECK(loop.sim.counters().collisions[static_cast<int>(RobotId::kExplorer)] == 0);
}

TEST_CASE("with a floor plan the explorer plans on it, not on the base's grid",
          "[explorer][mapping]") {
  const sim::World world = sim::loadWorld("tiny");
  ClosedLoop loop("tiny", 0.4, /*site=*/true, sim::worldFloorPlan(world));
  loop.run(900.0);
  REQUIRE(loop.explorer.mission().done());
  // The floor plan shows all the floor at once: no second pass.
  CHECK_FALSE(loop.explorer.counters().count("completion_passes"));
  CHECK(loop.coverage(0.4, 0.3) > 0.9);
}
