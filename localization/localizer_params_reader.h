#pragma once
// LocalizerParams from YAML (common/param_reader.h: unknown keys and wrong types are errors
// naming the file and key; a value LocalizerParams::validate refuses is one naming the file,
// the field and the value). Keys mirror the struct fields (localizer_params.h):
//   matcher: {candidate_density_radius_px, candidate_min_separation_px,
//             candidate_threshold_sigmas, descriptor_blur_px, descriptor_stride, shortlist,
//             min_prescore, refine_radius_px, min_correlation, min_margin}
//   outlier_fraction, min_sigma_px, support_radius_m, grid_spacing_m, grid_cells,
//   grid_min_spacing_m, bounds_margin_m, heading_search_deg, heading_step_deg,
//   heading_hint_sigma_deg, grid_sigma_px, anneal_sigma_px, starts, start_gap,
//   max_evaluations, guided_matching, guided_radius_px, guided_max_radius_px, guided_rounds,
//   guided_max_rounds, guided_converged_m, guided_converged_deg, retry_ambiguous,
//   verify_start, verify_hypotheses,
//   guided_detection, guided_false_detection, alias_found_fraction, alias_steps,
//   twin_min_correlation, twin_min_votes, twin_shifts, min_inliers,
//   min_log_likelihood_ratio, min_found_fraction, ambiguity_margin, ambiguity_distance_m,
//   texture_min_gradient, featureless_fraction
// e.g. a file holding only `min_log_likelihood_ratio: 15` keeps every other default.

#include <string>

#include "localization/localizer_params.h"

namespace tether::landmarks {

// Starts from `defaults` and overrides what the file sets.
LocalizerParams readLocalizerParams(const std::string& file, const LocalizerParams& defaults = {});

}  // namespace tether::landmarks
