#pragma once
// The random walk of paper §1.6.2.1 (Fig. 1.12b): the explorer starts at a random position of
// the mapped area, takes `steps` random steps through free space (planner::randomWalk), and
// after each step turns to the nearest viewing direction of the map and takes an image. The walk
// is the shipped single-robot mission, explorer_robot::LocalizationWalk, run in-process on
// sim::Simulation (diff-drive bodies, odometry errors, the base's laser): it drives on its EKF
// (odometry, and each visual fix it accepts), settles, asks for an image, and the experiment
// renders it, localizes it with the map and hands the fix back. Three estimates are followed:
// odometry alone (set to the tracker's estimate at the start, as in the paper), vision alone
// (one image per stop) and vision + odometry (the mission's EKF). At the start the robot looks
// once before its first step: stop 0. Beside them, the structure-based peer (features/) on the
// same images, and the mission's EKF fed by its fixes instead over the same odometry: the robot
// drives on tether's EKF, so stops and images stay the same for both.

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "experiments/experiment_observer.h"
#include "experiments/experiment_positions.h"
#include "experiments/experiment_retrieval.h"
#include "experiments/experiment_spec.h"
#include "features/feature_localizer.h"
#include "localization/map_localizer.h"

namespace tether::experiments {

// The peer at one stop: its fix of the stop's image and the EKF that takes its fixes.
struct WalkPeerStop {
  features::FeatureFix fix;
  double seconds = 0.0;  // wall time of the fix
  common::Pose2 fused;   // the peer's EKF after this stop's fix
  Eigen::Matrix3d fused_cov = Eigen::Matrix3d::Zero();
  bool fix_used = false;
  std::string fix_outcome;  // as the mission's (explorer_robot::fixOutcomeName)
};

struct WalkStop {
  int64_t utime = 0;
  common::Pose2 truth;
  double nominal_heading = 0.0;  // map heading turned to (on the mission's estimate)
  std::optional<common::PoseWithCovariance> tracker;
  common::Pose2 odometry;  // odometry only, world frame
  localization::LocalizationResult vision;
  double seconds_vision = 0.0;  // wall time of `vision`
  // Beyond the paper: where `vision` is rejected, the robot looks again in the map's other
  // directions (as tether-explorer --max-views 4), the views fused; `vision` itself if accepted.
  localization::LocalizationResult look_again;
  int look_again_views = 1;
  RetrievalResult retrieval;  // nearest-neighbour baseline on the same image
  common::Pose2 fused;        // EKF after this stop's visual fix
  Eigen::Matrix3d fused_cov = Eigen::Matrix3d::Zero();
  bool fix_used = false;             // the EKF accepted the visual fix
  std::string fix_outcome;           // what the mission made of it (explorer_robot::fixOutcomeName)
  bool reached = true;               // the step's goal was reached (not blocked)
  std::optional<WalkPeerStop> peer;  // when the peer ran
};

struct WalkResult {
  common::Pose2 start;                 // true start pose
  std::vector<common::Pose2> planned;  // the random steps (goals)
  std::vector<WalkStop> stops;         // stop 0 = the start, then one per step
  std::string warning;                 // e.g. a blocked step
};

struct WalkEnd {  // errors at the last stop, cm (NaN when the reference or estimate is missing)
  double odometry_vs_tracker = 0, vision_vs_tracker = 0, fused_vs_tracker = 0;
  double odometry_vs_truth = 0, vision_vs_truth = 0, fused_vs_truth = 0;
  double retrieval_vs_tracker = 0, retrieval_vs_truth = 0;
  double tracker_vs_truth = 0;
  double look_again_vs_tracker = 0, look_again_vs_truth = 0;
  bool vision_accepted = false, look_again_accepted = false;
  int look_again_views = 0;
  bool has_peer = false;  // the peer ran; then its one view and its EKF at the last stop:
  double peer_vs_tracker = 0, peer_vs_truth = 0, peer_fused_vs_tracker = 0, peer_fused_vs_truth = 0;
  bool peer_accepted = false;
};

// Over every stop of the walk, for tether and for the peer: views accepted, fixes the EKF took
// and the median time per image.
struct WalkTally {
  int stops = 0, accepted = 0, fixes_used = 0;
  double ms_per_image = 0.0;  // median; 0 without stops
};
WalkTally tetherTally(const WalkResult& walk);
WalkTally peerTally(const WalkResult& walk);  // over the stops the peer ran at

// Runs the walk (spec: walk_steps, clearance, seed). Throws std::runtime_error if the start is
// not seen by the tracker (the odometry needs it to start from). `retrieval` and `peer` may be
// null.
WalkResult runRandomWalk(const localization::MapLocalizer& localizer,
                         const NearestImageRetrieval* retrieval,
                         const features::FeatureLocalizer* peer, const sim::World& world,
                         const TestArea& area, const ExperimentSpec& spec,
                         const std::function<void(int, int)>& progress = {});

WalkEnd walkEnd(const WalkResult& walk);
nlohmann::json toJson(const WalkEnd& e);
nlohmann::json walkJson(const WalkResult& walk);

}  // namespace tether::experiments
