#include "localization/localizer_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::landmarks {
namespace {

[[noreturn]] void bad(const char* group, const char* field, double v, const char* want) {
  throw std::invalid_argument(std::string(group) + " parameter " + field + " = " +
                              std::to_string(v) + ": expected " + want);
}

}  // namespace

void MatcherParams::validate() const {
  const char* g = "matcher";
  if (!(candidate_density_radius_px >= 0.0 && candidate_density_radius_px <= 200.0))
    bad(g, "candidate_density_radius_px", candidate_density_radius_px, "0..200 (0: the map's)");
  if (!(candidate_min_separation_px >= 0.0 && candidate_min_separation_px <= 1000.0))
    bad(g, "candidate_min_separation_px", candidate_min_separation_px, "0..1000 (0: the map's)");
  if (!(candidate_threshold_sigmas >= -10.0 && candidate_threshold_sigmas <= 10.0))
    bad(g, "candidate_threshold_sigmas", candidate_threshold_sigmas, "-10..10");
  if (!(descriptor_blur_px >= 0.0 && descriptor_blur_px <= 10.0))
    bad(g, "descriptor_blur_px", descriptor_blur_px, "0 <= value <= 10");
  if (descriptor_stride < 1 || descriptor_stride > 4)
    bad(g, "descriptor_stride", descriptor_stride, "1..4");
  if (shortlist < 1) bad(g, "shortlist", shortlist, ">= 1");
  if (!(min_prescore >= -1.0 && min_prescore <= 1.0))
    bad(g, "min_prescore", min_prescore, "-1..1");
  if (refine_radius_px < 0 || refine_radius_px > 50)
    bad(g, "refine_radius_px", refine_radius_px, "0..50");
  if (!(min_correlation > 0.0 && min_correlation <= 1.0))
    bad(g, "min_correlation", min_correlation, "0 < value <= 1");
  if (!(min_margin >= 0.0 && min_margin < 1.0)) bad(g, "min_margin", min_margin, "0..1");
}

