#pragma once
// Parameters of the single-image localizer (map_localizer.h), with documented defaults. Pixel
// quantities refer to the map's camera (320 x 240 in the simulator).
//
// One struct per stage of the localizer. Each lists every field once in fields(): its YAML key,
// its allowed range and a one-line doc. The YAML reader and writer (localizer_params_reader.h)
// and validate() all walk that list, so a field added there is read, written and checked alike.
// The comments at the fields say why a default is what it is.

#include <cmath>
#include <limits>
#include <string>

namespace tether::localization {

// The values a numeric parameter may take: lo and hi, each end open or closed (an infinite end
// is no bound); every value must also be finite. `lo_name` names another field that the lower
// bound is (for a message that says so).
struct ParamRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  const char* note = "";     // appended to the expectation, e.g. "0: off"
  const char* lo_name = "";  // the field whose value lo is, if any

  static ParamRange closed(double lo, double hi, const char* note = "") {
    return {lo, hi, false, false, note};
  }
  static ParamRange open(double lo, double hi, const char* note = "") {
    return {lo, hi, true, true, note};
  }
  static ParamRange openClosed(double lo, double hi, const char* note = "") {
    return {lo, hi, true, false, note};
  }
  static ParamRange closedOpen(double lo, double hi, const char* note = "") {
    return {lo, hi, false, true, note};
  }
  static ParamRange atLeast(double lo, const char* note = "") { return closed(lo, kInf, note); }
  static ParamRange above(double lo, const char* note = "") { return open(lo, kInf, note); }
  static ParamRange finite() { return {}; }

  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // What the message says is expected, e.g. "0 < value <= 1 (0: off)".
  std::string expected() const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

// visit(v) calls v(key, field, range, doc) for every field of a parameter struct (and
// v.group(key, child) for a nested one), from the struct's one list, fields(): the reader, the
// writer and validate() are visitors.
template <class Params>
struct VisitedParams {
  template <class Visitor>
  void visit(Visitor&& v) {
    Params::fields(static_cast<Params&>(*this), v);
  }
  template <class Visitor>
  void visit(Visitor&& v) const {
    Params::fields(static_cast<const Params&>(*this), v);
  }
};

// Matching attention candidates to the learned landmarks (landmark_matcher.h).
struct MatcherParams : VisitedParams<MatcherParams> {
  // Candidates in the image to localize: the map's attention operator, made denser. Landmarks
  // sit where tracking by correlation put them, not at edge-density maxima of other images, so
  // matching needs candidates near every textured spot.
  double candidate_density_radius_px = 8.0;
  double candidate_min_separation_px = 5.0;
  double candidate_threshold_sigmas = 0.0;
  // Stage 1, a shortlist by whole-bank correlation of coarse descriptors (blurring makes the
  // descriptor tolerant of the few pixels between an attention maximum and where the landmark
  // was tracked).
  double descriptor_blur_px = 1.5;
  int descriptor_stride = 2;
  int shortlist = 2;
  double min_prescore = 0.6;
  // Stage 2: normalized correlation of the full template near the candidate (sub-pixel), as the
  // tracker does during learning.
  int refine_radius_px = 4;
  double min_correlation = 0.75;
  double min_margin = 0.05;

  void validate() const;  // throws std::invalid_argument naming the field and value

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    using R = ParamRange;
    v("candidate_density_radius_px", p.candidate_density_radius_px,
      R::closed(0, 200, "0: the map's"), "edge-density smoothing radius of the candidates (px)");
    v("candidate_min_separation_px", p.candidate_min_separation_px,
      R::closed(0, 1000, "0: the map's"), "least distance between two candidates (px)");
    v("candidate_threshold_sigmas", p.candidate_threshold_sigmas, R::closed(-10, 10),
      "candidate threshold over the mean edge density, in sigmas (replaces the map's)");
    v("descriptor_blur_px", p.descriptor_blur_px, R::closed(0, 10),
      "blur of the stage-1 descriptor patch (px)");
    v("descriptor_stride", p.descriptor_stride, R::closed(1, 4),
      "the stage-1 descriptor samples every this many px");
    v("shortlist", p.shortlist, R::atLeast(1), "landmarks per candidate refined in stage 2");
    v("min_prescore", p.min_prescore, R::closed(-1, 1),
      "stage-1 correlation needed to be shortlisted");
    v("refine_radius_px", p.refine_radius_px, R::closed(0, 50),
      "stage 2 maximizes the correlation within this of the candidate (px)");
    v("min_correlation", p.min_correlation, R::openClosed(0, 1),
      "a match needs this correlation ...");
    v("min_margin", p.min_margin, R::closedOpen(0, 1),
      "... and must beat every other landmark by this much");
  }
};

