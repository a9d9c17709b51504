#pragma once
// Parameters of the single-image localizer (map_localizer.h), with documented defaults. Pixel
// quantities refer to the map's camera (320 x 240 in the simulator).

namespace tether::landmarks {

// Matching attention candidates to the learned landmarks (landmark_matcher.h).
struct MatcherParams {
  // Candidates in the image to localize: the map's attention operator, made denser. Landmarks
  // sit where tracking by correlation put them, not at edge-density maxima of other images
  // (median distance to the nearest candidate of the learning operator: 12 px on lab views), so
  // matching needs candidates near every textured spot. Radius and separation 0: the map's.
  double candidate_density_radius_px = 8.0;
  double candidate_min_separation_px = 5.0;
  double candidate_threshold_sigmas = 0.0;  // replaces the map's threshold
  // Stage 1, a shortlist by whole-bank correlation of coarse descriptors: the patch blurred by
  // this sigma and sampled every `descriptor_stride` px (blurring makes the descriptor tolerant
  // of the few pixels between an attention maximum and where the landmark was tracked).
  double descriptor_blur_px = 1.5;
  int descriptor_stride = 2;
  int shortlist = 2;            // landmarks per candidate refined in stage 2
  double min_prescore = 0.6;    // stage-1 correlation needed to be shortlisted
  // Stage 2: normalized correlation of the full template, maximized within this radius of the
  // candidate (sub-pixel), as the tracker does during learning.
  int refine_radius_px = 4;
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
  // The camera's tilt and roll from image to image (a robot rocking on an uneven floor), sigma:
  // each image's common vertical feature shift and turn about the principal point are estimated
  // with these priors (pose_posterior.h), and the guided search looks where they put the
  // landmarks. 0: the camera is taken as level (no tilt) or upright (no roll).
  double tilt_sigma_deg = 1.0;
  double roll_sigma_deg = 1.0;
  double support_radius_m = 0.0;   // 0: 1.5 median training spacings of the heading group
  // Coarse grid over the map's pose bounds (+ margin), the starting points of the optimiser.
  double grid_spacing_m = 0.0;     // 0: chosen so the grid has about grid_cells cells
  int grid_cells = 1600;
  double grid_min_spacing_m = 0.04;
  double bounds_margin_m = 0.15;   // the search extends this far beyond the training poses
  double heading_search_deg = 12.0;  // theta within this of the hint / group heading ...
  double heading_step_deg = 3.0;     // ... sampled this finely on the grid
  // A heading hint (without a prior) is also a Gaussian prior on the heading of this sigma (0:
  // none). A robot that turned to a viewing direction knows it to a few degrees, and one image
  // of a wall hardly tells a sideways step from a turn: without it the estimate may slide along
  // that ridge (on lab views, 47 cm sideways for 16 degrees of turn).
  double heading_hint_sigma_deg = 5.0;
  double grid_sigma_px = 8.0;      // added to every landmark's sigma on the grid (cell size)
  double anneal_sigma_px = 2.5;    // first optimisation stage's added sigma, then none
  int starts = 8;                  // best separated grid cells the optimiser starts from ...
  double start_gap = 60.0;         // ... that score within this (log units) of the best cell
  int max_evaluations = 100;       // per optimisation stage (NLopt LBFGS)
  // After the first estimate, every landmark predicted in view is searched for around its
  // prediction with its nearest template (the paper's "predictive model and tracking"), and
  // the estimate is refined with the larger set.
  bool guided_matching = true;
  int guided_radius_px = 6;        // search radius around the prediction, at least ...
  int guided_max_radius_px = 16;   // ... 2.5 sigma of the landmark's C + s^2, at most this
  int guided_rounds = 2;           // search, refine; search again from the refined pose, refine
  // ... and again while a refinement moves the pose by guided_converged_m or
  // guided_converged_deg or more, up to guided_max_rounds: from a start 25 cm off, two rounds
  // can stop 6 cm short of the right pose with a tenth of its landmarks still unfound (a lab
  // view scored 199 there, under a wrong pose's 216; four rounds reach 249).
  int guided_max_rounds = 4;
  double guided_converged_m = 0.02;
  double guided_converged_deg = 0.5;
  // A rejected view is localized again from ambiguous bottom-up matches too (a tiled texture
  // leaves no unambiguous ones; map_localizer.cpp).
  bool retry_ambiguous = true;
  // LocalizeOptions::start, when given, is verified too (false: ignored, the image alone).
  bool verify_start = true;
  int verify_hypotheses = 4;       // distinct optima verified so (the best verified one wins)
  // The guided search's detection model, for the evidence of a pose: a landmark expected in
  // view (predicted in the image and seen from the training poses near the pose) is found
  // (correlation >= min_correlation in its window) with probability guided_detection at the
  // right pose, and with guided_false_detection at a wrong one (measured on rendered lab
  // views: 97 % median at right poses, 24 % 30 cm off).
  double guided_detection = 0.95;
  double guided_false_detection = 0.3;
  // When the best hypothesis finds fewer than this fraction of the landmarks expected in view,
  // the headings alias_steps * heading_step_deg around it are verified too (a periodic texture
  // explains a pose turned by its period almost as well as the right one).
  double alias_found_fraction = 0.9;
  int alias_steps = 4;
  // Twins (landmark_twins.h): landmarks whose templates correlate above twin_min_correlation
  // with another's seen from a pose at least ambiguity_distance_m away. When at least
  // twin_min_votes of the estimate's found landmarks agree on where their twins were seen, the
  // estimate shifted there is verified too (up to twin_shifts such places), as a rival for the
  // ambiguity test or a better estimate. twin_min_votes 0: off.
  double twin_min_correlation = 0.9;
  int twin_min_votes = 3;
  int twin_shifts = 2;
  // The ridge (map_localizer.cpp): an estimate turned more than ridge_min_turn_deg from the
  // heading searched around is also verified from ridge_step_m x 1..ridge_steps along the line
  // where it trades position for heading, turning back (ridge_steps 0: off).
  int ridge_steps = 2;
  double ridge_step_m = 0.3;
  double ridge_min_turn_deg = 3.0;
  // Acceptance: at least this many inliers (responsibility > 0.5) and a log-likelihood ratio
  // against "every match is an outlier" at least this large. With guided matching the ratio is
  // that of the guided matches, each against its search window (a match sought near a
  // prediction is no evidence for it by being near; the bottom-up matches the pose was fitted
  // to are left out, their agreement is partly by construction), plus the detection evidence:
  // + log(d' / f) per landmark expected in view and found, + log((1 - d') / (1 - f)) per one
  // missed (d' = d times the fraction of the nearby training poses that saw it; d, f:
  // guided_detection, guided_false_detection), so it scales with the landmarks in view. 20 is
  // about log(grid cells x headings searched) + log(10^4). Images of other worlds scored at
  // most 10 on lab and tiny maps, except a view of a poster that two worlds share (24.5; only
  // 70 % of the expected landmarks found, rejected by min_found_fraction).
  int min_inliers = 5;
  double min_log_likelihood_ratio = 20.0;
  // With guided matching, also at least this fraction of the landmarks expected in view must be
  // found (in the best-fitting view of a multi-view fix): a goodness-of-fit test of the
  // detection model, which the ratio alone (right pose vs chance) does not make. Right poses
  // find 97 % (median; 89 % at the 5th percentile) on lab views; aliased ones (a periodic
  // texture, a view along the line of sight from farther back when the heading hint is wrong)
  // 60 to 77 %.
  double min_found_fraction = 0.8;
  // With guided matching, the estimate must also beat every verified pose farther than
  // ambiguity_distance_m from it by this much (log units): a periodic texture (tiles, a picture
  // repeated on a box) explains a pose shifted by its period almost as well as the right one.
  double ambiguity_margin = 5.0;
  double ambiguity_distance_m = 0.15;
  // A view with under featureless_fraction of its pixels on an edge of texture_min_gradient or
  // more (image_texture.h; the edge map's units: Sobel of the image scaled to [0, 1], a step of
  // about 14 grey levels) is called featureless in the result and its reason. Only a label:
  // the estimate is judged as any other (a small poster on a white wall can still be enough).
  double texture_min_gradient = 0.15;
  double featureless_fraction = 0.02;

  void validate() const;
};

}  // namespace tether::landmarks
