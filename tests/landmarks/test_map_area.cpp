#include <catch2/catch.hpp>

#include "landmarks/map_area.h"

using namespace tether;

namespace {

// A landmark seen from the given positions (the values it predicts do not matter here).
landmarks::LandmarkModel seenFrom(const std::vector<Eigen::Vector2d>& at) {
  Eigen::MatrixXd c(at.size(), 2);
  for (size_t i = 0; i < at.size(); ++i) c.row(i) = at[i].transpose();
  landmarks::LandmarkModel lm;
  lm.rbf = landmarks::RbfModel::fromParts(c, Eigen::MatrixXd::Zero(at.size(), 2),
                                          Eigen::Vector2d(160, 120), 0.3, 1e-3);
  return lm;
}

}  // namespace

TEST_CASE("a map's area: its landmarks' training positions and their spacing",
          "[landmarks][area]") {
  // A 5 x 4 grid at 25 cm, seen by two landmarks of one group and one of another, which saw
  // the same waypoints a few mm off (the tracker's noise).
  std::vector<Eigen::Vector2d> left, right, shifted;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d p(1.0 + 0.25 * i, 2.0 + 0.25 * j);
      (i < 3 ? left : right).push_back(p);
      shifted.push_back(p + Eigen::Vector2d(0.004, -0.003));
    }
  }
  landmarks::LandmarkMap map;
  map.headings.resize(2);
  map.headings[0].landmarks = {seenFrom(left), seenFrom(right)};
  map.headings[1].landmarks = {seenFrom(shifted)};
  const landmarks::MapArea area(map);
  CHECK(area.positions().size() == 20);
  CHECK(area.spacing() == Approx(0.25).margin(0.006));
  CHECK(area.contains({1.5, 2.4}));        // inside the grid
  CHECK(area.contains({2.2, 2.0}));        // one spacing beyond its east edge
  CHECK_FALSE(area.contains({2.3, 2.0}));  // farther
  CHECK(area.contains({2.3, 2.0}, 2.0));   // unless two spacings are allowed
  CHECK_FALSE(area.contains({1.5, 1.6}));  // south of it
  CHECK(area.distance({1.0, 1.5}) == Approx(0.5).margin(0.006));

  // The spacing alone: coincident positions do not count, fewer than two have none.
  CHECK(landmarks::medianSpacing({{0, 0}, {0, 0}, {0.3, 0}, {0.3, 0.2}}) == Approx(0.3));
  CHECK(landmarks::medianSpacing({{1, 1}}) == 0.0);
  CHECK(landmarks::medianSpacing({}) == 0.0);

  landmarks::LandmarkMap empty;
  empty.headings.resize(1);
  CHECK_THROWS_AS(landmarks::MapArea(empty), std::invalid_argument);
}