// The likelihood of a pose given its matches (pose_posterior.h), and the priors on it.
struct LikelihoodParams : VisitedParams<LikelihoodParams> {
  // Likelihood of one matched landmark: (1 - eps) v(x) N(z; f(x), C + s^2 I) + eps / area, with
  // area the image's and v the landmark's visibility (1 within support_radius_m of a training
  // pose that saw it, falling off as a Gaussian of that width beyond).
  double outlier_fraction = 0.3;
  double min_sigma_px = 1.5;
  // The camera's tilt and roll from image to image (a robot rocking on an uneven floor): each
  // image's common vertical feature shift and turn about the principal point are estimated with
  // these priors (pose_posterior.h), and the guided search looks where they put the landmarks.
  double tilt_sigma_deg = 1.0;
  double roll_sigma_deg = 1.0;
  double support_radius_m = 0.0;
  // A robot that turned to a viewing direction knows it to a few degrees, and one image of a
  // wall hardly tells a sideways step from a turn: without a prior on the heading the estimate
  // may slide along that ridge.
  double heading_hint_sigma_deg = 5.0;

  void validate() const;

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    using R = ParamRange;
    v("outlier_fraction", p.outlier_fraction, R::open(0, 1),
      "eps: the share of matches taken as wrong, spread over the image");
    v("min_sigma_px", p.min_sigma_px, R::closedOpen(0, 100),
      "s: matching noise added to each landmark's LOO covariance (px)");
    v("tilt_sigma_deg", p.tilt_sigma_deg, R::closed(0, 10, "0: level"),
      "prior sigma of each image's camera tilt (degrees)");
    v("roll_sigma_deg", p.roll_sigma_deg, R::closed(0, 10, "0: upright"),
      "prior sigma of each image's camera roll (degrees)");
    v("support_radius_m", p.support_radius_m,
      R::atLeast(0, "0: 1.5 median training spacings of the heading group"),
      "a landmark is fully visible within this of a training pose that saw it (m)");
    v("heading_hint_sigma_deg", p.heading_hint_sigma_deg, R::closed(0, 90, "0: no prior"),
      "a heading hint without a prior is a Gaussian prior of this sigma (degrees)");
  }
};

// The coarse grid of start poses (localizer_candidates.h).
struct CandidateParams : VisitedParams<CandidateParams> {
  // Coarse grid over the map's pose bounds (+ margin), the starting points of the optimiser.
  double grid_spacing_m = 0.0;
  int grid_cells = 1600;
  double grid_min_spacing_m = 0.04;
  double bounds_margin_m = 0.15;
  double heading_search_deg = 12.0;
  double heading_step_deg = 3.0;
  double grid_sigma_px = 8.0;

  void validate() const;

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    using R = ParamRange;
    v("grid_spacing_m", p.grid_spacing_m, R::atLeast(0, "0: about grid_cells cells"),
      "spacing of the coarse grid of start positions (m)");
    v("grid_cells", p.grid_cells, R::closed(4, 1e6), "cells of the grid when its spacing is 0");
    v("grid_min_spacing_m", p.grid_min_spacing_m, R::above(0),
      "the automatic grid spacing is at least this (m)");
    v("bounds_margin_m", p.bounds_margin_m, R::closedOpen(0, 10),
      "the search extends this far beyond the training poses (m)");
    v("heading_search_deg", p.heading_search_deg, R::closed(0, 45),
      "theta within this of the hint or the group's heading (degrees) ...");
    v("heading_step_deg", p.heading_step_deg, R::openClosed(0, 45),
      "... sampled this finely on the grid (degrees)");
    v("grid_sigma_px", p.grid_sigma_px, R::atLeast(0),
      "added to every landmark's sigma on the grid, for the cell size (px)");
  }
};

// The optimisation from the best grid cells (localizer_optimiser.h, NLopt).
struct OptimiserParams : VisitedParams<OptimiserParams> {
  double anneal_sigma_px = 2.5;
  int starts = 8;
  double start_gap = 60.0;
  int max_evaluations = 100;

