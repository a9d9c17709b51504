// The distance to the surface a test view faces, and the one-view results grouped by it.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "common/angle.h"
#include "experiments/experiment_facing_distance.h"
#include "experiments/experiment_positions.h"
#include "sim/world.h"

using namespace tether;
using namespace tether::experiments;
using common::Pose2;

namespace {

// A 4 m x 4 m room with a box as tall as a desk at x = 2..2.5 and one lower than the camera
// (0.35 m) at y = 3..3.5.
sim::World roomWithBoxes() {
  return sim::worldFromYaml(R"(
walls:
  - {a: [0, 0], b: [4, 0]}
  - {a: [4, 0], b: [4, 4]}
  - {a: [4, 4], b: [0, 4]}
  - {a: [0, 4], b: [0, 0]}
boxes:
  - {center: [2.25, 1.0], size: [0.5, 0.6], height: 0.75}
  - {center: [1.0, 3.25], size: [0.6, 0.5], height: 0.2}
rooms:
  - {name: r, polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], base_station: [0.5, 0.5, 0]}
base: {start: [0.5, 0.5, 0]}
explorer: {start: [1.0, 2.0, 0]}
)",
                            "boxes.yaml");
}

PositionTrial trial(double facing, bool accepted, int at_truth, bool featureless, double err_x) {
  PositionTrial t;
  t.truth = Pose2(1.0, 1.0, 0.0);
  common::PoseWithCovariance fix;
  fix.pose = t.truth;
  t.tracker.explorer = fix;
  t.vision.pose = Pose2(1.0 + err_x, 1.0, 0.0);
  t.vision.accepted = accepted;
  t.vision.featureless = featureless;
  t.landmarks_at_truth = at_truth;
  t.facing_distance_m = facing;
  return t;
}

}  // namespace

TEST_CASE("facingDistance is the range along the optical axis to the first wall or tall box",
          "[experiment][facing]") {
  const sim::World w = roomWithBoxes();
  // Looking +x from (1, 1): the desk's near face at x = 2.
  CHECK(facingDistance(w, Pose2(1.0, 1.0, 0.0)) == Approx(1.0));
  // Looking +x from (1, 2): past the desk, the east wall.
  CHECK(facingDistance(w, Pose2(1.0, 2.0, 0.0)) == Approx(3.0));
  // Looking +y from (1, 2): the low box is under the camera's axis; the north wall is faced.
  CHECK(facingDistance(w, Pose2(1.0, 2.0, common::kPi / 2)) == Approx(2.0));
  // Looking at 45 degrees from (3, 3): the corner (4, 4) is sqrt(2) away.
  CHECK(facingDistance(w, Pose2(3.0, 3.0, common::kPi / 4)) == Approx(std::sqrt(2.0)));
  // From outside the room, looking away from it: nothing.
  CHECK(std::isinf(facingDistance(w, Pose2(5.0, 1.0, 0.0))));
  // The shipped lab: its north wall is at y = 5.
  CHECK(facingDistance(sim::loadWorld("lab"), Pose2(3.0, 4.4, common::kPi / 2)) == Approx(0.6));
}

TEST_CASE("the open lab's mapped floor faces its walls from 1.6 m or more",
          "[experiment][facing]") {
  // Experiment 2's world: the paper's "larger open area". Along the four axes, only the table
  // on the floor is nearer; everything else is the walls or corner furniture 1.6 m away or more.
  const sim::World w = sim::loadWorld("open_lab");
  REQUIRE(w.rooms.size() == 1u);
  const auto& poly = w.rooms[0].polygon;
  int views = 0, near_table = 0;
  for (double x = poly[0].x() + 0.05; x < poly[2].x(); x += 0.25) {
    for (double y = poly[0].y() + 0.05; y < poly[2].y(); y += 0.25) {
      if (w.insideBox({x, y}) || w.clearance({x, y}) < 0.3) continue;
      for (int k = 0; k < 4; ++k) {
        const Pose2 view(x, y, k * common::kPi / 2);
        const double d = facingDistance(w, view);
        ++views;
        INFO("at " << x << " " << y << " heading " << 90 * k);
        if (d < 1.55) {
          // The table at (6.5, 5.5), 0.6 m wide, turned 20 degrees.
          CHECK((Eigen::Vector2d(x, y) - Eigen::Vector2d(6.5, 5.5)).norm() < 2.0);
          ++near_table;
        }
      }
    }
  }
  CHECK(views > 1500);
  CHECK(near_table > 0);
  CHECK(near_table < views / 20);
}

TEST_CASE("byFacingDistance counts views, rejections and errors per distance band",
          "[experiment][facing]") {
  const std::vector<PositionTrial> trials{
      trial(0.5, false, 2, true, 0.0),    // near: unmapped and featureless
      trial(0.9, false, 30, false, 0.0),  // near: mapped, rejected all the same
      trial(0.8, true, 30, false, 0.04),  // near: accepted, 4 cm off
      trial(1.0, true, 40, false, 0.02),  // the edge belongs to the band above it
      trial(3.0, true, 60, false, 0.01),
      trial(std::numeric_limits<double>::infinity(), false, 0, false, 0.0)};
  const auto bands = byFacingDistance(trials, {1.0, 2.0});
  REQUIRE(bands.size() == 3);
  CHECK(bands[0].from_m == 0.0);
  CHECK(bands[0].to_m == 1.0);
  CHECK(bands[0].views == 3);
  CHECK(bands[0].rejections.rejected == 2);
  CHECK(bands[0].rejections.unmapped == 1);
  CHECK(bands[0].rejections.featureless == 1);
  CHECK(bands[0].vs_tracker.n == 1);
  CHECK(bands[0].vs_tracker.mean_cm == Approx(4.0));
  CHECK(bands[1].views == 1);
  CHECK(bands[1].rejections.rejected == 0);
  CHECK(bands[1].vs_tracker.mean_cm == Approx(2.0));
  CHECK(std::isinf(bands[2].to_m));
  CHECK(bands[2].views == 2);
  CHECK(bands[2].rejections.rejected == 1);
  CHECK(bands[2].rejections.unmapped == 1);
  const auto j = toJson(bands);
  CHECK(j[2]["to_m"].is_null());
  CHECK(j[0]["rejected"] == 2);
  CHECK(j[1]["vs_tracker"]["mean_cm"].get<double>() == Approx(2.0));
  // The summary carries the report's bands.
  const PositionSummary s = summarizeTrials(trials);
  CHECK(s.by_facing_distance.size() == facingDistanceEdges().size() + 1);
  int views = 0;
  for (const auto& b : s.by_facing_distance) views += b.views;
  CHECK(views == 6);
  CHECK_THROWS_AS(byFacingDistance(trials, {1.0, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(byFacingDistance(trials, {0.0}), std::invalid_argument);
}
