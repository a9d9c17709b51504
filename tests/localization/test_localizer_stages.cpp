// The localizer's stages on their own (localization/localizer_search.h): candidates on the grid,
// optimisation, guided verification, the refiners and the acceptance decision, on the lab map
// shared by the localization tests, with a rendered view at a known pose.
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/angle.h"
#include "localization/localizer_acceptance.h"
#include "localization/localizer_candidates.h"
#include "localization/localizer_optimiser.h"
#include "localization/localizer_refiners.h"
#include "localization/localizer_verification.h"
#include "tests/localization/test_localization_fixture.h"

using namespace tether;
using namespace tether::landmarks;
using namespace tether::localization;

namespace {

// One search over a view at `truth`, built as MapLocalizer::solve builds it, with the group
// looking north as the only hypothesis.
struct StageSetup {
  const testing::LabMapFixture& f = testing::labMap();
  LocalizerParams params;
  SearchGrid grid;
  std::vector<LocalizerGroup> groups;
  std::vector<double> offsets{0.0};
  std::vector<HeadingHypothesis> hyps;
  std::vector<std::vector<std::vector<LandmarkMatch>>> matches;
  PreparedImage image;
  std::vector<const PreparedImage*> images;
  LocalizeOptions options;
  std::optional<SearchContext> ctx;

  explicit StageSetup(const common::Pose2& truth, const LocalizerParams& p = {}) : params(p) {
    grid = SearchGrid::over(f.map, params);
    for (const auto& h : f.map.headings)
      groups.push_back(LocalizerGroup::build(h, f.map, params, grid));
    const HeadingMap* north = f.map.nearestHeading(f.theta);
    REQUIRE(north);
    const int g = static_cast<int>(north - f.map.headings.data());
    hyps.push_back({g, north->reference_theta, {g}});
    std::mt19937_64 rng(7);
    const cv::Mat gray = testing::renderAt(f.world, truth, &rng);
    image = LandmarkMatcher::prepare(gray, f.map.attention, params.matcher);
    images.push_back(&image);
    matches.assign(1, std::vector<std::vector<LandmarkMatch>>(groups.size()));
    matches[0][g] = groups[g].matcher.match(image);
    ctx.emplace(f.map, params, groups, grid, offsets, hyps, matches, images, options,
                f.localizer->attitudePrior());
  }
};

double distance(const Eigen::Vector3d& x, const common::Pose2& p) {
  return std::hypot(x(0) - p.x, x(1) - p.y);
}

// The lab views look north at a wall 3 m ahead: the forward (y) error is well determined, while
// one view trades a sideways step for a turn (test_localization.cpp bounds the position at
// 40 cm, 8 cm on average). Within a training spacing, 5 cm forward and 3 degrees of heading.
void checkNear(const Eigen::Vector3d& x, const common::Pose2& truth) {
  INFO("at " << x.transpose() << ", truth " << truth.x << " " << truth.y << " " << truth.theta);
  CHECK(distance(x, truth) < 0.125);
  CHECK(std::abs(x(1) - truth.y) < 0.05);
  CHECK(std::abs(common::angleDiff(x(2), truth.theta)) < common::deg2rad(3.0));
}

}  // namespace

TEST_CASE("grid candidates: separated, best first, within the start gap", "[localizer][stages]") {
  const common::Pose2 truth(2.0, 2.1, testing::labMap().theta);
  StageSetup s(truth);
  REQUIRE(s.ctx->anyMatch());
  const std::vector<GridStart> starts = gridStarts(*s.ctx);
  REQUIRE(!starts.empty());
  CHECK(static_cast<int>(starts.size()) <= s.params.optimiser.starts);
  bool near_truth = false;
  for (size_t i = 0; i < starts.size(); ++i) {
    CHECK(starts[i].score <= starts[0].score);
    CHECK(starts[i].score >= starts[0].score - s.params.optimiser.start_gap);
    for (size_t j = 0; j < i; ++j) {
      const bool close = std::abs(starts[i].cx - starts[j].cx) <= 2 &&
                         std::abs(starts[i].cy - starts[j].cy) <= 2 &&
                         std::abs(starts[i].t - starts[j].t) <= 2;
      CHECK_FALSE(close);
    }
    const double x = s.grid.x0 + s.grid.step * starts[i].cx;
    const double y = s.grid.y0 + s.grid.step * starts[i].cy;
    near_truth = near_truth || std::hypot(x - truth.x, y - truth.y) < 3.0 * s.grid.step;
  }
  // The coarse grid only picks where to start, but one start is near the right pose.
  CHECK(near_truth);
}