  void validate() const;

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    using R = ParamRange;
    v("anneal_sigma_px", p.anneal_sigma_px, R::atLeast(0),
      "the first optimisation stage's added sigma, then none (px)");
    v("starts", p.starts, R::atLeast(1), "best separated grid cells the optimiser starts from ...");
    v("start_gap", p.start_gap, R::above(0),
      "... that score within this of the best cell (log units)");
    v("max_evaluations", p.max_evaluations, R::atLeast(5),
      "evaluations per optimisation stage (NLopt LBFGS)");
  }
};

// Guided verification of an estimate (localizer_verification.h).
struct VerificationParams : VisitedParams<VerificationParams> {
  // After the first estimate, every landmark predicted in view is searched for around its
  // prediction with its nearest template (the paper's "predictive model and tracking"), and the
  // estimate is refined with the larger set. From a start far off, two rounds can stop short of
  // the right pose with landmarks still unfound: rounds go on while the pose still moves.
  bool guided_matching = true;
  int guided_radius_px = 6;
  int guided_max_radius_px = 16;
  int guided_rounds = 2;
  int guided_max_rounds = 4;
  double guided_converged_m = 0.02;
  double guided_converged_deg = 0.5;
  // A tiled texture leaves no unambiguous bottom-up match (map_localizer.cpp).
  bool retry_ambiguous = true;
  bool verify_start = true;
  int verify_hypotheses = 4;
  // The guided search's detection model, for the evidence of a pose: a landmark expected in
  // view (predicted in the image and seen from the training poses near the pose) is found with
  // probability guided_detection at the right pose, and with guided_false_detection at a wrong
  // one.
  double guided_detection = 0.95;
  double guided_false_detection = 0.3;

  void validate() const;

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    using R = ParamRange;
    v("guided_matching", p.guided_matching, R{},
      "search every landmark predicted in view around its prediction, refine, repeat");
    v("guided_radius_px", p.guided_radius_px, R::closed(1, 50),
      "guided search radius around the prediction, at least ... (px)");
    R max_radius = R::closed(p.guided_radius_px, 50);
    max_radius.lo_name = "guided_radius_px";
    v("guided_max_radius_px", p.guided_max_radius_px, max_radius,
      "... 2.5 sigma of the landmark's C + s^2, at most this (px)");
    v("guided_rounds", p.guided_rounds, R::closed(1, 10),
      "rounds of guided search and refinement, at least ...");
    R max_rounds = R::closed(p.guided_rounds, 20);
    max_rounds.lo_name = "guided_rounds";
    v("guided_max_rounds", p.guided_max_rounds, max_rounds,
      "... and on while a refinement moves the pose, up to this");
    v("guided_converged_m", p.guided_converged_m, R::open(0, 1),
      "a refinement moving the pose less than this has converged (m) ...");
    v("guided_converged_deg", p.guided_converged_deg, R::open(0, 45),
      "... and turning it less than this (degrees)");
    v("retry_ambiguous", p.retry_ambiguous, R{},
      "localize a rejected view again from ambiguous bottom-up matches too");
    v("verify_start", p.verify_start, R{},
      "verify LocalizeOptions::start too (false: the image alone)");
    v("verify_hypotheses", p.verify_hypotheses, R::atLeast(1),
      "distinct optima verified by guided matching (the best verified one wins)");
    v("guided_detection", p.guided_detection, R::open(0, 1),
      "probability of finding a landmark expected in view at the right pose");
    R false_detection = R::open(0, p.guided_detection);
    false_detection.note = "under guided_detection";
    v("guided_false_detection", p.guided_false_detection, false_detection,
      "probability of finding a landmark expected in view at a wrong pose");
  }
};

// The refiners that propose other poses from the best so far (localizer_refiners.h).
struct RefinerParams : VisitedParams<RefinerParams> {
  // A periodic texture explains a pose turned by its period almost as well as the right one
  // (localizer_refiners.h).
  double alias_found_fraction = 0.9;
  int alias_steps = 4;
  // Twins (landmark_twins.h, localizer_refiners.h): landmarks whose templates correlate with
  // another's seen from a pose at least ambiguity_distance_m away.
  double twin_min_correlation = 0.9;
  int twin_min_votes = 3;
  int twin_shifts = 2;
  // The ridge (localizer_refiners.h): one view of far surfaces trades a sideways step for a turn.
  int ridge_steps = 2;
  double ridge_step_m = 0.3;
  double ridge_min_turn_deg = 3.0;

