#pragma once
// The acceptance decision, the pose search's last stage (localizer_search.h): the best verified
// pose as a LocalizationResult, judged by every test on its own (enough inliers, the likelihood
// ratio over its threshold, most expected landmarks found, the information full rank, no rival
// pose elsewhere nearly as good, the optimum inside the searched poses); the reason is the first
// that fails.

#include <string>
#include <vector>

#include "localization/localizer_search.h"

namespace tether::localization {

// The result of a search that found nothing to verify: the prior's mean (or the centre of the
// grid) with a covariance as wide as the prior or the searched poses, rejected for `reason`.
LocalizationResult rejectedResult(const landmarks::LandmarkMap& map, const LocalizerParams& params,
                                  const SearchGrid& grid,
                                  const std::vector<HeadingHypothesis>& hyps,
                                  const LocalizeOptions& options, const std::string& reason);

// state.best (which must be a verified pose, h >= 0) as the result, accepted or not.
LocalizationResult acceptBest(const SearchContext& ctx, SearchState state);

}  // namespace tether::localization
