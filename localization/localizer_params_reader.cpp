#include "localization/localizer_params_reader.h"

#include <stdexcept>

#include "common/param_reader.h"

namespace tether::landmarks {

LocalizerParams readLocalizerParams(const std::string& file, const LocalizerParams& defaults) {
  LocalizerParams p = defaults;
  common::ParamReader r = common::ParamReader::fromFile(file);
  // Types and keys here; the ranges (some relate two fields) are validate()'s.
  common::ParamReader& m = r.child("matcher");
  m.read("candidate_density_radius_px", p.matcher.candidate_density_radius_px);
  m.read("candidate_min_separation_px", p.matcher.candidate_min_separation_px);
  m.read("candidate_threshold_sigmas", p.matcher.candidate_threshold_sigmas);
  m.read("descriptor_blur_px", p.matcher.descriptor_blur_px);
  m.read("descriptor_stride", p.matcher.descriptor_stride);
  m.read("shortlist", p.matcher.shortlist);
  m.read("min_prescore", p.matcher.min_prescore);
  m.read("refine_radius_px", p.matcher.refine_radius_px);
  m.read("min_correlation", p.matcher.min_correlation);
  m.read("min_margin", p.matcher.min_margin);
  r.read("outlier_fraction", p.outlier_fraction);
  r.read("min_sigma_px", p.min_sigma_px);
  r.read("tilt_sigma_deg", p.tilt_sigma_deg);
  r.read("roll_sigma_deg", p.roll_sigma_deg);
  r.read("support_radius_m", p.support_radius_m);
  r.read("grid_spacing_m", p.grid_spacing_m);
  r.read("grid_cells", p.grid_cells);
  r.read("grid_min_spacing_m", p.grid_min_spacing_m);
  r.read("bounds_margin_m", p.bounds_margin_m);
  r.read("heading_search_deg", p.heading_search_deg);
  r.read("heading_step_deg", p.heading_step_deg);
  r.read("heading_hint_sigma_deg", p.heading_hint_sigma_deg);
  r.read("grid_sigma_px", p.grid_sigma_px);
  r.read("anneal_sigma_px", p.anneal_sigma_px);
  r.read("starts", p.starts);
  r.read("start_gap", p.start_gap);
  r.read("max_evaluations", p.max_evaluations);
  r.read("guided_matching", p.guided_matching);
  r.read("guided_radius_px", p.guided_radius_px);
  r.read("guided_max_radius_px", p.guided_max_radius_px);
  r.read("guided_rounds", p.guided_rounds);
  r.read("guided_max_rounds", p.guided_max_rounds);
  r.read("guided_converged_m", p.guided_converged_m);
  r.read("guided_converged_deg", p.guided_converged_deg);
  r.read("retry_ambiguous", p.retry_ambiguous);
  r.read("verify_start", p.verify_start);
  r.read("verify_hypotheses", p.verify_hypotheses);
  r.read("guided_detection", p.guided_detection);
  r.read("guided_false_detection", p.guided_false_detection);
  r.read("alias_found_fraction", p.alias_found_fraction);
  r.read("alias_steps", p.alias_steps);
  r.read("twin_min_correlation", p.twin_min_correlation);
  r.read("twin_min_votes", p.twin_min_votes);
  r.read("twin_shifts", p.twin_shifts);
  r.read("ridge_steps", p.ridge_steps);
  r.read("ridge_step_m", p.ridge_step_m);
  r.read("ridge_min_turn_deg", p.ridge_min_turn_deg);
  r.read("min_inliers", p.min_inliers);
  r.read("min_log_likelihood_ratio", p.min_log_likelihood_ratio);
  r.read("min_found_fraction", p.min_found_fraction);
  r.read("ambiguity_margin", p.ambiguity_margin);
  r.read("ambiguity_distance_m", p.ambiguity_distance_m);
  r.read("texture_min_gradient", p.texture_min_gradient);
  r.read("featureless_fraction", p.featureless_fraction);
  r.finish();
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw common::ParamError(file + ": " + e.what());
  }
  return p;
}

}  // namespace tether::landmarks
