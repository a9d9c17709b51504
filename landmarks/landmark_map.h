#pragma once
// The learned visual map: per viewing direction (heading group) a set of landmark models.
// This is the interface the single-image localizer uses: evaluate a landmark's predicted image
// position and its Jacobian with respect to the robot pose, its a-priori covariance C, and the
// templates to find it in a new image (with the attention operator and the tracking parameters
// the map was learned with).

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/camera_calibration.h"
#include "landmarks/attention.h"
#include "landmarks/camera_info.h"
#include "landmarks/rbf_model.h"
#include "landmarks/tracking_params.h"

namespace tether::landmarks {

// An observed appearance of the landmark: the patch seen from a training pose.
struct LandmarkTemplate {
  double x = 0.0, y = 0.0, theta = 0.0;          // training pose (world frame, m, rad)
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // where it was seen, px
  cv::Mat patch;                                 // 8-bit grey, (2 patch_half + 1)^2
};

class LandmarkModel {
 public:
  int id = -1;                // unique within its heading group
  int observation_count = 0;  // matches the model was fitted to (after outlier removal)
  Eigen::Vector2d prototype_uv = Eigen::Vector2d::Zero();  // in the bootstrap image
  double reference_theta = 0.0;  // heading the model's (u, v) refer to (the group's), rad
  CameraInfo camera;             // for the heading correction
  RbfModel rbf;                  // (x, y) m -> (u, v) px at reference_theta
  Eigen::Matrix2d cv_covariance = Eigen::Matrix2d::Zero();  // C: LOO residual covariance, px^2
  std::vector<LandmarkTemplate> templates;

  // Predicted image position at (x, y) and the reference heading.
  Eigen::Vector2d predict(double x, double y) const;
  // Predicted image position at pose (x, y, theta): the model at (x, y), turned by
  // theta - reference_theta (heading_warp.h). J (2x3) = d(u, v) / d(x, y, theta).
  Eigen::Vector2d predict(double x, double y, double theta, Eigen::Matrix<double, 2, 3>* J) const;
  // Distance (m) from (x, y) to the nearest training pose that saw the landmark: beyond a few
  // kernel widths the model only returns its mean and the landmark is likely not visible.
  double distanceToSupport(double x, double y) const;
  // The template taken nearest to (x, y).
  const LandmarkTemplate& nearestTemplate(double x, double y) const;
  double cvRmsPx() const { return std::sqrt(cv_covariance.trace()); }
};

struct PoseBounds {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // m, of the training poses
};

struct HeadingMap {
  int heading_id = 0;
  double reference_theta = 0.0;  // circular mean of the group's headings, rad
  PoseBounds bounds;
  int training_images = 0;
  std::vector<LandmarkModel> landmarks;
};

struct LandmarkMap {
  CameraInfo camera;  // the pinhole camera of the images learned (after undistortion)
  // The lens the training images were undistorted with into `camera` (none: taken as pinhole
  // images); the localizer undistorts new images of that camera the same way.
  std::optional<common::CameraCalibration> calibration;
  AttentionParams attention;  // the operator to run on a new image
  TrackingParams tracking;    // patch size, search window, correlation threshold
  std::vector<HeadingMap> headings;

  // The heading group whose reference heading is nearest theta; nullptr if the map is empty.
  const HeadingMap* nearestHeading(double theta) const;
  int landmarkCount() const;
};

}  // namespace tether::landmarks
