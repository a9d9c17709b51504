#pragma once
// The state one pose search passes between the localizer's stages (map_localizer.h):
//   localizer_candidates.h   bottom-up posteriors scored on the coarse grid -> GridStarts
//   localizer_optimiser.h    each start optimised (NLopt) -> Optimums
//   localizer_verification.h the best distinct optima verified by guided matching -> SearchState
//   localizer_refiners.h     more poses proposed from the best so far, verified alike
//   localizer_acceptance.h   the best verified pose -> LocalizationResult with its verdict
// SearchContext holds what every stage reads (the map, the images, the hypotheses and their
// bottom-up posteriors); SearchState what verification and the refiners accumulate.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <vector>

#include "landmarks/landmark_map.h"
#include "localization/landmark_matcher.h"
#include "localization/localizer_group.h"
#include "localization/localizer_params.h"
#include "localization/localizer_types.h"
#include "localization/pose_posterior.h"

namespace tether::localization {

// One viewing direction searched: view 0 in heading group g0 around theta_center.
struct HeadingHypothesis {
  int g0 = 0;
  double theta_center = 0.0;
  std::vector<int> view_group;  // group of each view
};

// A hypothesis' bottom-up matches as observations, with the grid table each one reads, and
// their posterior.
struct BottomUpPosterior {
  struct ObservationSource {
    int group, landmark;
    double ref_theta;  // the group's reference heading
  };
  std::vector<PoseObservation> obs;
  std::vector<ObservationSource> sources;  // per observation
  std::optional<PosePosterior> post;
  std::vector<int> per_view;  // observations per view
};

// A local optimum of a hypothesis' bottom-up posterior (lp: log posterior plus n log(area),
// for ranking hypotheses with different matches).
struct Optimum {
  double lp = 0.0;
  int h = 0;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
};

// A pose hypothesis after guided matching: its posterior and the evidence for it.
struct VerifiedPose {
  int h = -1;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::optional<PosePosterior> post;  // empty: the bottom-up posterior of hypothesis h
  std::vector<int> per_view;
  struct Found {
    int group, landmark;
    Eigen::Vector2d uv;
    double offset;  // the view's heading offset
  };
  std::vector<Found> found_landmarks;       // expected in view and found
  std::vector<LandmarkSighting> sightings;  // expected in view, found or not
  int in_view = 0, found = 0;
  double best_view_fit = 1.0;  // highest found / expected over the views
  PosteriorSummary sum;
  double score = -std::numeric_limits<double>::infinity();  // ratio incl. detection terms
};

struct SearchContext {
  const landmarks::LandmarkMap& map;
  const LocalizerParams& params;
  const std::vector<LocalizerGroup>& groups;
  const SearchGrid& grid;
  const std::vector<double>& offsets;  // each view's heading offset (rad)
  const std::vector<HeadingHypothesis>& hyps;
  const std::vector<const PreparedImage*>& images;  // empty: no guided matching
  const LocalizeOptions& options;
  ViewAttitudePrior attitude;
  // The options' prior, or the heading hint's soft prior on the heading.
  std::optional<PosePrior> prior;
  double area = 0.0;                         // px^2, the image's
  double eps = 0.0;                          // outlier_fraction
  double step_t = 0.0;                       // rad, the grid's heading step
  bool guided = false;                       // guided matching runs (it needs images)
  bool from_start = false;                   // options.start is verified too
  std::vector<BottomUpPosterior> bottom_up;  // per hypothesis

  // The context of a search over `matches[view][group]`, with every bottom-up posterior.
  SearchContext(const landmarks::LandmarkMap& map, const LocalizerParams& params,
                const std::vector<LocalizerGroup>& groups, const SearchGrid& grid,
                const std::vector<double>& offsets, const std::vector<HeadingHypothesis>& hyps,
                const std::vector<std::vector<std::vector<LandmarkMatch>>>& matches,
                const std::vector<const PreparedImage*>& images, const LocalizeOptions& options,
                const ViewAttitudePrior& attitude);
  // Whether any hypothesis has a bottom-up match.
  bool anyMatch() const;
  // The poses searched for hypothesis h: its group's bounds plus the margin, its heading
  // range plus two grid steps.
  void boundsOf(int h, Eigen::Vector3d* lo, Eigen::Vector3d* hi) const;
};

// What verification and the refiners accumulate: the best verified pose, every verified pose
// that may rival it in the ambiguity test, and how many poses were verified.
struct SearchState {
  VerifiedPose best;
  std::vector<std::pair<Eigen::Vector3d, double>> scored;  // pose, score
  int verified = 0;
  int starts = 0;  // optimisations started from the grid

  // Records v as a rival and keeps it if it beats the best.
  void offer(VerifiedPose v);
  // Keeps v if it beats the best, without recording it as a rival.
  void keepIfBetter(VerifiedPose v);
};

}  // namespace tether::localization
