// Twins (localization/landmark_twins.h): landmarks of a periodic texture that look alike from poses
// a period apart, and the localizer's use of them. tiny's west wall is a picture tiled every
// 1.2 m along y: looking west from (0.7, 0.4) or from (0.7, 1.6) the views are nearly the same.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "learning/map_learner.h"
#include "learning/training_set.h"
#include "localization/landmark_twins.h"
#include "localization/map_localizer.h"
#include "sim/world.h"
#include "tests/localization/test_localization_fixture.h"

using namespace tether;
using tether::testing::cameraInfo;
using tether::testing::renderAt;

namespace {

// A map learned from images rendered on an nx x ny grid of poses `step` apart from (x0, y0),
// all looking at `theta` (one heading group).
landmarks::LandmarkMap gridMap(const sim::World& world, double x0, double y0, double step, int nx,
                               int ny, double theta, uint64_t seed) {
  const auto cam = cameraInfo(world.explorer_camera);
  std::mt19937_64 rng(seed);
  learning::TrainingSet set;
  set.camera = cam;
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      learning::TrainingImage ti;
      ti.pose = common::Pose2(x0 + step * ix, y0 + step * iy, theta);
      ti.image = renderAt(world, ti.pose, &rng);
      ti.heading_id = 0;
      set.images.push_back(ti);
    }
  }
  return learning::learnMap(set, learning::groupByHeading(set.images), cam, {}).map;
}

struct WestWallMap {
  sim::World world;
  landmarks::LandmarkMap map;
};

// Looking west over a strip 12.5 cm apart: x 0.6..1.0, y 0.3..1.7 (both periods of the wall).
const WestWallMap& westWallMap() {
  static const WestWallMap m = [] {
    WestWallMap w;
    w.world = sim::loadWorld("tiny");
    w.map = gridMap(w.world, 0.6, 0.3, 0.125, 4, 12, common::kPi, 11);
    return w;
  }();
  return m;
}

}  // namespace

TEST_CASE("consensus shifts: the largest clusters, each with enough votes", "[localizer][twins]") {
  const std::vector<Eigen::Vector2d> shifts{{0.0, 1.2}, {0.02, 1.19}, {-0.01, 1.21},
                                            {0.5, 0.0}, {0.52, 0.01}, {-0.9, 0.4}};
  const auto two = localization::consensusShifts(shifts, 0.05, 2, 5);
  REQUIRE(two.size() == 2);
  CHECK(two[0].x() == Approx(0.01 / 3).margin(1e-9));
  CHECK(two[0].y() == Approx(1.2).margin(1e-9));
  CHECK(two[1].x() == Approx(0.51).margin(1e-9));
  CHECK(localization::consensusShifts(shifts, 0.05, 2, 1).size() == 1);
  CHECK(localization::consensusShifts(shifts, 0.05, 4, 5).empty());
  CHECK(localization::consensusShifts({}, 0.05, 1, 5).empty());
}

TEST_CASE("landmarks of a tiled wall have twins a period apart", "[localizer][twins]") {
  const auto& w = westWallMap();
  REQUIRE(w.map.headings.size() == 1);
  const auto& group = w.map.headings.front();
  INFO(group.landmarks.size() << " landmarks");
  REQUIRE(group.landmarks.size() >= 20);
  std::vector<landmarks::LandmarkPredictor> predictors;
  for (const auto& lm : group.landmarks) predictors.emplace_back(lm);
  const auto twins = localization::findTwins(group, predictors);
  REQUIRE(twins.size() == group.landmarks.size());
  int with = 0, at_period = 0, total = 0;
  for (size_t l = 0; l < twins.size(); ++l) {
    with += !twins[l].empty();
    for (const auto& t : twins[l]) {
      ++total;
      CHECK(t.twin != static_cast<int>(l));
      CHECK(t.shift.norm() >= 0.15);
      // The wall's period along y, either way (x: the same distance from the wall).
      at_period += std::abs(std::abs(t.shift.y()) - 1.2) < 0.06 && std::abs(t.shift.x()) < 0.06;
      // Symmetric: the twin has this landmark as its twin, shifted back.
      bool back = false;
      for (const auto& r : twins[t.twin])
        back = back || (r.twin == static_cast<int>(l) && (r.shift + t.shift).norm() < 0.05);
      CHECK(back);
    }
  }
  INFO(with << " landmarks with twins, " << total << " twins, " << at_period << " at the period");
  CHECK(with >= 4);
  CHECK(at_period >= 0.8 * total);
}

TEST_CASE("twins are found when both copies of the picture share the best-matching image",
          "[localizer][twins]") {
  // 1.5-1.75 m from the wall each image shows both copies of the tiled picture, so a landmark's
  // best-correlated template pair with its twin is two points of one image; from there the
  // period's shift leaves the twin's support. The pairs seen a period apart must be tried too.
  static const landmarks::LandmarkMap map =
      gridMap(westWallMap().world, 1.5, 0.3, 0.125, 3, 12, common::kPi, 12);
  REQUIRE(map.headings.size() == 1);
  const auto& group = map.headings.front();
  std::vector<landmarks::LandmarkPredictor> predictors;
  for (const auto& lm : group.landmarks) predictors.emplace_back(lm);
  const auto twins = localization::findTwins(group, predictors);
  int with_period = 0, total = 0, at_period = 0;
  for (const auto& ts : twins) {
    bool any = false;
    for (const auto& t : ts) {
      ++total;
      const bool period =
          std::abs(std::abs(t.shift.y()) - 1.2) < 0.06 && std::abs(t.shift.x()) < 0.1;
      at_period += period;
      any = any || period;
    }
    with_period += any;
  }
  INFO(group.landmarks.size() << " landmarks, " << with_period << " with a twin at the period, "
                              << total << " twins, " << at_period << " at the period");
  // Measured: 17 of 37 landmarks; trying only the best-correlated template pair, 10.
  CHECK(with_period >= 0.4 * group.landmarks.size());
  CHECK(at_period >= 0.8 * total);
}