TEST_CASE("optimisation climbs the posterior within the bounds", "[localizer][stages]") {
  const common::Pose2 truth(2.0, 2.1, testing::labMap().theta);
  StageSetup s(truth);
  const std::vector<GridStart> starts = gridStarts(*s.ctx);
  const std::vector<Optimum> optima = optimiseStarts(*s.ctx, starts);
  REQUIRE(optima.size() == starts.size());
  for (size_t i = 1; i < optima.size(); ++i) CHECK(optima[i].lp <= optima[i - 1].lp);
  const PosePosterior& post = *s.ctx->bottom_up[0].post;
  for (const GridStart& st : starts) {
    Eigen::Vector3d lo, hi;
    s.ctx->boundsOf(st.h, &lo, &hi);
    const Eigen::Vector3d x0(s.grid.x0 + s.grid.step * st.cx, s.grid.y0 + s.grid.step * st.cy,
                             s.hyps[st.h].theta_center + st.t * s.ctx->step_t);
    const Eigen::Vector3d x =
        optimisePose(post, x0, lo, hi, 0.0, s.params.optimiser.max_evaluations);
    CHECK(post.logPosterior(x) >= post.logPosterior(x0) - 1e-9);
    CHECK(((x - lo).array() >= 0.0).all());
    CHECK(((hi - x).array() >= 0.0).all());
  }
  // The best optimum of a textured view is near the right pose.
  checkNear(optima.front().x, truth);
}

TEST_CASE("guided verification finds what is in view at the right pose, not 30 cm off",
          "[localizer][stages]") {
  const common::Pose2 truth(2.0, 2.1, testing::labMap().theta);
  StageSetup s(truth);
  const Eigen::Vector3d at(truth.x, truth.y, truth.theta);
  const VerifiedPose right =
      verifyPose(*s.ctx, Optimum{0.0, 0, at}, s.params.verification.guided_rounds);
  INFO("right: " << right.found << " of " << right.in_view << ", score " << right.score);
  REQUIRE(right.in_view > 10);
  CHECK(right.found >= 0.8 * right.in_view);
  CHECK(right.score > s.params.acceptance.min_log_likelihood_ratio);
  CHECK(right.sightings.size() == static_cast<size_t>(right.in_view));
  checkNear(right.x, truth);
  // From 30 cm sideways, one round: fewer landmarks found and a lower score.
  const Eigen::Vector3d off(truth.x + 0.3, truth.y, truth.theta);
  const VerifiedPose wrong = verifyPose(*s.ctx, Optimum{0.0, 0, off}, 1);
  INFO("off: " << wrong.found << " of " << wrong.in_view << ", score " << wrong.score);
  CHECK(wrong.score < right.score);
}

