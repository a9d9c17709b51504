#pragma once
// Optimisation, the pose search's second stage (localizer_search.h): NLopt LBFGS with the
// posterior's analytic gradient, from each grid start (first with every landmark's sigma
// widened by anneal_sigma_px, then with the true likelihood).

#include <Eigen/Core>
#include <vector>

#include "localization/localizer_candidates.h"
#include "localization/localizer_search.h"
#include "localization/pose_posterior.h"

namespace tether::localization {

// The maximum of `post` (every sigma widened by extra_sigma_px) from x within [lo, hi], in at
// most max_evaluations evaluations: the best point seen (NLopt may stop with a round-off error
// after progress has been made); x itself if nothing was evaluated.
Eigen::Vector3d optimisePose(const PosePosterior& post, const Eigen::Vector3d& x,
                             const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                             double extra_sigma_px, int max_evaluations);

// Each start optimised within its hypothesis' bounds; the optima best first.
std::vector<Optimum> optimiseStarts(const SearchContext& ctx, const std::vector<GridStart>& starts);

}  // namespace tether::localization
