#pragma once
// The mapping half of an experiment: a two-robot mapping session (tether-session, run as a
// subprocess with a high simulation speed) and the learning stage on its captures (the
// landmarks library called directly) -> the landmark map, the training set (for the retrieval
// baseline) and the mapped area (for drawing test positions). A camera with lens errors is
// calibrated first, as a user would, and the map learned from undistorted images. An existing
// session directory and map file can be reused instead.
//
// A session that ends early (e.g. stalled) but captured images is still used: the map then
// covers what was captured, test positions are drawn in that area, and the warning says so.
//
// Single-heading sessions capture in the direction of travel, which alternates lane by lane
// (0, pi, ...), and index every capture as heading 0; such images are regrouped here by the
// nearest of the four world headings so that each learned group has one viewing direction.

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/camera_calibration.h"
#include "experiments/experiment_spec.h"
#include "landmarks/landmark_map.h"
#include "learning/training_set.h"
#include "sim/world.h"

namespace tether::experiments {

struct MappingOptions {
  std::string session_dir;        // where the session is (or is to be) recorded
  std::string map_file;           // where the map is (or is to be) written
  bool reuse_session = false;     // session_dir holds a finished session: do not map again
  bool reuse_map = false;         // map_file exists: do not learn again
  std::string bin_dir;            // where tether-session is (empty: this program's directory)
  int min_group_images = 15;      // heading groups with fewer images are not learned
  double stall_timeout_s = 30.0;  // passed to tether-session
  std::string learn_params_file;  // YAML learning parameters (learning/README.md); empty: defaults
};

struct MappedEnvironment {
  sim::World world;
  learning::TrainingSet training;
  landmarks::LandmarkMap map;
  std::vector<Eigen::Vector2d> training_positions;
  nlohmann::json session_summary;  // the session's summary.json (null if absent)
  nlohmann::json learning;         // learning summary (counts per heading), null if reused
  std::vector<std::string> warnings;
  double seconds_session = 0.0, seconds_learning = 0.0;
  // The explorer camera's calibration the map was learned with (tether-calibrate-camera on
  // simulated chessboard images); empty: none (a perfect lens, or a map reused).
  std::string calibration_file;
};

using MappingLog = std::function<void(const std::string&)>;

// The directory of the running executable (/proc/self/exe), "." if unknown.
std::string executableDir();

// Runs (or reuses) the session and learns (or loads) the map. Throws std::runtime_error when
// the session fails without captures, or learning yields no landmarks.
MappedEnvironment prepareMap(const ExperimentSpec& spec, const MappingOptions& options,
                             const MappingLog& log = {});

// The explorer camera calibrated as a user calibrates it: chessboard images taken through the
// camera (bin/tether-sim --chessboard-images into dir/images) and bin/tether-calibrate-camera on
// them (dir/camera.yaml, reused when it exists). Nothing when `world`'s explorer camera has a
// perfect lens (the ideal profile, or those sources switched off). Throws std::runtime_error
// when a program fails.
std::optional<common::CameraCalibration> calibrateExplorerCamera(
    const ExperimentSpec& spec, const sim::World& world, const std::string& world_name,
    const std::string& bin, const std::filesystem::path& dir, const MappingLog& say = {});

// Regroups a single-heading training set (every heading_id equal) by world heading; returns
// true if it did.
bool regroupSingleHeading(learning::TrainingSet& set);

}  // namespace tether::experiments
