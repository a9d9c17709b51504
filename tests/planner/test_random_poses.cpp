#include <catch2/catch.hpp>

#include "common/angle.h"
#include "floor_fixture.h"
#include "planner/random_poses.h"

using namespace tether;

TEST_CASE("random free poses are free, seeded and uniform over the rooms", "[planner][random]") {
  const auto m = testing::twoRooms();
  const auto a = planner::randomFreePoses(m, 2000, 0.3, 42);
  const auto b = planner::randomFreePoses(m, 2000, 0.3, 42);
  const auto c = planner::randomFreePoses(m, 2000, 0.3, 43);
  REQUIRE(a.size() == 2000);
  int room1 = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    CHECK(m.isFree(a[k].translation(), 0.3));
    CHECK(a[k].x == b[k].x);
    room1 += m.roomAt(a[k].translation()) == 0;
  }
  CHECK(a[0].x != c[0].x);
  // Two rooms of the same free area (up to their boxes): about half each (5 sigma: +-112).
  CHECK(std::abs(room1 - 1000) < 120);
  planner::FloorMap empty;
  CHECK_THROWS(planner::randomFreePoses(empty, 1, 0.3, 1));
}

TEST_CASE("random walks stay in free space", "[planner][random]") {
  const auto m = testing::twoRooms();
  planner::RandomWalkParams p;
  const common::Pose2 start(1.0, 1.0, 0.0);
  const auto walk = planner::randomWalk(m, start, 300, p, 7);
  REQUIRE(walk.size() == 300);
  common::Pose2 prev = start;
  double travelled = 0.0;
  for (const auto& q : walk) {
    CHECK(m.segmentFree(prev.translation(), q.translation(), p.clearance - 1e-9));
    const double l = (q.translation() - prev.translation()).norm();
    CHECK((l == 0.0 || (l >= p.step_min - 1e-9 && l <= p.step_max + 1e-9)));
    travelled += l;
    prev = q;
  }
  CHECK(travelled > 300 * p.step_min * 0.8);
  const auto again = planner::randomWalk(m, start, 300, p, 7);
  CHECK(again.back().x == walk.back().x);
  CHECK_THROWS(planner::randomWalk(m, common::Pose2(4.0, 0.5, 0.0), 5, p, 1));  // in the divider
}

TEST_CASE("random walks take only the steps the caller allows", "[planner][random]") {
  const auto m = testing::twoRooms();
  planner::RandomWalkParams p;
  const common::Pose2 start(1.0, 1.0, 0.0);
  // Stops within 0.8 m of (1.2, 1.2), e.g. where a map was learned.
  const Eigen::Vector2d centre(1.2, 1.2);
  int asked = 0;
  const auto walk = planner::randomWalk(
      m, start, 100, p, 7, [&](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
        ++asked;
        CHECK(m.isFree(from, p.clearance - 1e-9));
        return (to - centre).norm() <= 0.8;
      });
  REQUIRE(walk.size() == 100);
  double travelled = 0.0;
  common::Pose2 prev = start;
  for (const auto& q : walk) {
    CHECK((q.translation() - centre).norm() <= 0.8 + 1e-9);
    travelled += (q.translation() - prev.translation()).norm();
    prev = q;
  }
  CHECK(asked >= 100);
  CHECK(travelled > 100 * p.step_min * 0.8);  // it still walks, not turns on the spot
  // Nothing allowed: every step turns on the spot.
  const auto stuck = planner::randomWalk(
      m, start, 3, p, 7, [](const Eigen::Vector2d&, const Eigen::Vector2d&) { return false; });
  REQUIRE(stuck.size() == 3);
  for (const auto& q : stuck) CHECK((q.translation() - start.translation()).norm() == 0.0);
  CHECK(std::abs(common::angleDiff(stuck[0].theta, common::kPi)) < 1e-9);
}
