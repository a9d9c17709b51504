#pragma once
// The posterior over the robot pose x = (x, y, theta) given landmark matches (paper eq. 1.2-1.3)
// made robust to wrong matches. Each match i of landmark model f_i seen at z_i contributes
//   p(z_i | x) = (1 - eps) v_i(x) N(z_i; f_i(x), S_i) + eps / A_i,   S_i = C_i + s^2 I,
// a mixture of the paper's Gaussian (k = the Gaussian's normalization) with a uniform density
// over where the match was searched for (A_i: the image, or the window of a guided search): a
// wrong match costs at most log(eps) instead of an unbounded quadratic. v_i is the landmark's
// visibility: 1 within r of a training pose that saw it, exp(-(d - r)^2 / 2 r^2) beyond, since
// far from its support the model only returns its mean.
// The matches of several images taken at one position (views with known heading offsets, each
// evaluated at theta + offset) multiply, as does an optional Gaussian prior. A robot on an
// uneven floor tilts and rolls its camera by about a degree from image to image: the tilt moves
// every feature of the image up or down alike (a shift b), the roll turns the image about the
// principal point (an angle rho). Each image's (b, rho) is a nuisance with a Gaussian prior
// (ViewAttitudePrior), set to its most probable value at every x.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "landmarks/landmark_predictor.h"

namespace tether::localization {

struct PosePrior {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();         // x, y (m), theta (rad)
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // inverse covariance
};

// The prior of each image's attitude nuisance; a sigma of 0 holds that part at 0.
struct ViewAttitudePrior {
  double tilt_sigma_px = 0.0;   // b: the common vertical shift, px
  double roll_sigma_rad = 0.0;  // rho: the turn of the image about (cx, cy)
  double cx = 0.0, cy = 0.0;    // the principal point, px
};

// One image's attitude nuisance at a pose: the image shift of a feature predicted at uv is
// (-rho (v - cy), b + rho (u - cx)).
struct ViewAttitude {
  double heading_offset = 0.0;
  double shift_px = 0.0;  // b
  double roll_rad = 0.0;  // rho
  Eigen::Vector2d shiftAt(const Eigen::Vector2d& uv, const ViewAttitudePrior& p) const {
    return {-roll_rad * (uv.y() - p.cy), shift_px + roll_rad * (uv.x() - p.cx)};
  }
};

struct PoseObservation {
  const landmarks::LandmarkPredictor* model = nullptr;  // not owned
  Eigen::Vector2d z = Eigen::Vector2d::Zero();          // px
  double heading_offset = 0.0;                          // rad: the view's heading is theta + offset
  // Where the match was searched for (px^2); 0: the whole image. A match found by searching a
  // small window around a prediction is, if wrong, spread over that window, not the image:
  // the outlier term and the ratio against "outlier" use this area.
  double search_area_px2 = 0.0;
};

struct PosteriorSummary {
  double log_likelihood = 0.0;        // sum_i log p(z_i | x), densities in px^-2
  double log_likelihood_ratio = 0.0;  // against every match being an outlier (sum log(A_i p_i))
  double log_prior = 0.0;
  int inliers = 0;                     // responsibility of the Gaussian term > 0.5
  std::vector<double> responsibility;  // per observation
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // Gauss-Newton, incl. the prior
};

class PosePosterior {
 public:
  PosePosterior(std::vector<PoseObservation> observations, double outlier_fraction,
                double image_area_px2, double min_sigma_px, double support_radius_m,
                std::optional<PosePrior> prior = std::nullopt, ViewAttitudePrior attitude = {});

  // log p(x | Z) up to a constant, with every S_i widened by extra_sigma_px (for a coarse to
  // fine optimisation); grad = d/dx if given.
  double logPosterior(const Eigen::Vector3d& x, Eigen::Vector3d* grad = nullptr,
                      double extra_sigma_px = 0.0) const;
  PosteriorSummary summarize(const Eigen::Vector3d& x) const;
  // Each image's most probable attitude at x (one per distinct heading offset).
  std::vector<ViewAttitude> attitudes(const Eigen::Vector3d& x) const;
  const ViewAttitudePrior& attitudePrior() const { return attitude_; }

  const std::vector<PoseObservation>& observations() const { return obs_; }
  const std::optional<PosePrior>& prior() const { return prior_; }
  double outlierDensity() const { return eps_ / area_; }

 private:
  double areaOf(const PoseObservation& o) const {
    return o.search_area_px2 > 0.0 ? o.search_area_px2 : area_;
  }
  struct Prediction {
    bool ok = false;  // false: the model does not predict at this pose
    Eigen::Vector2d f, dgrad;
    Eigen::Matrix<double, 2, 3> J;
    double d = 0.0;  // m from the landmark's support
    Eigen::Matrix2d Si;
    double log_det = 0.0;
  };
  bool predict(const PoseObservation& o, const Eigen::Vector3d& x, double var_extra,
               Prediction* p) const;
  // One term: log p_i with the feature shifted by `shift` in the image, its gradient, and the
  // Gaussian's responsibility and J^T S^-1 J.
  double term(const PoseObservation& o, const Prediction& p, const Eigen::Vector2d& shift,
              Eigen::Vector3d* grad, double* resp, Eigen::Matrix3d* info) const;
  // Each image's attitude and each observation's shift from it, and the attitudes' log prior.
  std::vector<ViewAttitude> solveAttitudes(const std::vector<Prediction>& pr,
                                           std::vector<Eigen::Vector2d>* shift,
                                           double* log_prior) const;
  // One image's attitude from its observations (two rounds of expectation-maximization).
  ViewAttitude solveAttitude(const std::vector<Prediction>& pr,
                             const std::vector<size_t>& view) const;
  std::vector<Prediction> predictAll(const Eigen::Vector3d& x, double var_extra) const;

  std::vector<PoseObservation> obs_;
  double eps_, area_, min_var_, support_;
  std::optional<PosePrior> prior_;
  ViewAttitudePrior attitude_;
};

}  // namespace tether::localization
