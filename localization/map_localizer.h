#pragma once
// Single-image Bayesian pose estimation with a learned landmark map (paper §1.5, Fig. 1.6).
//
//   image -> dense attention candidates -> unambiguous matches to the learned landmarks
//   (landmark_matcher.h) -> robust posterior over the pose (pose_posterior.h) -> coarse grid
//   over the map's pose bounds and headings -> NLopt LBFGS (analytic Jacobians) from the best
//   separated cells, so a multi-modal posterior is handled -> verification of the best distinct
//   optima: every landmark expected in view searched for around its prediction (the paper's
//   "predictive model and tracking"), refined, searched again -> the best verified pose ->
//   pose, covariance (inverse Gauss-Newton Hessian), log-likelihood ratio, accepted or not.
// Each stage is its own file (localizer_candidates.h, localizer_optimiser.h,
// localizer_verification.h, localizer_refiners.h, localizer_acceptance.h); the state they pass
// is localizer_search.h.
//
// The bottom-up matches only propose poses; the evidence for a pose is what the guided search
// finds there, each match against its search window, and what it does not find of the
// landmarks expected in view (localizer_params.h). A wrong pose supported by a few chance
// matches misses most of what it predicts. Periodic textures alias a pose turned by the
// period: when many expected landmarks are missing, the neighbouring headings are verified too.
//
// Viewing directions: without a heading hint or prior every heading group of the map is a
// hypothesis (its heading +- heading_search_deg); with one, only the group nearest it, and the
// hint is a soft prior on the heading. Several images taken at one position with known heading
// offsets (e.g. the four capture headings) are fused: their likelihoods multiply over the same
// pose (beyond the paper).
//
// An estimate is rejected (accepted = false, reason says why) when too few matches are inliers,
// the likelihood ratio is under the threshold, too few of the landmarks expected in view are
// found, the pose is not constrained, or the optimum lies on the edge of the searched poses.
// An image with nothing the map knows (a blank wall, another room) gives a rejected estimate;
// with no match at all the pose is the prior's mean (or the centre of the searched bounds)
// with a covariance as wide as the bounds; otherwise it is the best pose found, flagged.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/camera_calibration.h"
#include "common/pose2.h"
#include "landmarks/landmark_map.h"
#include "landmarks/landmark_predictor.h"
#include "localization/landmark_matcher.h"
#include "localization/landmark_twins.h"
#include "localization/localizer_group.h"
#include "localization/localizer_params.h"
#include "localization/localizer_search.h"
#include "localization/localizer_types.h"
#include "localization/pose_posterior.h"

namespace tether::localization {

class MapLocalizer {
 public:
  // Precomputes templates, the landmark models' fast evaluators and their predictions on the
  // coarse grid. Throws std::invalid_argument for a map without landmarks or valid camera, or
  // bad parameters.
  explicit MapLocalizer(landmarks::LandmarkMap map, const LocalizerParams& params = {});

  // Images are the camera's own: with a calibration in the map they are undistorted with it
  // into the map's pinhole camera first.
  LocalizationResult localize(const cv::Mat& image, const LocalizeOptions& options = {}) const;
  LocalizationResult localizeViews(const std::vector<LocalizationView>& views,
                                   const LocalizeOptions& options = {}) const;
  // The bottom-up matches of one image against heading group `heading_index`.
  std::vector<LandmarkMatch> matchImage(const cv::Mat& image, int heading_index) const;
  // The pose search from given matches (no guided matching: there is no image).
  LocalizationResult localizeMatches(const std::vector<ViewMatches>& views,
                                     const LocalizeOptions& options = {}) const;

  // Throws LocalizerInputError unless `image` is a non-empty 8-bit grey image of the map's
  // camera size; `what` names it in the message.
  void checkImage(const cv::Mat& image, const std::string& what = "image") const;

  const landmarks::LandmarkMap& map() const { return map_; }
  // An image of the map's camera as the localizer sees it (undistorted with the calibration).
  cv::Mat undistorted(const cv::Mat& image) const { return undistort_(image); }
  const LocalizerParams& params() const { return params_; }
  double gridSpacing() const { return grid_.step; }
  double supportRadius(int heading_index) const { return groups_.at(heading_index).support; }
  // How many landmarks of the heading group nearest pose.theta the guided search would expect
  // in view at `pose` (predicted in the image, within their support, seen from most training
  // poses near it). For evaluation: at the true pose it tells a map with nothing to offer
  // there from a localizer that missed what the map has.
  int expectedInView(const common::Pose2& pose) const;
  // LocalizerParams::tilt_sigma_deg and roll_sigma_deg in the map's camera.
  ViewAttitudePrior attitudePrior() const;
  const landmarks::LandmarkPredictor& predictor(int heading_index, int landmark) const {
    return groups_.at(heading_index).predictors.at(landmark);
  }

 private:
  std::vector<HeadingHypothesis> hypotheses(const std::vector<double>& offsets,
                                            const LocalizeOptions& o) const;
  // The pose search over the bottom-up matches[view][group], with guided matching when
  // `images` are given: the stages of localizer_search.h in order.
  LocalizationResult solve(const std::vector<double>& offsets,
                           const std::vector<HeadingHypothesis>& hyps,
                           const std::vector<std::vector<std::vector<LandmarkMatch>>>& matches,
                           const std::vector<const PreparedImage*>& images,
                           const LocalizeOptions& o) const;
  void checkOptions(const LocalizeOptions& o) const;

  landmarks::LandmarkMap map_;
  LocalizerParams params_;
  common::Undistorter undistort_;  // images of the map's lens into its pinhole camera
  std::vector<LocalizerGroup> groups_;
  SearchGrid grid_;
};

}  // namespace tether::localization
