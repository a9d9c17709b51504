#pragma once
// The structure-based peer (features/, issue 28) in the experiments: its map built from the
// same training captures as tether's landmark map (timed, saved beside it), each test view
// localized by it too, and its figures beside tether's: accepted and rejected views, mean
// error against the tracker and the truth, time per image, map build time and size.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/experiment_positions.h"
#include "experiments/experiment_threshold_sweep.h"
#include "features/feature_localizer.h"
#include "learning/training_set.h"

namespace tether::experiments {

struct PeerMap {
  features::FeatureMap map;
  double build_s = 0.0;  // detection, matching, triangulation (the captures are loaded already)
  double map_mb = 0.0;   // the saved file
  std::string file;
};

// Builds the peer's map from `training` (camera: the images' pinhole) and saves it to `file`.
PeerMap buildPeerMap(const learning::TrainingSet& training, const landmarks::CameraInfo& camera,
                     const std::string& file);

// The peer's one-view figures over the trials that have a peer fix, with its map's cost and
// tether's beside them (`tether_map_mb`, `tether_learning_s`): the keys features_* and
// landmarks_map_mb / learning_s.
nlohmann::json peerMetrics(const std::vector<PositionTrial>& trials, const PeerMap& peer,
                           double tether_map_mb, double tether_learning_s);

// A markdown table of the peer's inlier threshold swept (sweepPeerInliers): rejected and the
// accepted views' mean error by threshold, its operating point marked.
std::string peerSweepMarkdown(const std::vector<ThresholdPoint>& sweep, int min_inliers);

// A markdown table: tether and the peer side by side.
std::string peerMarkdown(const nlohmann::json& metrics, const nlohmann::json& peer_metrics);

}  // namespace tether::experiments
