#pragma once
// An allocation-free evaluator of one landmark model, for the localizer's inner loops: the same
// function as LandmarkModel::predict(x, y, theta, &J) (the RBF at (x, y), then the pinhole turn
// by theta - reference_theta), with the centres and weights flattened once. The localizer
// evaluates every matched landmark hundreds of times per image; LandmarkModel::predict
// allocates per call.

#include <Eigen/Core>
#include <limits>
#include <utility>
#include <vector>

#include "landmarks/camera_info.h"
#include "landmarks/landmark_map.h"

namespace tether::landmarks {

class LandmarkPredictor {
 public:
  LandmarkPredictor() = default;
  explicit LandmarkPredictor(const LandmarkModel& model);

  // (u, v) at (x, y) and the reference heading; J (2x2) = d(u, v)/d(x, y) if given; the
  // squared distance to the nearest centre and its index if nearest is given (one pass).
  Eigen::Vector2d predictAtReference(double x, double y, Eigen::Matrix2d* J = nullptr,
                                     std::pair<double, size_t>* nearest = nullptr) const;
  // (u, v) at pose (x, y, theta); J (2x3) = d(u, v)/d(x, y, theta). Returns false (and leaves
  // the outputs unset) where the turn would put the point behind the camera. With support
  // given, also distanceToSupport(x, y, support_grad) from the same pass over the centres.
  bool predict(double x, double y, double theta, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J = nullptr, double* support = nullptr,
               Eigen::Vector2d* support_grad = nullptr) const;
  // Distance (m) from (x, y) to the nearest centre (training pose that saw the landmark) and,
  // if grad is given, its gradient (zero at a centre).
  double distanceToSupport(double x, double y, Eigen::Vector2d* grad = nullptr) const;
  // False when (x, y) is certainly farther than `radius` from every centre (outside their
  // bounding box grown by radius): a quick test before distanceToSupport.
  bool nearSupport(double x, double y, double radius) const;

  double referenceTheta() const { return reference_theta_; }
  const CameraInfo& camera() const { return camera_; }
  const Eigen::Matrix2d& covariance() const { return covariance_; }

 private:
  std::vector<double> cx_, cy_, wu_, wv_;  // centres and weights, one entry per centre
  double bu_ = 0.0, bv_ = 0.0;             // bias
  double inv2s2_ = 0.5;                    // 1 / (2 sigma^2)
  double reference_theta_ = 0.0;
  double x_min_ = std::numeric_limits<double>::infinity(), x_max_ = -x_min_;  // centres' box
  double y_min_ = x_min_, y_max_ = -x_min_;
  CameraInfo camera_;
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Identity();
};

// The pinhole turn of heading_warp.h for a point given in normalised coordinates, without
// exceptions: a' and b' for a turn with cosine c and sine s; false behind the camera.
inline bool turnNormalised(double a, double b, double c, double s, double* a2, double* b2) {
  const double den = c - a * s;
  if (!(den > 1e-3)) return false;
  *a2 = (a * c + s) / den;
  *b2 = b / den;
  return true;
}

}  // namespace tether::landmarks