  void validate() const;

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    using R = ParamRange;
    v("alias_found_fraction", p.alias_found_fraction, R::closed(0, 1, "0: never"),
      "under this share of the expected landmarks found, nearby headings are verified too");
    v("alias_steps", p.alias_steps, R::closed(0, 20),
      "grid heading steps either side verified for aliasing");
    v("twin_min_correlation", p.twin_min_correlation, R::openClosed(0, 1),
      "template correlation that makes two landmarks twins");
    v("twin_min_votes", p.twin_min_votes, R::atLeast(0, "0: off"),
      "found landmarks that must agree on where their twins were seen");
    v("twin_shifts", p.twin_shifts, R::closed(1, 10), "twin places verified at most");
    v("ridge_steps", p.ridge_steps, R::closed(0, 10, "0: off"),
      "poses verified along the ridge where position trades for heading");
    v("ridge_step_m", p.ridge_step_m, R::openClosed(0, 2), "spacing of those poses (m)");
    v("ridge_min_turn_deg", p.ridge_min_turn_deg, R::closed(0, 90),
      "the ridge is walked when the estimate is turned more than this (degrees)");
  }
};

// The acceptance decision (localizer_acceptance.h).
struct AcceptanceParams : VisitedParams<AcceptanceParams> {
  // Acceptance (localizer_acceptance.h). With guided matching the ratio is that of the guided
  // matches, each against its search window (a match sought near a prediction is no evidence
  // for it by being near; the bottom-up matches the pose was fitted to are left out, their
  // agreement is partly by construction), plus the detection evidence: + log(d' / f) per
  // landmark expected in view and found, + log((1 - d') / (1 - f)) per one missed (d' = d times
  // the fraction of the nearby training poses that saw it; d, f: guided_detection,
  // guided_false_detection), so it scales with the landmarks in view. 20 is about log(grid
  // cells x headings searched) + log(10^4).
  int min_inliers = 5;
  double min_log_likelihood_ratio = 20.0;
  // A goodness-of-fit test of the detection model, which the ratio alone (right pose vs chance)
  // does not make: aliased poses find markedly fewer of the expected landmarks than right ones.
  double min_found_fraction = 0.8;
  double ambiguity_margin = 5.0;
  double ambiguity_distance_m = 0.15;
  // Only a label: a featureless estimate is judged as any other (a small poster on a white wall
  // can still be enough). The edge map's units: Sobel of the image scaled to [0, 1].
  double texture_min_gradient = 0.15;
  double featureless_fraction = 0.02;

  void validate() const;

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    using R = ParamRange;
    v("min_inliers", p.min_inliers, R::atLeast(0),
      "accepted with at least this many inliers (responsibility > 0.5) ...");
    v("min_log_likelihood_ratio", p.min_log_likelihood_ratio, R::finite(),
      "... and a log-likelihood ratio against all-outliers at least this");
    v("min_found_fraction", p.min_found_fraction, R::closed(0, 1),
      "with guided matching, at least this share of the expected landmarks found");
    v("ambiguity_margin", p.ambiguity_margin, R::atLeast(0, "0: no test"),
      "the estimate must beat every verified pose farther away by this (log units) ...");
    v("ambiguity_distance_m", p.ambiguity_distance_m, R::above(0), "... farther than this (m)");
    v("texture_min_gradient", p.texture_min_gradient, R::openClosed(0, 8),
      "an edge pixel has at least this gradient (image_texture.h)");
    v("featureless_fraction", p.featureless_fraction, R::closed(0, 1),
      "a view with a smaller share of edge pixels is labelled featureless");
  }
};

// The localizer's parameters, one struct per stage; in YAML, one mapping per stage
// (localizer_params_reader.h).
struct LocalizerParams : VisitedParams<LocalizerParams> {
  MatcherParams matcher;
  LikelihoodParams likelihood;
  CandidateParams candidates;
  OptimiserParams optimiser;
  VerificationParams verification;
  RefinerParams refiners;
  AcceptanceParams acceptance;

  void validate() const;  // throws std::invalid_argument naming the stage, field and value

  template <class Self, class Visitor>
  static void fields(Self& p, Visitor& v) {
    v.group("matcher", p.matcher);
    v.group("likelihood", p.likelihood);
    v.group("candidates", p.candidates);
    v.group("optimiser", p.optimiser);
    v.group("verification", p.verification);
    v.group("refiners", p.refiners);
    v.group("acceptance", p.acceptance);
  }
};

}  // namespace tether::localization
