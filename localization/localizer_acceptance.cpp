#include "localization/localizer_acceptance.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "common/angle.h"

namespace tether::localization {
namespace {

// Each acceptance test's failure ("" when it passes), in the order the reason reports them.
struct AcceptanceTests {
  std::string inliers, ratio, fit, rank, ambiguity, edge;
};

// An optimum on the edge of the searched poses is not a maximum of the posterior: the image is
// explained better by a pose outside them (e.g. a heading beyond the hint's range traded for a
// sideways shift, which a wall seen in one image cannot tell apart).
std::string edgeTest(const SearchContext& ctx, const VerifiedPose& best) {
  Eigen::Vector3d lo, hi;
  ctx.boundsOf(best.h, &lo, &hi);
  const Eigen::Vector3d tol(1e-3, 1e-3, 1e-3);
  const char* names[3] = {"x", "y", "heading"};
  for (int i = 0; i < 3; ++i) {
    if (best.x(i) - lo(i) < tol(i) || hi(i) - best.x(i) < tol(i)) {
      return std::string("estimate on the edge of the searched ") + names[i] +
             " range (the best pose lies outside it)";
    }
  }
  return "";
}

AcceptanceTests runTests(const SearchContext& ctx, const VerifiedPose& best, int rank,
                         double rival) {
  const LocalizerParams& p = ctx.params;
  const PosteriorSummary& sum = best.sum;
  AcceptanceTests t;
  if (sum.inliers < p.acceptance.min_inliers) {
    t.inliers = "too few inliers (" + std::to_string(sum.inliers) + " < " +
                std::to_string(p.acceptance.min_inliers) + ")";
  }
  if (best.score < p.acceptance.min_log_likelihood_ratio) {
    t.ratio = "log-likelihood ratio " + std::to_string(best.score) + " < " +
              std::to_string(p.acceptance.min_log_likelihood_ratio) + " (" +
              std::to_string(best.found) + " of " + std::to_string(best.in_view) +
              " landmarks in view found)";
  }
  if (best.best_view_fit < p.acceptance.min_found_fraction - 1e-9) {
    t.fit = "only " + std::to_string(best.found) + " of " + std::to_string(best.in_view) +
            " landmarks expected in view found (best view: " +
            std::to_string(static_cast<int>(std::lround(100 * best.best_view_fit))) + " %)";
  }
  if (rank < 3) t.rank = "pose not constrained (singular information)";
  if (ctx.guided && best.score - rival < p.acceptance.ambiguity_margin) {
    t.ambiguity =
        "ambiguous: a pose " +
        std::to_string(static_cast<int>(std::lround(100 * p.acceptance.ambiguity_distance_m))) +
        "+ cm away scores within " + std::to_string(p.acceptance.ambiguity_margin) + " (ratio " +
        std::to_string(rival) + ")";
  }
  t.edge = edgeTest(ctx, best);
  return t;
}

// The best score among the verified poses more than ambiguity_distance_m from the best (a
// periodic texture explains a pose shifted by its period about as well as the right one).
double bestRival(const SearchContext& ctx, const SearchState& state) {
  double rival = -std::numeric_limits<double>::infinity();
  for (const auto& [x, score] : state.scored) {
    if ((x.head<2>() - state.best.x.head<2>()).norm() > ctx.params.acceptance.ambiguity_distance_m)
      rival = std::max(rival, score);
  }
  return rival;
}

}  // namespace

LocalizationResult rejectedResult(const landmarks::LandmarkMap& map, const LocalizerParams& params,
                                  const SearchGrid& grid,
                                  const std::vector<HeadingHypothesis>& hyps,
                                  const LocalizeOptions& options, const std::string& reason) {
  LocalizationResult r;
  r.accepted = false;
  r.reason = reason;
  const landmarks::HeadingMap* h = hyps.empty() ? nullptr : &map.headings[hyps[0].g0];
  const double xa = grid.x0, xb = grid.x0 + grid.step * (grid.nx - 1), ya = grid.y0,
               yb = grid.y0 + grid.step * (grid.ny - 1);
  if (options.prior) {
    r.pose = common::Pose2::fromVector(options.prior->mean);
    Eigen::FullPivLU<Eigen::Matrix3d> lu(options.prior->information);
    if (lu.isInvertible()) {
      r.covariance = lu.inverse();
      return r;
    }
  } else {
    r.pose = common::Pose2(
        0.5 * (xa + xb), 0.5 * (ya + yb),
        options.heading_hint ? *options.heading_hint : (h ? h->reference_theta : 0.0));
  }
  // Uniform over the bounds and the heading search (variance of a uniform: width^2 / 12).
  r.covariance.setZero();
  r.covariance(0, 0) = (xb - xa) * (xb - xa) / 12.0;
  r.covariance(1, 1) = (yb - ya) * (yb - ya) / 12.0;
  const double w = 2.0 * common::deg2rad(params.candidates.heading_search_deg);
  r.covariance(2, 2) = hyps.size() > 1 ? common::kPi * common::kPi / 3.0 : w * w / 12.0;
  r.heading_id = h ? h->heading_id : -1;
  return r;
}

LocalizationResult acceptBest(const SearchContext& ctx, SearchState state) {
  VerifiedPose& best = state.best;
  const PosePosterior* final_post = best.post ? &*best.post : &*ctx.bottom_up[best.h].post;
  const PosteriorSummary& sum = best.sum;
  LocalizationResult res;
  res.pose = common::Pose2(best.x(0), best.x(1), best.x(2));
  res.log_likelihood = sum.log_likelihood;
  res.log_likelihood_ratio = best.score;
  res.landmarks_matched = static_cast<int>(final_post->observations().size());
  res.landmarks_in_view = best.in_view;
  res.landmarks_found = best.found;
  res.inliers = sum.inliers;
  res.heading_id = ctx.map.headings[ctx.hyps[best.h].g0].heading_id;
  res.matched_per_view = best.per_view;
  res.starts = state.starts;
  res.rival_log_likelihood_ratio = bestRival(ctx, state);
  res.hypotheses = state.verified;
  Eigen::FullPivLU<Eigen::Matrix3d> lu(sum.information);
  if (lu.rank() == 3) {
    res.covariance = lu.inverse();
  } else {
    res.covariance =
        rejectedResult(ctx.map, ctx.params, ctx.grid, ctx.hyps, ctx.options, "").covariance;
  }
  const AcceptanceTests t =
      runTests(ctx, best, static_cast<int>(lu.rank()), res.rival_log_likelihood_ratio);
  res.sightings = std::move(best.sightings);
  for (const std::string* test : {&t.inliers, &t.ratio, &t.fit, &t.rank, &t.ambiguity, &t.edge})
    if (res.reason.empty()) res.reason = *test;
  res.passes_except_ratio =
      t.inliers.empty() && t.fit.empty() && t.rank.empty() && t.ambiguity.empty() && t.edge.empty();
  res.accepted = res.reason.empty();
  return res;
}

}  // namespace tether::localization