void LocalizerParams::validate() const {
  matcher.validate();
  const char* g = "localizer";
  if (!(outlier_fraction > 0.0 && outlier_fraction < 1.0))
    bad(g, "outlier_fraction", outlier_fraction, "0 < value < 1");
  if (!(min_sigma_px >= 0.0 && min_sigma_px < 100.0))
    bad(g, "min_sigma_px", min_sigma_px, "0 <= value < 100");
  if (!(tilt_sigma_deg >= 0.0 && tilt_sigma_deg <= 10.0))
    bad(g, "tilt_sigma_deg", tilt_sigma_deg, "0 <= value <= 10");
  if (!(roll_sigma_deg >= 0.0 && roll_sigma_deg <= 10.0))
    bad(g, "roll_sigma_deg", roll_sigma_deg, "0 <= value <= 10");
  if (!(support_radius_m >= 0.0 && std::isfinite(support_radius_m)))
    bad(g, "support_radius_m", support_radius_m, ">= 0 (0: automatic)");
  if (!(grid_spacing_m >= 0.0 && std::isfinite(grid_spacing_m)))
    bad(g, "grid_spacing_m", grid_spacing_m, ">= 0 (0: automatic)");
  if (grid_cells < 4 || grid_cells > 1000000) bad(g, "grid_cells", grid_cells, "4..1e6");
  if (!(grid_min_spacing_m > 0.0)) bad(g, "grid_min_spacing_m", grid_min_spacing_m, "> 0");
  if (!(bounds_margin_m >= 0.0 && bounds_margin_m < 10.0))
    bad(g, "bounds_margin_m", bounds_margin_m, "0 <= value < 10");
  if (!(heading_search_deg >= 0.0 && heading_search_deg <= 45.0))
    bad(g, "heading_search_deg", heading_search_deg, "0..45");
  if (!(heading_step_deg > 0.0 && heading_step_deg <= 45.0))
    bad(g, "heading_step_deg", heading_step_deg, "0 < value <= 45");
  if (!(heading_hint_sigma_deg >= 0.0 && heading_hint_sigma_deg <= 90.0))
    bad(g, "heading_hint_sigma_deg", heading_hint_sigma_deg, "0..90 (0: no prior)");
  if (!(grid_sigma_px >= 0.0)) bad(g, "grid_sigma_px", grid_sigma_px, ">= 0");
  if (!(anneal_sigma_px >= 0.0)) bad(g, "anneal_sigma_px", anneal_sigma_px, ">= 0");
  if (starts < 1) bad(g, "starts", starts, ">= 1");
  if (!(start_gap > 0.0)) bad(g, "start_gap", start_gap, "> 0");
  if (max_evaluations < 5) bad(g, "max_evaluations", max_evaluations, ">= 5");
  if (guided_radius_px < 1 || guided_radius_px > 50)
    bad(g, "guided_radius_px", guided_radius_px, "1..50");
  if (guided_max_radius_px < guided_radius_px || guided_max_radius_px > 50)
    bad(g, "guided_max_radius_px", guided_max_radius_px, "guided_radius_px..50");
  if (guided_rounds < 1 || guided_rounds > 10) bad(g, "guided_rounds", guided_rounds, "1..10");
  if (guided_max_rounds < guided_rounds || guided_max_rounds > 20)
    bad(g, "guided_max_rounds", guided_max_rounds, "guided_rounds..20");
  if (!(guided_converged_m > 0.0 && guided_converged_m < 1.0))
    bad(g, "guided_converged_m", guided_converged_m, "0 < value < 1");
  if (!(guided_converged_deg > 0.0 && guided_converged_deg < 45.0))
    bad(g, "guided_converged_deg", guided_converged_deg, "0 < value < 45");
  if (verify_hypotheses < 1) bad(g, "verify_hypotheses", verify_hypotheses, ">= 1");
  if (!(guided_detection > 0.0 && guided_detection < 1.0))
    bad(g, "guided_detection", guided_detection, "0 < value < 1");
  if (!(guided_false_detection > 0.0 && guided_false_detection < guided_detection))
    bad(g, "guided_false_detection", guided_false_detection, "0 < value < guided_detection");
  if (!(alias_found_fraction >= 0.0 && alias_found_fraction <= 1.0))
    bad(g, "alias_found_fraction", alias_found_fraction, "0..1 (0: never)");
  if (alias_steps < 0 || alias_steps > 20) bad(g, "alias_steps", alias_steps, "0..20");
  if (!(twin_min_correlation > 0.0 && twin_min_correlation <= 1.0))
    bad(g, "twin_min_correlation", twin_min_correlation, "0 < value <= 1");
  if (twin_min_votes < 0) bad(g, "twin_min_votes", twin_min_votes, ">= 0 (0: off)");
  if (twin_shifts < 1 || twin_shifts > 10) bad(g, "twin_shifts", twin_shifts, "1..10");
  if (ridge_steps < 0 || ridge_steps > 10) bad(g, "ridge_steps", ridge_steps, "0..10");
  if (!(ridge_step_m > 0.0 && ridge_step_m <= 2.0))
    bad(g, "ridge_step_m", ridge_step_m, "(0, 2] m");
  if (!(ridge_min_turn_deg >= 0.0 && ridge_min_turn_deg <= 90.0))
    bad(g, "ridge_min_turn_deg", ridge_min_turn_deg, "0..90 degrees");
  if (min_inliers < 0) bad(g, "min_inliers", min_inliers, ">= 0");
  if (!(min_found_fraction >= 0.0 && min_found_fraction <= 1.0))
    bad(g, "min_found_fraction", min_found_fraction, "0..1");
  if (!(ambiguity_margin >= 0.0 && std::isfinite(ambiguity_margin)))
    bad(g, "ambiguity_margin", ambiguity_margin, ">= 0 (0: no test)");
  if (!(ambiguity_distance_m > 0.0 && std::isfinite(ambiguity_distance_m)))
    bad(g, "ambiguity_distance_m", ambiguity_distance_m, "> 0");
  if (!(texture_min_gradient > 0.0 && texture_min_gradient <= 8.0))
    bad(g, "texture_min_gradient", texture_min_gradient, "0 < value <= 8");
  if (!(featureless_fraction >= 0.0 && featureless_fraction <= 1.0))
    bad(g, "featureless_fraction", featureless_fraction, "0..1");
  if (!std::isfinite(min_log_likelihood_ratio))
    bad(g, "min_log_likelihood_ratio", min_log_likelihood_ratio, "finite");
}

}  // namespace tether::landmarks
