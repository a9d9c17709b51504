#pragma once
// The experiments' tables: results.md (markdown, our numbers beside the paper's) and the
// headline metrics (the keys tether-bench reports). Errors are given against the tracker's
// estimate, as the paper does, and against the truth.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/experiment_positions.h"
#include "experiments/experiment_spec.h"
#include "experiments/experiment_threshold_sweep.h"
#include "experiments/experiment_walk.h"

namespace tether::experiments {

// What the table says about how the map was made (session, learning, map size, warnings).
struct ReportContext {
  std::string world;
  std::string session_dir, map_file;
  int training_images = 0;
  int landmarks = 0;
  std::string calibration;  // the lens the map's images were undistorted with ("": none)
  std::vector<std::pair<double, int>> landmarks_by_heading;  // reference theta (rad), count
  std::string session_stopped;  // summary.json's stopped_because ("" if unknown)
  std::vector<std::string> warnings;
  std::vector<std::string> figures;  // file names, relative to the results directory
  double median_ms_per_image = 0.0;  // one-view localization, wall time
};

// exp1 / exp2.
// `sweep`: the acceptance threshold's trade-off (may be empty); `threshold` the one applied.
std::string positionsMarkdown(const ExperimentSpec& spec, const ReportContext& ctx,
                              const PositionSummary& s,
                              const std::vector<ThresholdPoint>& sweep = {},
                              double threshold = 0.0);
std::string walkMarkdown(const ExperimentSpec& spec, const ReportContext& ctx,
                         const WalkResult& walk, const WalkEnd& end);

// Headline numbers. exp1: mean_cm; exp2: mean_cm, mean_x_cm, mean_y_cm, min_cm, max_cm,
// rejected, four_view_mean_cm, nn_retrieval_mean_cm, odometry_mean_cm (all against the tracker's
// estimate) and the same against the truth under "truth"; walk: vision_end_cm, odometry_end_cm,
// fused_end_cm, nn_retrieval_end_cm (against the tracker) and "truth"; with the peer
// (peer.stops > 0) the same as features_vision_end_cm, features_fused_end_cm; both tallies.
nlohmann::json positionsMetrics(const ExperimentSpec& spec, const PositionSummary& s);
nlohmann::json walkMetrics(const WalkEnd& end, const WalkTally& tether, const WalkTally& peer);

}  // namespace tether::experiments
