#pragma once
// What the single-image localizer (map_localizer.h) takes and gives: options, views, matches,
// the sightings of its guided search and the result with its verdict.

#include <Eigen/Core>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "localization/landmark_matcher.h"
#include "localization/pose_posterior.h"

namespace tether::localization {

// Input that does not fit the map (wrong image size or type, empty image, bad options).
class LocalizerInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LocalizeOptions {
  // rad, world frame: view 0 looks roughly this way (the search is within heading_search_deg
  // of it and, without a prior, it is a prior of heading_hint_sigma_deg on the heading).
  std::optional<double> heading_hint;
  std::optional<PosePrior> prior;  // Gaussian prior on the pose (e.g. from odometry)
  // Where the robot believes view 0 was taken (e.g. its filter's pose): verified by guided
  // matching besides the search's own optima, so a place whose bottom-up matches fail is still
  // found from near it. Not a prior: the estimate is the image's, and every acceptance test
  // (the ambiguity test against the other optima included) judges it.
  std::optional<common::Pose2> start;
};

// One image of a multi-view fix: its heading is the pose's theta + heading_offset.
struct LocalizationView {
  cv::Mat image;                // 8-bit grey, the map's camera size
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
  double log_likelihood = 0.0;  // sum_i log p(z_i | pose), px^-2 densities
  // Against every match being an outlier, with the detection evidence when guided matching ran
  // (localizer_params.h); what the acceptance test compares with its threshold.
  double log_likelihood_ratio = 0.0;
  int landmarks_matched = 0;  // observations in the final posterior (the guided matches
                              // when guided matching ran)
  int inliers = 0;            // of them, explained by the landmark model
  int landmarks_in_view = 0;  // predicted in view at the estimate (guided search) ...
  int landmarks_found = 0;    // ... and found there
  int candidates = 0;         // attention candidates, all views
  // The share of pixels on an edge (image_texture.h), the most textured view's; featureless:
  // under the params' featureless_fraction, a blank surface that no map has landmarks for.
  double textured_fraction = 0.0;
  bool featureless = false;
  bool accepted = false;
  std::string reason;  // why rejected (empty when accepted)
  // Every acceptance test but the likelihood-ratio threshold passed: with a threshold t the
  // estimate is accepted iff this and log_likelihood_ratio >= t (for choosing t).
  bool passes_except_ratio = false;
  int heading_id = -1;  // view 0's heading group id (-1: none)
  std::vector<int> matched_per_view;
  int starts = 0;      // optimisations run
  int hypotheses = 0;  // distinct optima verified by guided matching
  // The best verified pose more than ambiguity_distance_m from the estimate (-inf: none).
  double rival_log_likelihood_ratio = -std::numeric_limits<double>::infinity();
  // With guided matching: every landmark expected in view in the estimate's last search round
  // (predicted at the pose it searched from, within guided_converged_m of the estimate), found
  // or not; landmarks_in_view of them, landmarks_found found.
  std::vector<LandmarkSighting> sightings;
};

}  // namespace tether::localization
