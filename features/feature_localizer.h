#pragma once
// The structure-based peer of tether's landmark localizer: one image's features matched to the
// map's descriptors (ratio test), the pose solved in RANSAC (planar 3-DoF by default, or P3P
// with 6 DoF read onto the plane), accepted by its inlier count and reprojection error.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "features/feature_map.h"
#include "features/pose_solvers.h"

namespace tether::features {

// planar: (x, y, theta), the camera's attitude fixed by its mount; planar_attitude: the same
// hypotheses, refined with the camera's pitch and roll free (a rocking robot); p3p: 6 DoF.
enum class Solver { kPlanar, kPlanarAttitude, kP3p };
std::string solverName(Solver s);
// "planar" | "planar_attitude" | "p3p"; throws naming the value otherwise.
Solver parseSolver(const std::string& name);

struct FeatureLocalizerParams {
  Solver solver = Solver::kPlanarAttitude;
  double ratio = 0.8;
  int ransac_iterations = 500;
  double inlier_px = 4.0;
  int min_inliers = 12;              // accept: at least this many inliers ...
  double max_rms_px = 2.0;           // ... whose rms reprojection error is at most this
  double heading_window_rad = 0.35;  // with a hint: solutions within 20° of it
  uint64_t seed = 1;
};

struct FeatureFix {
  common::Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  bool accepted = false;
  std::string reason;  // why not accepted
  int keypoints = 0;
  int matches = 0;  // after the ratio test
  int inliers = 0;
  double rms_px = 0.0;
  std::optional<PlanarReading> six_dof;  // p3p: out-of-plane residual
};

class FeatureLocalizer {
 public:
  explicit FeatureLocalizer(FeatureMap map, const FeatureLocalizerParams& params = {});
  ~FeatureLocalizer();
  FeatureLocalizer(FeatureLocalizer&&) noexcept;

  // `gray`: 8-bit, of the map camera's size (throws std::invalid_argument otherwise).
  FeatureFix localize(const cv::Mat& gray, std::optional<double> heading_hint = {}) const;

  const FeatureMap& map() const { return map_; }
  const FeatureLocalizerParams& params() const { return params_; }

 private:
  FeatureMap map_;
  FeatureLocalizerParams params_;
  struct Index;
  std::unique_ptr<Index> index_;  // the descriptor matcher, trained once
};

}  // namespace tether::features
