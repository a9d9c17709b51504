#pragma once
// The acceptance threshold's trade-off (paper §1.5: "the pose likelihood ... allowing for the
// rejection of outlier pose estimates on the basis of a user-defined threshold"): for a range of
// thresholds on the log-likelihood ratio, how many one-view estimates would be rejected and how
// large the error of the accepted ones would be. It shows where the paper's operating point
// (4 of 93 rejected at 17 cm) lies against ours, and what a different threshold would buy.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/experiment_positions.h"
#include "experiments/experiment_stats.h"

namespace tether::experiments {

struct ThresholdPoint {
  double threshold = 0.0;  // on LocalizationResult::log_likelihood_ratio (the peer: inliers)
  int rejected = 0;        // of every position's view 0
  ErrorStats vs_tracker;   // accepted view-0 estimates, against the tracker's estimate
};

// View 0 of every trial accepted iff it passes the localizer's other tests and its ratio is at
// least the threshold (LocalizationResult::passes_except_ratio).
std::vector<ThresholdPoint> sweepRatioThreshold(const std::vector<PositionTrial>& trials,
                                                const std::vector<double>& thresholds);

// The structure-based peer's threshold, swept the same way: its view 0 accepted iff it has at
// least `threshold` inliers of rms at most max_rms_px (FeatureFix::inliers, rms_px).
std::vector<ThresholdPoint> sweepPeerInliers(const std::vector<PositionTrial>& trials,
                                             const std::vector<double>& min_inliers,
                                             double max_rms_px);

nlohmann::json toJson(const std::vector<ThresholdPoint>& sweep);

// Mean error against rejected count, one point per threshold, with the paper's operating point
// (paper_rejected < 0: none). False with *error set if gnuplot fails.
bool plotThresholdSweep(const std::vector<ThresholdPoint>& sweep, int paper_rejected,
                        double paper_mean_cm, const std::string& png, std::string* error);

}  // namespace tether::experiments
