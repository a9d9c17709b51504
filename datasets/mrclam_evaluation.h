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
// given; odometry noise likewise (estimateOdometryNoise, datasets/mrclam_noise.h). The report
// and the plot: datasets/mrclam_report.h.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "datasets/mrclam_dataset.h"
#include "datasets/mrclam_noise.h"
#include "fusion/gated_update.h"
#include "fusion/odometry_noise.h"

namespace tether::datasets {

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

}  // namespace tether::datasets
