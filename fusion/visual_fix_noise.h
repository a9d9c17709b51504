#pragma once
// A pose from one image (the landmark localizer's MAP estimate) as the EKF takes it. The
// localizer's covariance comes from the posterior's curvature and knows nothing of the landmark
// models' own error, so it can be far too small; a floor is added for that model error, so that
// one fix cannot collapse the filter. Shared by every user of visual fixes (the single-robot
// explorer, the random-walk experiment).

#include <Eigen/Core>

#include "common/angle.h"
#include "common/pose2.h"
#include "common/tracker_relation.h"

namespace tether::fusion {

struct VisualFixNoise {
  double position_floor_m = 0.03;                   // m, standard deviation added in x and in y
  double heading_floor_rad = common::deg2rad(1.0);  // rad, standard deviation added in theta
};

// The observation for PoseEkf::updatePose: `pose`, and `cov` made symmetric with the floor
// variances added to its diagonal (a non-finite input stays non-finite: the EKF refuses it as
// kInvalid). Throws std::invalid_argument when a floor is negative or NaN.
common::PoseWithCovariance visualFixObservation(const common::Pose2& pose,
                                                const Eigen::Matrix3d& cov,
                                                const VisualFixNoise& noise = {});

}  // namespace tether::fusion
