#pragma once
// Localization at random test positions (paper §1.6.1 "21 random positions", §1.6.2 "93 random
// positions ... images along the four orthogonal viewing directions"): the explorer stands at
// each position, turns to a viewing direction of the map and takes an image (and, for the
// four-view fusion, three more after turns of 90 degrees); the base's tracker measures it; the
// image is localized with the map (one view, and the four views fused), and the nearest-neighbour
// retrieval baseline answers too. Errors are summarized against the tracker's estimate (as the
// paper does) and against the truth.

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "common/pose2.h"
#include "experiments/experiment_consistency.h"
#include "experiments/experiment_facing_distance.h"
#include "experiments/experiment_observer.h"
#include "experiments/experiment_rejections.h"
#include "experiments/experiment_retrieval.h"
#include "experiments/experiment_spec.h"
#include "experiments/experiment_stats.h"
#include "features/feature_localizer.h"
#include "localization/map_localizer.h"
#include "planner/floor_map.h"

namespace tether::experiments {

struct PositionTrial {
  common::Pose2 truth;           // of view 0
  double nominal_heading = 0.0;  // the map heading the robot turned to (its heading hint)
  TrackerFix tracker;
  localization::LocalizationResult vision;  // view 0 alone
  // Landmarks of the map expected in view 0 at its true pose (MapLocalizer::expectedInView):
  // under min_map_landmarks, the map has nothing to offer there.
  int landmarks_at_truth = 0;
  // From view 0's camera to the wall or box it faces (facingDistance), m.
  double facing_distance_m = 0.0;
  // The four views fused (those whose direction the map has learned; views_fused of them).
  std::optional<localization::LocalizationResult> four_view;
  int views_fused = 0;
  // Each of those other views localized alone (offset from view 0, rad): how the one-view
  // result depends on the direction the robot faces (the paper evaluated one direction).
  struct OtherView {
    double offset = 0.0;  // rad, from view 0
    common::Pose2 truth;
    localization::LocalizationResult result;
    int landmarks_at_truth = 0;
  };
  std::vector<OtherView> other_views;
  RetrievalResult retrieval;    // baseline, view 0
  common::Pose2 odometry;       // baseline: dead reckoning over the tour of the positions
  double seconds_vision = 0.0;  // wall time of the one-view localization (diagnostic)
  // The structure-based peer on view 0 (features/), when it ran; its wall time.
  std::optional<features::FeatureFix> peer;
  double seconds_peer = 0.0;
};

// Where test positions may be: the free space (rooms minus obstacles, `clearance` from
// everything) within `max_distance` of a training position — the mapped area.
struct TestArea {
  const planner::FloorMap* floor = nullptr;
  std::vector<Eigen::Vector2d> training_positions;
  double max_distance = 0.4;  // m
  // Base stations: the explorer keeps this far from them (the base's body and the tracker's
  // minimum range), as the mapping plan does.
  std::vector<Eigen::Vector2d> stations;
  double min_station_distance = 0.6;  // m
  bool contains(const Eigen::Vector2d& p) const;
};

// `n` positions uniform over the test area (seeded rejection sampling over the free space).
// Throws std::runtime_error if the area looks empty.
std::vector<Eigen::Vector2d> randomTestPositions(const TestArea& area, int n, double clearance,
                                                 uint32_t seed);

using TrialProgress = std::function<void(int done, int total)>;

// Runs spec.positions trials (spec: evaluated_heading, four_views, heading_jitter_deg, seed);
// with spec.views_dir set, every view is written there as NNN_view_DEG.png (DEG: world heading).
// `retrieval` and `peer` (the structure-based peer, view 0 only) may be null. The odometry baseline
// (experiment_odometry_tour.h) starts at the first position's tracker estimate (its truth if the
// tracker missed it).
std::vector<PositionTrial> runPositionTrials(const localization::MapLocalizer& localizer,
                                             const NearestImageRetrieval* retrieval,
                                             const features::FeatureLocalizer* peer,
                                             ExperimentObserver& observer, const TestArea& area,
                                             const ExperimentSpec& spec,
                                             const TrialProgress& progress = {});

// One-view results of the positions in one viewing direction.
struct DirectionSummary {
  double heading = 0.0;  // nominal world heading, rad
  int views = 0;
  Rejections rejections;
  ErrorStats vs_tracker, vs_truth;  // accepted estimates
};

struct PositionSummary {
  int positions = 0;
  Rejections rejections;  // one-view estimates rejected by the localizer's tests
  int no_tracker = 0;     // positions the tracker did not see
  ErrorStats vision_vs_tracker, vision_vs_truth;  // accepted one-view estimates
  ErrorStats all_vs_truth;                        // every one-view estimate, rejected included
  ErrorStats four_view_vs_tracker, four_view_vs_truth;  // accepted fused estimates
  int four_view_rejected = 0;
  double mean_views_fused = 0.0;  // views per fused estimate (4 when the map has every direction)
  ErrorStats retrieval_vs_tracker, retrieval_vs_truth;  // every position
  ErrorStats odometry_vs_tracker, odometry_vs_truth;    // every position
  ErrorStats tracker_vs_truth;
  // With the four views: each direction's views localized alone (view 0's direction first).
  std::vector<DirectionSummary> by_direction;
  // View 0 by the distance to the surface it faces (facingDistanceEdges()).
  std::vector<FacingDistanceBand> by_facing_distance;
  // Do the accepted one-view fixes' covariances cover their errors (against the truth, every
  // direction measured)? With the localizer's own covariance, and as the EKF takes a fix (its
  // floor for the landmark models' error, fusion/visual_fix_noise.h).
  ConsistencyStats one_view_nees, one_view_fix_nees;
};

PositionSummary summarizeTrials(const std::vector<PositionTrial>& trials);
nlohmann::json toJson(const PositionSummary& s);
// One object per trial (truth, tracker, estimates, likelihoods) for results.json.
nlohmann::json trialsJson(const std::vector<PositionTrial>& trials);

}  // namespace tether::experiments
