#pragma once
// Localisation experiments on an MRCLAM dataset (issue 10), every estimate against the
// motion-capture ground truth:
//   (a) odometry only;
//   (b) the virtual tether on real data: one robot's ground truth is the known base; each other
//       robot is estimated from its odometry and the range-bearing observations between it and
//       the base, both directions (PoseEkf::updateTarget / updateSeenBy), for each choice of base;
//   (c) single robot with the known landmark map (PoseEkf::updateTarget on landmarks);
//   (d) cooperative: all robots in one MultiRobotEkf (3N state) with landmark and inter-robot
//       observations.
// Every estimate starts from the ground-truth pose at the common start time (the latest first
// odometry time over the robots), as is usual with this dataset: odometry carries no absolute
// information. Measurement noise is estimated from the data (estimateMeasurementNoise) unless
// given; odometry noise likewise (estimateOdometryNoise).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "datasets/mrclam_dataset.h"
#include "fusion/gated_update.h"
#include "fusion/odometry_noise.h"

namespace tether::datasets {

// Range-bearing noise of the dataset's camera, from residuals against ground truth.
// sigma_range(r) = range_sigma_m + range_sigma_per_m * r (the range comes from the apparent size
// of a barcode, so its error grows with the distance); sigma_bearing is constant. Both are
// multiplied by their correlation inflation sqrt((1 + rho) / (1 - rho)), rho the correlation of
// consecutive residuals of the same observer-subject pair: a filter that treats correlated
// errors as independent would otherwise count the same error many times.
struct MeasurementNoise {
  double range_sigma_m = 0.05;
  double range_sigma_per_m = 0.03;
  double bearing_sigma_rad = 0.02;
  double range_inflation = 1.0;
  double bearing_inflation = 1.0;
  double range_bias_m = 0.0;       // median residual (reported, not corrected)
  double bearing_bias_rad = 0.0;   // median residual (reported, not corrected)
  double range_correlation = 0.0;  // rho of consecutive residuals (same pair, < 1 s apart)
  double bearing_correlation = 0.0;
  int64_t samples = 0;  // residuals used

  // The observation covariance used by the filters for a measurement at this range.
  Eigen::Matrix2d covariance(double range) const;
};

// Robust estimates from every measurement whose observer and subject have ground truth at its
// time: per 1 m range bin, the standard deviation of the residuals within 3 MAD-sigmas of the
// median (the far tail is misdetections, which the gate rejects; a plain standard deviation
// would be dominated by them); a weighted line through the range bins; the bearing likewise
// over all bins; the lag-one correlations of the clipped residuals.
MeasurementNoise estimateMeasurementNoise(const MrclamDataset& ds);

// Odometry noise coefficients fitted to the ground truth: over windows of `window_s`, the error
// of the dead-reckoned increment against the true increment (robot frame), squared, regressed
// (least squares, non-negative) on the distance and the angle of the window. `inflation`
// multiplies the fit (unmodelled correlation, e.g. a wheel slipping for seconds).
fusion::OdometryNoise estimateOdometryNoise(const MrclamDataset& ds, double window_s = 1.0,
                                            double inflation = 2.0);

struct MrclamEvalParams {
  std::optional<MeasurementNoise> measurement;    // nullopt: estimated from the data
  std::optional<fusion::OdometryNoise> odometry;  // nullopt: estimated from the data
  double gate_probability = 0.999;
  double initial_sigma_xy_m = 0.01;  // the initial (ground-truth) pose: Vicon accuracy
  double initial_sigma_theta_rad = 0.01;
  double known_sigma_xy_m = 0.01;  // the base's ground-truth pose in (b)
  double known_sigma_theta_rad = 0.01;
  double eval_period_s = 0.1;  // errors sampled every eval_period_s
  int plot_robot = 0;          // robot index whose trajectories are kept
};

struct MethodErrors {
  double position_rmse_m = 0.0;
  double heading_rmse_rad = 0.0;
  double mean_nees = 0.0;       // pose NEES (3 dof), mean over the samples; 0 for odometry
  double nees_within_95 = 0.0;  // fraction of samples with NEES <= chi2(3, 0.95)
  int64_t samples = 0;
  fusion::GateCounts counts;  // observations of this robot's filter
};

struct RobotResult {
  std::string name;
  MethodErrors odometry;
  std::vector<std::optional<MethodErrors>> tether_by_base;  // per base robot; nullopt for itself
  MethodErrors tether_mean;  // mean over base choices (RMSEs, NEES and counts averaged / summed)
  MethodErrors landmark;
  MethodErrors cooperative;
};

struct TrajectorySample {
  double t;  // s since the start time
  common::Pose2 truth, odometry, tether, landmark, cooperative;
};

struct MrclamEvalResult {
  std::vector<RobotResult> robots;
  MeasurementNoise measurement;
  fusion::OdometryNoise odometry;
  int64_t start_utime = 0;
  double duration_s = 0.0;
  int64_t misreads = 0;
  int plot_robot = 0;
  int plot_tether_base = 0;  // the base used for the tether trajectory of the plot robot
  std::vector<TrajectorySample> trajectory;
};

MrclamEvalResult evaluateMrclam(const MrclamDataset& ds, const MrclamEvalParams& params = {});

// A markdown report: noise estimates, the per-robot table and the tether matrix.
std::string markdownReport(const MrclamEvalResult& r);

// Writes the plot robot's trajectories as a data file and a PNG via gnuplot (a subprocess);
// returns the PNG path. Throws if gnuplot fails.
std::string plotTrajectories(const MrclamEvalResult& r, const std::string& out_dir);

}  // namespace tether::datasets
