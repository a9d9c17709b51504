#pragma once
// LearnParams from YAML (common/param_reader.h: unknown keys and out-of-range values are errors
// naming the file and key). Keys mirror the struct fields:
//   attention: {presmooth_sigma_px, density_radius_px, threshold_sigmas, min_separation_px,
//               border_px, max_candidates}
//   tracking:  {patch_half, search_radius, wide_search_radius, min_correlation, neighbours,
//   neighbour_radius,
//               max_prototypes}
//   hyper:     {sigma_min_nn, sigma_max_extent, lambda_min, lambda_max, grid_sigma, grid_lambda,
//               max_evals, max_points}
//   min_observations, max_cv_rms_px, max_cv_pose_m, outlier_sigmas, outlier_min_px,
//   duplicate_px, duplicate_model_px, max_templates, template_spacing, max_bootstraps,
//   min_coverage, derotate, level_images, attitude_sigma_spacings, attitude_lambda,
//   attitude_min_support, attitude_min_median_px, epipolar_search, scale_templates, seed

#include <string>

#include "learning/map_learner.h"

namespace tether::learning {

// Starts from `defaults` and overrides what the file sets.
LearnParams readLearnParams(const std::string& file, const LearnParams& defaults = {});

}  // namespace tether::learning
