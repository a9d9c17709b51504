#pragma once
// Parameters of the single-image localizer (map_localizer.h), with documented defaults. Pixel
// quantities refer to the map's camera (320 x 240 in the simulator).

namespace tether::landmarks {

// Matching attention candidates to the learned landmarks (landmark_matcher.h).
struct MatcherParams {
  // Stage 1, a shortlist by whole-bank correlation of coarse descriptors: the patch blurred by
  // this sigma and sampled every `descriptor_stride` px (blurring makes the descriptor tolerant
  // of the few pixels between an attention maximum and where the landmark was tracked).
  double descriptor_blur_px = 1.5;
  int descriptor_stride = 2;
  int shortlist = 3;            // landmarks per candidate refined in stage 2
  double min_prescore = 0.3;    // stage-1 correlation needed to be shortlisted
  // Stage 2: normalized correlation of the full template, maximized within this radius of the
  // candidate (sub-pixel), as the tracker does during learning.
  int refine_radius_px = 5;
  double min_correlation = 0.75;  // a match needs this correlation ...
  double min_margin = 0.05;       // ... and must beat every other landmark by this much

  void validate() const;  // throws std::invalid_argument naming the field and value
};

struct LocalizerParams {
  MatcherParams matcher;
  // Likelihood of one matched landmark: (1 - eps) v(x) N(z; f(x), C + s^2 I) + eps / area, with
  // area the image's and v the landmark's visibility (1 within support_radius_m of a training
  // pose that saw it, falling off as a Gaussian of that width beyond).
  double outlier_fraction = 0.3;   // eps
  double min_sigma_px = 1.5;       // s: matching noise added to the LOO covariance C
  double support_radius_m = 0.0;   // 0: 1.5 median training spacings of the heading group
  // Coarse grid over the map's pose bounds (+ margin), the starting points of the optimiser.
  double grid_spacing_m = 0.0;     // 0: chosen so the grid has about grid_cells cells
  int grid_cells = 1600;
  double grid_min_spacing_m = 0.04;
  double bounds_margin_m = 0.15;   // the search extends this far beyond the training poses
  double heading_search_deg = 12.0;  // theta within this of the hint / group heading ...
  double heading_step_deg = 3.0;     // ... sampled this finely on the grid
  double grid_sigma_px = 8.0;      // added to every landmark's sigma on the grid (cell size)
  double anneal_sigma_px = 2.5;    // first optimisation stage's added sigma, then none
  int starts = 8;                  // best separated grid cells the optimiser starts from ...
  double start_gap = 60.0;         // ... that score within this (log units) of the best cell
  int max_evaluations = 100;       // per optimisation stage (NLopt LBFGS)
  // After the first estimate, every landmark predicted in view is searched for around its
  // prediction with its nearest template (the paper's "predictive model and tracking"), and
  // the estimate is refined with the larger set.
  bool guided_matching = true;
  int guided_radius_px = 6;        // search radius around the prediction
  // Acceptance: at least this many inliers (responsibility > 0.5) and a log-likelihood ratio
  // against "every match is an outlier" at least this large.
  int min_inliers = 5;
  double min_log_likelihood_ratio = 25.0;

  void validate() const;
};

}  // namespace tether::landmarks
