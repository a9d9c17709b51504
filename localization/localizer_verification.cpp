#include "localization/localizer_verification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "common/angle.h"
#include "localization/localizer_optimiser.h"

namespace tether::localization {
namespace {

int nearestTemplateIndex(const landmarks::LandmarkModel& lm, double x, double y) {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < lm.templates.size(); ++i) {
    const double d = std::hypot(lm.templates[i].x - x, lm.templates[i].y - y);
    if (d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// What one round of guided search found, over all views.
struct GuidedRound {
  std::vector<PoseObservation> obs;  // the guided matches, each with its search window
  std::vector<int> counts;           // per view
  double detection = 0.0;            // the detection evidence
};

// View k's landmarks searched for around their predictions at v->x; what is expected in view
// goes to v's sightings (and found_landmarks when found), every match to `round`.
void searchView(const SearchContext& ctx, size_t k, const std::vector<ViewAttitude>& atts,
                VerifiedPose* v, GuidedRound* round) {
  const LocalizerParams& p = ctx.params;
  const double pf = p.verification.guided_false_detection;
  const double offset = ctx.offsets[k];
  const int g = ctx.hyps[v->h].view_group[k];
  const LocalizerGroup& grp = ctx.groups[g];
  const landmarks::HeadingMap& hm = ctx.map.headings[g];
  std::vector<double> seen;
  grp.seenFractions(v->x(0), v->x(1), &seen);
  ViewAttitude att;
  for (const ViewAttitude& a : atts)
    if (a.heading_offset == offset) att = a;
  for (size_t l = 0; l < hm.landmarks.size(); ++l) {
    const auto at = grp.predictInImage(l, v->x(0), v->x(1), v->x(2) + offset, ctx.map.camera,
                                       ctx.map.tracking.patch_half);
    if (!at) continue;
    const Eigen::Vector2d uv = *at + att.shiftAt(*at, ctx.attitude);
    const int ti = nearestTemplateIndex(hm.landmarks[l], v->x(0), v->x(1));
    const int radius = grp.radius[l];
    const auto m = grp.matcher.matchNear(*ctx.images[k], static_cast<int>(l), ti, uv, radius);
    // Expected to be found: seen from most training poses near here (not hidden, e.g. by an
    // obstacle, from part of them).
    const double pd = p.verification.guided_detection * seen[l];
    if (pd > pf) {
      ++v->in_view;
      round->detection += m ? std::log(pd / pf) : std::log((1.0 - pd) / (1.0 - pf));
      LandmarkSighting sg;
      sg.view = static_cast<int>(k);
      sg.heading_id = hm.heading_id;
      sg.landmark_id = hm.landmarks[l].id;
      sg.predicted = uv;
      sg.radius_px = radius;
      sg.detection_probability = pd;
      v->sightings.push_back(sg);
    }
    if (!m) continue;
    if (pd > pf) {
      ++v->found;
      v->found_landmarks.push_back({g, static_cast<int>(l), m->uv, offset});
      v->sightings.back().found = true;
      v->sightings.back().at = m->uv;
      v->sightings.back().correlation = m->correlation;
    }
    round->obs.push_back(
        {&grp.predictors[l], m->uv, offset, (2.0 * radius + 1.0) * (2.0 * radius + 1.0)});
    ++round->counts[k];
  }
}

// One round of guided search at v->x in every view, with the attitudes `atts`; resets and
// fills v's sightings, counts and best_view_fit.
GuidedRound searchAllViews(const SearchContext& ctx, const std::vector<ViewAttitude>& atts,
                           VerifiedPose* v) {
  GuidedRound round;
  round.counts.assign(ctx.offsets.size(), 0);
  v->in_view = v->found = 0;
  v->found_landmarks.clear();
  v->sightings.clear();
  v->best_view_fit = -1.0;
  for (size_t k = 0; k < ctx.offsets.size(); ++k) {
    const int in_view0 = v->in_view, found0 = v->found;
    searchView(ctx, k, atts, v, &round);
    // The bottom-up matches are left out: a landmark matched bottom-up but not found near its
    // prediction is a mismatch under this pose (or out of view), already counted as a miss if
    // it was expected; as an outlier it would be counted twice.
    if (v->in_view > in_view0) {
      v->best_view_fit = std::max(v->best_view_fit,
                                  static_cast<double>(v->found - found0) / (v->in_view - in_view0));
    }
  }
  if (v->best_view_fit < 0.0) v->best_view_fit = 1.0;  // nothing expected: no test
  return round;
}

}  // namespace

VerifiedPose verifyPose(const SearchContext& ctx, const Optimum& opt, int rounds) {
  const LocalizerParams& p = ctx.params;
  const BottomUpPosterior& bottom_up = ctx.bottom_up[opt.h];
  VerifiedPose v;
  v.h = opt.h;
  v.x = opt.x;
  v.per_view = bottom_up.per_view;
  if (!ctx.guided) {
    v.sum = bottom_up.post->summarize(v.x);
    v.score = v.sum.log_likelihood_ratio;
    return v;
  }
  const int max_rounds = rounds < p.verification.guided_rounds
                             ? rounds
                             : std::max(rounds, p.verification.guided_max_rounds);
  double detection = 0.0;  // the detection evidence of the last round
  for (int r = 0; r < max_rounds; ++r) {
    // Where the camera's tilt and roll put the landmarks: the attitudes most probable under
    // the last posterior (the bottom-up one at first).
    const PosePosterior& last = r == 0 ? *bottom_up.post : *v.post;
    const std::vector<ViewAttitude> atts = last.attitudes(v.x);
    GuidedRound round = searchAllViews(ctx, atts, &v);
    detection = round.detection;
    v.post.emplace(std::move(round.obs), ctx.eps, ctx.area, p.likelihood.min_sigma_px,
                   ctx.groups[ctx.hyps[v.h].g0].support, ctx.prior, ctx.attitude);
    Eigen::Vector3d lo, hi;
    ctx.boundsOf(v.h, &lo, &hi);
    const Eigen::Vector3d searched_at = v.x;
    v.x = optimisePose(*v.post, v.x, lo, hi, 0.0, p.optimiser.max_evaluations);
    v.per_view = round.counts;
    const Eigen::Vector3d moved = v.x - searched_at;
    if (r + 1 >= rounds && moved.head<2>().norm() < p.verification.guided_converged_m &&
        std::abs(moved(2)) < common::deg2rad(p.verification.guided_converged_deg))
      break;
  }
  v.sum = v.post->summarize(v.x);
  // Detection evidence: a landmark predicted in view is found near its prediction with
  // probability guided_detection if the pose is right, guided_false_detection if not; so many
  // misses speak against a pose that a few chance matches would support.
  v.score = v.sum.log_likelihood_ratio + detection;
  return v;
}

void verifyOptima(const SearchContext& ctx, const std::vector<Optimum>& optima,
                  SearchState* state) {
  const LocalizerParams& p = ctx.params;
  const int most = std::max(1, ctx.guided ? p.verification.verify_hypotheses : 1);
  for (size_t i = 0; i < optima.size() && state->verified < most; ++i) {
    bool repeated = false;
    for (size_t j = 0; j < i; ++j) {
      const Eigen::Vector3d d = optima[i].x - optima[j].x;
      repeated =
          repeated || (optima[i].h == optima[j].h && d.head<2>().norm() < 2.0 * ctx.grid.step &&
                       std::abs(d(2)) < 2.0 * ctx.step_t);
    }
    if (repeated) continue;
    ++state->verified;
    state->offer(verifyPose(ctx, optima[i], p.verification.guided_rounds));
  }
}

}  // namespace tether::localization
