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

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "landmarks/landmark_map.h"
#include "localization/landmark_matcher.h"
#include "landmarks/landmark_predictor.h"
#include "localization/landmark_twins.h"
#include "localization/localizer_params.h"
#include "localization/pose_posterior.h"

namespace tether::landmarks {

// Input that does not fit the map (wrong image size or type, empty image, bad options).
class LocalizerInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LocalizeOptions {
  // rad, world frame: view 0 looks roughly this way (the search is within heading_search_deg
  // of it and, without a prior, it is a prior of heading_hint_sigma_deg on the heading).
  std::optional<double> heading_hint;
  std::optional<PosePrior> prior;      // Gaussian prior on the pose (e.g. from odometry)
  // Where the robot believes view 0 was taken (e.g. its filter's pose): verified by guided
  // matching besides the search's own optima, so a place whose bottom-up matches fail is still
  // found from near it. Not a prior: the estimate is the image's, and every acceptance test
  // (the ambiguity test against the other optima included) judges it.
  std::optional<common::Pose2> start;
};

// One image of a multi-view fix: its heading is the pose's theta + heading_offset.
struct LocalizationView {
  cv::Mat image;  // 8-bit grey, the map's camera size
  double heading_offset = 0.0;  // rad
};

// Matches of one view against one heading group (index into map.headings), for
// localizeMatches.
struct ViewMatches {
  int heading_index = 0;
  double heading_offset = 0.0;
  std::vector<LandmarkMatch> matches;
};

// One landmark the final guided search expected in view: where it looked and what it found.
struct LandmarkSighting {
  int view = 0;                                         // index of the image (0 for a single image)
  int heading_id = -1;                                  // the landmark's heading group ...
  int landmark_id = -1;                                 // ... and its id there (LandmarkModel::id)
  Eigen::Vector2d predicted = Eigen::Vector2d::Zero();  // px, the model's (u, v) at the pose
  int radius_px = 0;                                    // searched within this of the prediction
  double detection_probability = 0.0;  // guided_detection x the share of nearby training
                                       // poses that saw it
  bool found = false;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // px, where found (found only)
  double correlation = 0.0;                      // of the match (found only)
};

struct LocalizationResult {
  common::Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // m^2, m rad, rad^2
  double log_likelihood = 0.0;        // sum_i log p(z_i | pose), px^-2 densities
  // Against every match being an outlier, with the detection evidence when guided matching ran
  // (localizer_params.h); what the acceptance test compares with its threshold.
  double log_likelihood_ratio = 0.0;
  int landmarks_matched = 0;          // observations in the final posterior (the guided matches
                                      // when guided matching ran)
  int inliers = 0;                    // of them, explained by the landmark model
  int landmarks_in_view = 0;          // predicted in view at the estimate (guided search) ...
  int landmarks_found = 0;            // ... and found there
  int candidates = 0;                 // attention candidates, all views
  // The share of pixels on an edge (image_texture.h), the most textured view's; featureless:
  // under the params' featureless_fraction, a blank surface that no map has landmarks for.
  double textured_fraction = 0.0;
  bool featureless = false;
  bool accepted = false;
  std::string reason;                 // why rejected (empty when accepted)
  // Every acceptance test but the likelihood-ratio threshold passed: with a threshold t the
  // estimate is accepted iff this and log_likelihood_ratio >= t (for choosing t).
  bool passes_except_ratio = false;
  int heading_id = -1;                // view 0's heading group id (-1: none)
  std::vector<int> matched_per_view;
  int starts = 0;                     // optimisations run
  int hypotheses = 0;                 // distinct optima verified by guided matching
  // The best verified pose more than ambiguity_distance_m from the estimate (-inf: none).
  double rival_log_likelihood_ratio = -std::numeric_limits<double>::infinity();
  // With guided matching: every landmark expected in view in the estimate's last search round
  // (predicted at the pose it searched from, within guided_converged_m of the estimate), found
  // or not; landmarks_in_view of them, landmarks_found found.
  std::vector<LandmarkSighting> sightings;
};

class MapLocalizer {
 public:
  // Precomputes templates, the landmark models' fast evaluators and their predictions on the
  // coarse grid. Throws std::invalid_argument for a map without landmarks or valid camera, or
  // bad parameters.
  explicit MapLocalizer(LandmarkMap map, const LocalizerParams& params = {});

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

  const LandmarkMap& map() const { return map_; }
  // An image of the map's camera as the localizer sees it (undistorted with the calibration).
  cv::Mat undistorted(const cv::Mat& image) const { return undistort_(image); }
  const LocalizerParams& params() const { return params_; }
  double gridSpacing() const { return step_; }
  double supportRadius(int heading_index) const { return groups_.at(heading_index).support; }
  // How many landmarks of the heading group nearest pose.theta the guided search would expect
  // in view at `pose` (predicted in the image, within their support, seen from most training
  // poses near it). For evaluation: at the true pose it tells a map with nothing to offer
  // there from a localizer that missed what the map has.
  int expectedInView(const common::Pose2& pose) const;
  // LocalizerParams::tilt_sigma_deg and roll_sigma_deg in the map's camera.
  ViewAttitudePrior attitudePrior() const;
  const LandmarkPredictor& predictor(int heading_index, int landmark) const {
    return groups_.at(heading_index).predictors.at(landmark);
  }

 private:
  struct Group {
    LandmarkMatcher matcher;
    std::vector<LandmarkPredictor> predictors;
    std::vector<int> radius;  // guided search radius per landmark (px)
    std::vector<std::vector<TwinShift>> twins;  // per landmark (landmark_twins.h)
    double support = 0.3;  // m
    // Per landmark, per grid cell: (u, v) at the reference heading and log visibility.
    std::vector<float> u, v, logv;
    // The training poses that saw any landmark (the models' centres), and which landmark each
    // saw (seen[l * poses + i]): how often a landmark was seen from near a pose.
    std::vector<Eigen::Vector2d> poses;
    std::vector<char> seen;
    // Fraction of the training poses within `support` of (x, y) that saw landmark l, for each
    // l (all zero when no training pose is that near).
    void seenFractions(double x, double y, std::vector<double>* out) const;
    // Landmark l's prediction at (x, y, theta) if it lies in the image (a patch's margin from
    // the border) and (x, y) is within its support.
    std::optional<Eigen::Vector2d> predictInImage(size_t l, double x, double y, double theta,
                                                  const CameraInfo& cam, int patch_half) const;
  };
  struct Hypothesis {
    int g0 = 0;                   // view 0's group
    double theta_center = 0.0;
    std::vector<int> view_group;  // group of each view
  };
  struct Search;

  std::vector<Hypothesis> hypotheses(const std::vector<double>& offsets,
                                     const LocalizeOptions& o) const;
  LocalizationResult solve(const std::vector<double>& offsets,
                           const std::vector<Hypothesis>& hyps,
                           const std::vector<std::vector<std::vector<LandmarkMatch>>>& matches,
                           const std::vector<const PreparedImage*>& images,
                           const LocalizeOptions& o) const;
  LocalizationResult rejected(const std::vector<Hypothesis>& hyps, const LocalizeOptions& o,
                              const std::string& reason) const;
  void checkOptions(const LocalizeOptions& o) const;

  LandmarkMap map_;
  LocalizerParams params_;
  common::Undistorter undistort_;  // images of the map's lens into its pinhole camera
  std::vector<Group> groups_;
  double x0_ = 0.0, y0_ = 0.0, step_ = 0.1;  // grid origin and spacing (m)
  int nx_ = 1, ny_ = 1;
};

}  // namespace tether::landmarks
