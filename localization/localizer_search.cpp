#include "localization/localizer_search.h"

#include <cmath>
#include <utility>

#include "common/angle.h"

namespace tether::localization {
namespace {

// A heading hint without a prior is a soft prior on the heading (see heading_hint_sigma_deg):
// it settles where along the sideways-and-turn ridge of a single view the estimate lies.
std::optional<PosePrior> searchPrior(const LocalizeOptions& o, const LocalizerParams& p) {
  std::optional<PosePrior> prior = o.prior;
  if (!prior && o.heading_hint && p.likelihood.heading_hint_sigma_deg > 0.0) {
    prior.emplace();
    prior->mean(2) = common::wrapAngle(*o.heading_hint);
    prior->information(2, 2) =
        1.0 / std::pow(common::deg2rad(p.likelihood.heading_hint_sigma_deg), 2);
  }
  return prior;
}

}  // namespace

SearchContext::SearchContext(const landmarks::LandmarkMap& map_in, const LocalizerParams& params_in,
                             const std::vector<LocalizerGroup>& groups_in,
                             const SearchGrid& grid_in, const std::vector<double>& offsets_in,
                             const std::vector<HeadingHypothesis>& hyps_in,
                             const std::vector<std::vector<std::vector<LandmarkMatch>>>& matches,
                             const std::vector<const PreparedImage*>& images_in,
                             const LocalizeOptions& options_in,
                             const ViewAttitudePrior& attitude_in)
    : map(map_in),
      params(params_in),
      groups(groups_in),
      grid(grid_in),
      offsets(offsets_in),
      hyps(hyps_in),
      images(images_in),
      options(options_in),
      attitude(attitude_in),
      prior(searchPrior(options_in, params_in)),
      area(static_cast<double>(map_in.camera.width) * map_in.camera.height),
      eps(params_in.likelihood.outlier_fraction),
      step_t(common::deg2rad(params_in.candidates.heading_step_deg)),
      guided(params_in.verification.guided_matching && !images_in.empty()),
      from_start(options_in.start && params_in.verification.verify_start && guided) {
  bottom_up.resize(hyps.size());
  for (size_t h = 0; h < hyps.size(); ++h) {
    BottomUpPosterior& b = bottom_up[h];
    b.per_view.assign(offsets.size(), 0);
    for (size_t k = 0; k < offsets.size(); ++k) {
      const int g = hyps[h].view_group[k];
      for (const auto& m : matches[k][g]) {
        b.obs.push_back({&groups[g].predictors[m.landmark], m.uv, offsets[k]});
        b.sources.push_back({g, m.landmark, map.headings[g].reference_theta});
        ++b.per_view[k];
      }
    }
    // The support radius is the group's of view 0 (groups are learned with one spacing).
    b.post.emplace(b.obs, eps, area, params.likelihood.min_sigma_px, groups[hyps[h].g0].support,
                   prior, attitude);
  }
}

bool SearchContext::anyMatch() const {
  for (const BottomUpPosterior& b : bottom_up)
    if (!b.obs.empty()) return true;
  return false;
}

void SearchContext::boundsOf(int h, Eigen::Vector3d* lo, Eigen::Vector3d* hi) const {
  const landmarks::PoseBounds& b = map.headings[hyps[h].g0].bounds;
  const double m = params.candidates.bounds_margin_m;
  const double w = common::deg2rad(params.candidates.heading_search_deg) + 2.0 * step_t;
  *lo = {b.x_min - m, b.y_min - m, hyps[h].theta_center - w};
  *hi = {b.x_max + m, b.y_max + m, hyps[h].theta_center + w};
}

void SearchState::offer(VerifiedPose v) {
  scored.emplace_back(v.x, v.score);
  keepIfBetter(std::move(v));
}

void SearchState::keepIfBetter(VerifiedPose v) {
  if (v.score > best.score) best = std::move(v);
}

}  // namespace tether::localization
