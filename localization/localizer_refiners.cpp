#include "localization/localizer_refiners.h"

#include <Eigen/LU>
#include <cmath>
#include <optional>
#include <utility>

#include "common/angle.h"
#include "localization/landmark_twins.h"
#include "localization/localizer_optimiser.h"
#include "localization/localizer_verification.h"

namespace tether::localization {
namespace {

// The hypothesis whose heading is nearest `theta`.
size_t nearestHypothesis(const SearchContext& ctx, double theta) {
  size_t h = 0;
  for (size_t k = 1; k < ctx.hyps.size(); ++k) {
    if (std::abs(common::angleDiff(theta, ctx.hyps[k].theta_center)) <
        std::abs(common::angleDiff(theta, ctx.hyps[h].theta_center)))
      h = k;
  }
  return h;
}

// The pose the twins of the found landmarks place at shift d from (h0, x0): the twins' models
// fitted to the image points of the landmarks they stand for.
Optimum twinPose(const SearchContext& ctx, const std::vector<VerifiedPose::Found>& found,
                 const Eigen::Vector2d& d, double radius, int h0, const Eigen::Vector3d& x0) {
  const LocalizerParams& p = ctx.params;
  std::vector<PoseObservation> obs;
  for (const auto& f : found) {
    for (const TwinShift& t : ctx.groups[f.group].twins[f.landmark]) {
      if ((t.shift - d).norm() <= radius)
        obs.push_back({&ctx.groups[f.group].predictors[t.twin], f.uv, f.offset, 0.0});
    }
  }
  Optimum shifted{0.0, h0, x0};
  shifted.x.head<2>() += d;
  Eigen::Vector3d lo, hi;
  ctx.boundsOf(h0, &lo, &hi);
  const PosePosterior twins(std::move(obs), ctx.eps, ctx.area, p.likelihood.min_sigma_px,
                            ctx.groups[ctx.hyps[h0].g0].support, ctx.prior, ctx.attitude);
  shifted.x = optimisePose(twins, shifted.x, lo, hi, 0.0, p.optimiser.max_evaluations);
  return shifted;
}

// Unit step along the ridge of `best` (position traded for heading), turning back by `turned`'s
// opposite sign; nothing when the information is singular or the ridge is flat.
std::optional<Eigen::Vector3d> ridgeDirection(const VerifiedPose& best, double turned) {
  Eigen::FullPivLU<Eigen::Matrix3d> inv(best.sum.information);
  if (inv.rank() != 3) return std::nullopt;
  // The heading's regression on the position: b = C_theta,xy C_xy^-1 (rad per m). Along b the
  // position is traded for heading most; a step there turns by |b| per metre (1/|b|: the depth
  // of what the view shows).
  const Eigen::Matrix3d c = inv.inverse();
  const Eigen::RowVector2d b = c.block<1, 2>(2, 0) * c.topLeftCorner<2, 2>().inverse();
  if (!(b.norm() > 1e-3)) return std::nullopt;
  const Eigen::Vector2d u = b.transpose() / b.norm();
  const double back = turned > 0 ? -1.0 : 1.0;
  return Eigen::Vector3d(back * Eigen::Vector3d(u.x(), u.y(), b.norm()));
}

}  // namespace

void StartRefiner::refine(const SearchContext& ctx, SearchState* state) const {
  if (!ctx.from_start) return;
  const common::Pose2& start = *ctx.options.start;
  const size_t h = nearestHypothesis(ctx, start.theta);
  Eigen::Vector3d lo, hi;
  ctx.boundsOf(static_cast<int>(h), &lo, &hi);
  Eigen::Vector3d x(
      start.x, start.y,
      ctx.hyps[h].theta_center + common::angleDiff(start.theta, ctx.hyps[h].theta_center));
  x = x.cwiseMax(lo).cwiseMin(hi);
  ++state->verified;
  state->offer(
      verifyPose(ctx, Optimum{0.0, static_cast<int>(h), x}, ctx.params.verification.guided_rounds));
}

void AliasHeadingRefiner::refine(const SearchContext& ctx, SearchState* state) const {
  const LocalizerParams& p = ctx.params;
  const VerifiedPose& best = state->best;
  if (!(ctx.guided && best.h >= 0 && best.in_view > 0 &&
        best.found < p.refiners.alias_found_fraction * best.in_view))
    return;
  // One round each (search and refine); the best of them gets the full verification.
  std::optional<Optimum> better;
  double better_score = best.score;
  for (int k = -p.refiners.alias_steps; k <= p.refiners.alias_steps; ++k) {
    if (k == 0) continue;
    Optimum shifted{0.0, best.h, best.x};
    shifted.x(2) += k * ctx.step_t;
    ++state->verified;
    const VerifiedPose v = verifyPose(ctx, shifted, 1);
    if (v.score > better_score) {
      better_score = v.score;
      better = Optimum{0.0, v.h, v.x};
    }
  }
  if (better) state->offer(verifyPose(ctx, *better, p.verification.guided_rounds));
}

void TwinRefiner::refine(const SearchContext& ctx, SearchState* state) const {
  const LocalizerParams& p = ctx.params;
  if (!(ctx.guided && p.refiners.twin_min_votes > 0 && state->best.h >= 0)) return;
  std::vector<Eigen::Vector2d> shifts;
  for (const auto& f : state->best.found_landmarks)
    for (const TwinShift& t : ctx.groups[f.group].twins[f.landmark]) shifts.push_back(t.shift);
  const double radius = 0.5 * p.acceptance.ambiguity_distance_m;
  const auto places =
      consensusShifts(shifts, radius, p.refiners.twin_min_votes, p.refiners.twin_shifts);
  // What the shifted poses start from (the best may be replaced by one of them).
  const int h0 = state->best.h;
  const Eigen::Vector3d x0 = state->best.x;
  const auto found = state->best.found_landmarks;
  for (const Eigen::Vector2d& d : places) {
    const Optimum shifted = twinPose(ctx, found, d, radius, h0, x0);
    // One round first (most twin places are far worse): only a contender gets the full
    // verification.
    ++state->verified;
    VerifiedPose v = verifyPose(ctx, shifted, 1);
    if (v.score > state->best.score - 2.0 * p.acceptance.ambiguity_margin &&
        p.verification.guided_rounds > 1)
      v = verifyPose(ctx, Optimum{0.0, v.h, v.x}, p.verification.guided_rounds);
    state->offer(std::move(v));
  }
}

void RidgeRefiner::refine(const SearchContext& ctx, SearchState* state) const {
  const LocalizerParams& p = ctx.params;
  const VerifiedPose& best = state->best;
  if (!(ctx.guided && p.refiners.ridge_steps > 0 && best.post)) return;
  const double turned = common::angleDiff(best.x(2), ctx.hyps[best.h].theta_center);
  if (!(std::abs(turned) > common::deg2rad(p.refiners.ridge_min_turn_deg))) return;
  const std::optional<Eigen::Vector3d> dir = ridgeDirection(best, turned);
  if (!dir) return;
  const int h0 = best.h;
  const Eigen::Vector3d x0 = best.x;
  Eigen::Vector3d lo, hi;
  ctx.boundsOf(h0, &lo, &hi);
  for (int k = 1; k <= p.refiners.ridge_steps; ++k) {
    const Eigen::Vector3d x = x0 + k * p.refiners.ridge_step_m * *dir;
    if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) break;
    ++state->verified;
    VerifiedPose v = verifyPose(ctx, Optimum{0.0, h0, x}, 1);
    if (v.score <= state->best.score - 2.0 * p.acceptance.ambiguity_margin) continue;
    v = verifyPose(ctx, Optimum{0.0, v.h, v.x}, p.verification.guided_rounds);
    state->keepIfBetter(std::move(v));
  }
}

std::vector<std::unique_ptr<Refiner>> defaultRefiners() {
  std::vector<std::unique_ptr<Refiner>> refiners;
  refiners.push_back(std::make_unique<StartRefiner>());
  refiners.push_back(std::make_unique<AliasHeadingRefiner>());
  refiners.push_back(std::make_unique<TwinRefiner>());
  refiners.push_back(std::make_unique<RidgeRefiner>());
  return refiners;
}

}  // namespace tether::localization
