#pragma once
// Gaussian-process regression of a scalar field over the floor from readings at uncertain
// positions. Squared-exponential kernel on a constant mean (the readings' mean); the
// hyper-parameters (length scale, signal sigma) maximise the log marginal likelihood over a
// grid. Input noise is taken into account as in McHutchon and Rasmussen's NIGP: a reading at a
// position of covariance S counts as one of noise variance sigma^2 + g' S g, g the gradient of
// a first fit's mean there; then the hyper-parameters are chosen again.

#include <Eigen/Core>
#include <vector>

namespace tether::property {

// One measurement of the field: its value, the sensor's noise and where it was taken.
struct FieldSample {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();      // m, world frame
  Eigen::Matrix2d position_cov = Eigen::Matrix2d::Zero();  // m^2
  double value = 0.0;                                      // field units
  double sigma = 0.0;                                      // field units, sensor noise
};

struct GpHyper {
  double length_scale = 0.5;  // m
  double signal_sigma = 1.0;  // field units
};

struct GpOptions {
  // Candidate length scales (m); signal sigmas are these multiples of the readings' spread.
  std::vector<double> length_scales{0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6,
                                    0.7, 0.85,  1.0,  1.2, 1.4,  1.7, 2.0,  2.5, 3.0};
  std::vector<double> signal_factors{0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0};
  bool input_noise = true;  // inflate each reading's noise by its position uncertainty
  double min_noise = 1e-3;  // field units: floor of every reading's noise (conditioning)
};

struct GpPrediction {
  double mean = 0.0;
  double sd = 0.0;  // of the field itself (no sensor noise)
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
};

class GpField {
 public:
  // Throws std::invalid_argument with fewer than 3 samples.
  static GpField fit(const std::vector<FieldSample>& samples, const GpOptions& options = {});
  // With given hyper-parameters (no search).
  static GpField fitWith(const std::vector<FieldSample>& samples, const GpHyper& hyper,
                         const GpOptions& options = {});

  GpPrediction predict(const Eigen::Vector2d& p) const;
  const GpHyper& hyper() const { return hyper_; }
  double logMarginalLikelihood() const { return log_ml_; }
  double meanValue() const { return mean_; }
  // Each sample's noise variance as used (sensor plus position term).
  const Eigen::VectorXd& noiseVariance() const { return noise_; }

 private:
  void solve();
  double kernel(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  Eigen::MatrixXd x_;  // 2 x n
  Eigen::VectorXd y_, noise_, alpha_;
  Eigen::MatrixXd chol_l_;  // lower Cholesky factor of K + diag(noise)
  GpHyper hyper_;
  double mean_ = 0.0, log_ml_ = 0.0;
};

}  // namespace tether::property
