#pragma once
// Builds a feature map from tethered captures (the same training set tether-learn reads):
// features in every image, ratio-test matches between nearby captures looking the same way,
// checked against the epipolar geometry the known poses imply, chained into tracks, each
// track triangulated; points with enough views and a small reprojection error are kept.
// A rocking robot's captures are each turned by a degree or so from the level pose the tether
// gives: with attitude_passes > 0 the tests start loose, each capture's attitude is refined
// against the points (capture_attitude.h), and the tests narrow round by round to the final
// ones, the tracks re-formed and re-triangulated from the refined cameras.

#include <functional>
#include <string>

#include "features/feature_map.h"
#include "learning/training_set.h"

namespace tether::features {

struct BuildParams {
  DetectorParams detector;
  CameraMount mount;
  double pair_max_distance_m = 0.8;  // captures this close ...
  double pair_max_turn_rad = 0.61;   // ... and turned at most this much (35°) are matched
  int pair_neighbours = 8;           // nearest partners per image
  double ratio = 0.8;                // Lowe's ratio test
  double epipolar_px = 2.0;          // distance to the epipolar line a match may have
  int min_views = 3;
  double max_reprojection_px = 1.5;  // rms over the kept views
  double outlier_px = 3.0;           // a view this far off is dropped and the point re-solved
  double min_angle_rad = 0.026;      // 1.5° between the widest two rays
  int attitude_passes = 3;           // rounds of per-capture attitude refinement (0: none)
  double loose_px = 12.0;  // the first round's epipolar and outlier tests (about 1.3° of rocking)
};

struct BuildStats {
  int images = 0;
  long keypoints = 0;
  int pairs = 0;
  long matches = 0;  // after the ratio and epipolar tests
  long tracks = 0;   // with min_views images or more
  int points = 0;
  double seconds_detect = 0.0, seconds_match = 0.0, seconds_triangulate = 0.0;
  // Attitude refinement: rms of the corrections over the captures refined, and the captures'
  // median rms pixel error against the points before the first and after the last round.
  int captures_refined = 0;
  double attitude_correction_deg = 0.0;
  double capture_rms_before_px = 0.0, capture_rms_after_px = 0.0;
};

using BuildProgress = std::function<void(const std::string& stage, size_t done, size_t total)>;

// `camera`: the images' valid intrinsics. Throws std::invalid_argument for an empty set.
FeatureMap buildFeatureMap(const learning::TrainingSet& set, const landmarks::CameraInfo& camera,
                           const BuildParams& params, BuildStats* stats = nullptr,
                           const BuildProgress& progress = {});
// The same from given camera poses, one per image (e.g. the true ones, to measure what the
// poses cost); attitude_passes still refines them.
FeatureMap buildFeatureMapFrom(const learning::TrainingSet& set, std::vector<CameraPose> cameras,
                               const landmarks::CameraInfo& camera, const BuildParams& params,
                               BuildStats* stats = nullptr, const BuildProgress& progress = {});

}  // namespace tether::features
