#include "features/feature_fix_json.h"

namespace tether::features {

nlohmann::json toJson(const FeatureFix& r, Solver solver) {
  nlohmann::json j;
  j["method"] = "features";
  j["solver"] = solverName(solver);
  j["pose"] = {{"x", r.pose.x}, {"y", r.pose.y}, {"theta", r.pose.theta}};
  std::vector<double> cov(9);
  for (int i = 0; i < 9; ++i) cov[i] = r.covariance(i / 3, i % 3);
  j["covariance"] = cov;
  // The landmark method's likelihoods have no counterpart here.
  j["log_likelihood"] = nullptr;
  j["log_likelihood_ratio"] = nullptr;
  j["landmarks_matched"] = r.matches;
  j["inliers"] = r.inliers;
  j["keypoints"] = r.keypoints;
  j["reprojection_rms_px"] = r.rms_px;
  if (r.six_dof) {
    j["out_of_plane"] = {{"height_m", r.six_dof->height_error_m},
                         {"tilt_rad", r.six_dof->tilt_error_rad},
                         {"roll_rad", r.six_dof->roll_rad}};
  }
  j["accepted"] = r.accepted;
  if (!r.accepted) j["reason"] = r.reason;
  return j;
}

}  // namespace tether::features
