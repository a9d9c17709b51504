#pragma once
// A feature fix as tether-localize prints it: the landmark method's keys where they mean the
// same (pose, covariance, landmarks_matched, inliers, accepted, reason), the rest null, and
// the peer's own (keypoints, reprojection_rms_px, the P3P out-of-plane residual).

#include <nlohmann/json.hpp>

#include "features/feature_localizer.h"

namespace tether::features {

nlohmann::json toJson(const FeatureFix& fix, Solver solver);

}  // namespace tether::features