TEST_CASE("a view of a tiled wall is checked against the other period", "[localizer][twins]") {
  const auto& w = westWallMap();
  // Views of both periods. The map holds fewer landmarks near the strip's north end, so there
  // the other period scores higher (measured: 30-46 against 25): such a view is placed a period
  // off, twins or not. What the twins change is that the other place is looked at at all: a
  // rival for the ambiguity test, or the estimate where it scores higher.
  auto run = [&](const localization::LocalizerParams& params, int* rivals, int* elsewhere) {
    const localization::MapLocalizer localizer(w.map, params);
    localization::LocalizeOptions o;
    o.heading_hint = common::kPi;
    std::mt19937_64 rng(3);
    *rivals = *elsewhere = 0;
    for (const double y : {0.35, 0.45, 0.55, 0.6, 1.4, 1.5, 1.55, 1.65}) {
      const common::Pose2 truth(0.75, y, common::kPi);
      const auto r = localizer.localize(renderAt(w.world, truth, &rng), o);
      INFO("truth y " << y << ": estimate (" << r.pose.x << ", " << r.pose.y << "), ratio "
                      << r.log_likelihood_ratio << ", rival " << r.rival_log_likelihood_ratio
                      << ", " << (r.accepted ? "accepted" : r.reason));
      // The other period was verified, and explains the view well.
      *rivals += r.rival_log_likelihood_ratio >= params.acceptance.min_log_likelihood_ratio;
      // Accepted: at the view's place or a period off, nowhere else.
      const double off = std::hypot(r.pose.x - truth.x, r.pose.y - truth.y);
      if (r.accepted) CHECK((off < 0.1 || std::abs(off - 1.2) < 0.1));
      *elsewhere += r.accepted && off > 0.1;
    }
  };
  int rivals = 0, elsewhere = 0;
  run({}, &rivals, &elsewhere);
  CHECK(rivals >= 7);
  CHECK(elsewhere <= 4);
  localization::LocalizerParams no_twins;
  no_twins.refiners.twin_min_votes = 0;
  run(no_twins, &rivals, &elsewhere);
  CHECK(rivals == 0);
}

TEST_CASE("a rejected view of a tiled box is tried again from its ambiguous matches",
          "[localizer][twins]") {
  // The lab's tall box at x = 5.7 carries a picture tiled every 0.4 m; seen from 1.5-2 m it
  // fills the view with alike tiles. Every tile's landmarks match a candidate about as well, so
  // few matches are unambiguous and the pose search may start nowhere near the view's place
  // (on exp2's views the right pose then found 83 of 89 landmarks). The second try starts from
  // each candidate's best landmark, ambiguous or not.
  const sim::World world = sim::loadWorld("lab");
  const auto map = gridMap(world, 3.2, 0.8, 0.1, 9, 8, 0.0, 4);
  std::mt19937_64 rng(5);
  localization::LocalizerParams once;
  once.verification.retry_ambiguous = false;
  const localization::MapLocalizer first_only(map, once), with_retry(map);
  localization::LocalizeOptions o;
  o.heading_hint = 0.0;
  std::uniform_real_distribution<double> ux(3.3, 3.95), uy(0.9, 1.45);
  int rejected_once = 0, rescued = 0;
  for (int k = 0; k < 30; ++k) {
    const common::Pose2 truth(ux(rng), uy(rng), 0.0);
    const cv::Mat image = renderAt(world, truth, &rng);
    const auto a = first_only.localize(image, o);
    const auto b = with_retry.localize(image, o);
    const double off = std::hypot(b.pose.x - truth.x, b.pose.y - truth.y);
    INFO("truth (" << truth.x << ", " << truth.y << "): first "
                   << (a.accepted ? "accepted" : a.reason) << "; with the retry (" << b.pose.x
                   << ", " << b.pose.y << ") " << (b.accepted ? "accepted" : b.reason));
    // An accepted first answer is kept as it is.
    if (a.accepted) {
      CHECK(b.accepted);
      CHECK(std::abs(b.pose.x - a.pose.x) < 1e-9);
      CHECK(std::abs(b.pose.y - a.pose.y) < 1e-9);
      continue;
    }
    ++rejected_once;
    if (!b.accepted) continue;
    ++rescued;
    // Accepted on the second try: at the view's place (measured: 5 of 9).
    CHECK(off < 0.1);
  }
  INFO(map.landmarkCount() << " landmarks; " << rejected_once << " rejected on the first try, "
                           << rescued << " accepted on the second");
  CHECK(rejected_once >= 5);
  CHECK(rescued >= 3);
}