TEST_CASE("the refiners run in order and the start refiner finds the pose", "[localizer][stages]") {
  const auto refiners = defaultRefiners();
  REQUIRE(refiners.size() == 4);
  CHECK(std::string(refiners[0]->name()) == "start");
  CHECK(std::string(refiners[1]->name()) == "alias headings");
  CHECK(std::string(refiners[2]->name()) == "twins");
  CHECK(std::string(refiners[3]->name()) == "ridge");

  const common::Pose2 truth(2.0, 2.1, testing::labMap().theta);
  StageSetup s(truth);
  SearchState none;
  StartRefiner().refine(*s.ctx, &none);  // no start given: nothing verified
  CHECK(none.best.h < 0);
  CHECK(none.verified == 0);

  s.options.start = common::Pose2(truth.x + 0.1, truth.y - 0.05, truth.theta);
  s.ctx.emplace(s.f.map, s.params, s.groups, s.grid, s.offsets, s.hyps, s.matches, s.images,
                s.options, s.f.localizer->attitudePrior());
  REQUIRE(s.ctx->from_start);
  SearchState state;
  StartRefiner().refine(*s.ctx, &state);
  CHECK(state.verified == 1);
  REQUIRE(state.best.h == 0);
  checkNear(state.best.x, truth);
  CHECK(state.scored.size() == 1);
}

TEST_CASE("acceptance: every test on its own, the first failure is the reason",
          "[localizer][stages]") {
  const common::Pose2 truth(2.0, 2.1, testing::labMap().theta);
  {
    StageSetup s(truth);
    SearchState state;
    verifyOptima(*s.ctx, optimiseStarts(*s.ctx, gridStarts(*s.ctx)), &state);
    const LocalizationResult r = acceptBest(*s.ctx, state);
    INFO(r.reason);
    CHECK(r.accepted);
    CHECK(r.passes_except_ratio);
    checkNear(r.pose.vector(), truth);
    CHECK(r.hypotheses == state.verified);
  }
  {
    LocalizerParams strict;
    strict.acceptance.min_inliers = 10000;
    StageSetup s(truth, strict);
    SearchState state;
    verifyOptima(*s.ctx, optimiseStarts(*s.ctx, gridStarts(*s.ctx)), &state);
    const LocalizationResult r = acceptBest(*s.ctx, state);
    CHECK_FALSE(r.accepted);
    CHECK_FALSE(r.passes_except_ratio);
    CHECK(r.reason.find("too few inliers") == 0);
  }
  {
    // A rival within the margin far away makes the estimate ambiguous.
    StageSetup s(truth);
    SearchState state;
    verifyOptima(*s.ctx, optimiseStarts(*s.ctx, gridStarts(*s.ctx)), &state);
    Eigen::Vector3d far = state.best.x;
    far(0) += 1.0;
    state.scored.emplace_back(far, state.best.score - 0.5 * s.params.acceptance.ambiguity_margin);
    const LocalizationResult r = acceptBest(*s.ctx, state);
    CHECK_FALSE(r.accepted);
    CHECK(r.reason.find("ambiguous") == 0);
  }
}

TEST_CASE("a search with nothing to verify is the prior's mean, rejected", "[localizer][stages]") {
  const auto& f = testing::labMap();
  const LocalizerParams params;
  const SearchGrid grid = SearchGrid::over(f.map, params);
  LocalizeOptions o;
  o.prior.emplace();
  o.prior->mean = Eigen::Vector3d(1.8, 2.2, f.theta);
  o.prior->information = Eigen::Vector3d(100.0, 25.0, 400.0).asDiagonal();
  const LocalizationResult r = rejectedResult(f.map, params, grid, {}, o, "no landmark matched");
  CHECK_FALSE(r.accepted);
  CHECK(r.reason == "no landmark matched");
  CHECK(r.pose.x == Approx(1.8));
  CHECK(r.pose.y == Approx(2.2));
  CHECK(r.covariance(0, 0) == Approx(0.01));
  CHECK(r.covariance(1, 1) == Approx(0.04));
  // Without a prior: the centre of the grid, as wide as it.
  const LocalizationResult c = rejectedResult(f.map, params, grid, {}, {}, "none");
  const double width = grid.step * (grid.nx - 1);
  CHECK(c.pose.x == Approx(grid.x0 + 0.5 * width));
  CHECK(c.covariance(0, 0) == Approx(width * width / 12.0));
}
