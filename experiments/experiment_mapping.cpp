#include "experiments/experiment_mapping.h"

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/camera_calibration.h"
#include "common/shell_quote.h"
#include "landmarks/map_file.h"
#include "learning/learn_params_reader.h"
#include "learning/learning_report.h"
#include "learning/map_learner.h"
#include "sim/scene_variants.h"

namespace tether::experiments {

namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

landmarks::CameraInfo cameraOf(const sim::CameraModel& m) {
  // The simulator's camera is a centred pinhole with square pixels.
  return landmarks::CameraInfo::fromHfov(m.width, m.height, m.hfov);
}

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error("'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

}  // namespace

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

bool regroupSingleHeading(learning::TrainingSet& set) {
  std::set<int> ids;
  for (const auto& im : set.images) ids.insert(im.heading_id);
  if (ids.size() != 1) return false;
  for (auto& im : set.images) im.heading_id = -1;
  return true;
}

// " --sensor-off a,b" for the session's command line ("" when none is off).
static std::string sensorsOffArg(const ExperimentSpec& spec) {
  std::string list;
  for (const auto& s : spec.sensors_off) list += (list.empty() ? "" : ",") + s;
  return list.empty() ? "" : " --sensor-off " + common::shellQuote(list);
}

std::optional<common::CameraCalibration> calibrateExplorerCamera(
    const ExperimentSpec& spec, const sim::World& world, const std::string& world_name,
    const std::string& bin, const fs::path& dir, const MappingLog& say) {
  const sim::CameraErrors& e = world.explorer_camera.errors;
  if (!e.distortion.any() && e.principal_offset_px.isZero()) return std::nullopt;
  const fs::path file = dir / "camera.yaml";
  if (!fs::exists(file)) {
    fs::create_directories(dir);
    std::ostringstream cmd;
    cmd << common::shellQuote(bin + "/tether-sim") << " --world " << common::shellQuote(world_name)
        << " --profile " << sim::sensorProfileName(spec.profile) << sensorsOffArg(spec)
        << " --seed " << spec.seed << " --chessboard-images "
        << common::shellQuote((dir / "images").string()) << " 1>&2 && "
        << common::shellQuote(bin + "/tether-calibrate-camera") << " "
        << common::shellQuote((dir / "images").string()) << " --quiet --out "
        << common::shellQuote(file.string()) << " 1>&2";
    if (say) say("calibrating the explorer camera: " + cmd.str());
    if (std::system(cmd.str().c_str()) != 0)
      throw std::runtime_error("calibrating the explorer camera failed: " + cmd.str());
  }
  return common::loadCalibration(file.string());
}

namespace {

// Records the mapping session with tether-session into options.session_dir.
void runMappingSession(const ExperimentSpec& spec, const MappingOptions& options,
                       const std::string& bin, const MappingLog& say, MappedEnvironment* env) {
  std::ostringstream cmd;
  cmd << common::shellQuote(bin + "/tether-session") << " --world "
      << common::shellQuote(spec.world) << " --spacing " << spec.spacing << " --headings "
      << spec.headings << " --speed " << spec.session_speed << " --seed " << spec.seed
      << " --profile " << sim::sensorProfileName(spec.profile) << sensorsOffArg(spec)
      << " --stall-timeout " << options.stall_timeout_s << " --out "
      << common::shellQuote(options.session_dir) << " 1>&2";
  say("mapping session: " + cmd.str());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.str().c_str());
  env->seconds_session = secondsSince(t0);
  if (status != 0) {
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    env->warnings.push_back("the mapping session exited with status " + std::to_string(rc));
  }
}

// A warning when the session's summary says it stopped before its plan was done.
void warnIfStoppedEarly(MappedEnvironment* env) {
  if (env->session_summary.is_null()) return;
  const auto& s = env->session_summary;
  const std::string why = s.value("stopped_because", std::string());
  if (why.empty() || why == "plan done") return;
  std::ostringstream w;
  w << "the mapping session stopped early (" << why << ")";
  if (s.contains("waypoints")) {
    w << " after " << s["waypoints"].value("done", 0) << " of " << s["waypoints"].value("total", 0)
      << " waypoints";
  }
  w << ": the map covers only what was captured";
  env->warnings.push_back(w.str());
}

// The world the session mapped: its file when the summary names one that exists (a world
// given by path), else its name among the shipped worlds.
std::string mappedWorldName(const ExperimentSpec& spec, const nlohmann::json& summary) {
  if (!summary.is_object()) return spec.world;
  const std::string file = summary.value("world_file", std::string());
  return !file.empty() && fs::exists(file) ? file : summary.value("world", spec.world);
}

// The session's captures as the training set (with the simulated camera when the captures do
// not give intrinsics) and their positions.
void loadTraining(const fs::path& dir, const MappingLog& say, MappedEnvironment* env) {
  if (!fs::exists(dir / "captures" / "index.csv")) {
    throw std::runtime_error("the mapping session '" + dir.string() + "' has no captures");
  }
  say("loading the training images of " + dir.string());
  env->training = learning::loadSessionDir(dir.string());
  if (env->training.images.empty()) {
    throw std::runtime_error("the mapping session '" + dir.string() + "' has no captures");
  }
  if (!env->training.camera.valid()) env->training.camera = cameraOf(env->world.explorer_camera);
  if (regroupSingleHeading(env->training)) {
    say("single-heading session: captures grouped by the nearest world heading");
  }
  for (const auto& im : env->training.images)
    env->training_positions.push_back(im.pose.translation());
}

// The heading groups with enough images to learn.
std::vector<learning::HeadingGroup> groupsToLearn(const learning::TrainingSet& training,
                                                  int min_group_images, const MappingLog& say) {
  std::vector<learning::HeadingGroup> groups;
  for (auto& g : learning::groupByHeading(training.images, 4)) {
    if (static_cast<int>(g.members.size()) >= min_group_images) {
      groups.push_back(std::move(g));
    } else {
      say("heading group " + std::to_string(g.heading_id) + " has only " +
          std::to_string(g.members.size()) + " images: not learned");
    }
  }
  if (groups.empty()) throw std::runtime_error("no heading group has enough training images");
  return groups;
}

// Learns the map from the training set as tether-learn --calibration does (undistorted
// images), writes it and its learning report to options.map_file.
void learnAndSaveMap(const ExperimentSpec& spec, const MappingOptions& options,
                     const std::string& world_name, const std::string& bin, const MappingLog& say,
                     MappedEnvironment* env) {
  const std::vector<learning::HeadingGroup> groups =
      groupsToLearn(env->training, options.min_group_images, say);
  // The training set keeps the camera's own images for the retrieval baseline.
  learning::TrainingSet learned_set = env->training;
  const fs::path map_file(options.map_file);
  const auto calibration = calibrateExplorerCamera(spec, env->world, world_name, bin,
                                                   map_file.parent_path() / "calibration", say);
  if (calibration) {
    learning::undistortTrainingSet(learned_set, *calibration);
    env->calibration_file = (map_file.parent_path() / "calibration" / "camera.yaml").string();
    say("training images undistorted with " + env->calibration_file);
  }
  learning::LearnParams params;
  if (!options.learn_params_file.empty()) {
    params = learning::readLearnParams(options.learn_params_file);
  }
  params.seed = spec.seed;
  say("learning the map from " + std::to_string(env->training.images.size()) + " images in " +
      std::to_string(groups.size()) + " heading group(s)");
  const auto t0 = std::chrono::steady_clock::now();
  std::string last_stage;
  const learning::LearnResult res = learning::learnMap(
      learned_set, groups, learned_set.camera, params,
      [&](const std::string& stage, size_t done, size_t total) {
        if (stage != last_stage || done == total) {
          say("  learning: " + stage + " " + std::to_string(done) + "/" + std::to_string(total));
          last_stage = stage;
        }
      });
  env->seconds_learning = secondsSince(t0);
  if (res.map.landmarkCount() == 0) throw std::runtime_error("learning kept no landmark");
  if (!map_file.parent_path().empty()) fs::create_directories(map_file.parent_path());
  landmarks::saveMap(res.map, map_file.string());
  const fs::path report = map_file.parent_path() / (map_file.stem().string() + ".report");
  const auto files =
      learning::writeLearningReport(res, learned_set, report.string(), map_file.string());
  for (const auto& w : files.warnings) say("learning report: " + w);
  env->learning = learning::learningSummary(res);
  env->map = res.map;
  say("map: " + std::to_string(env->map.landmarkCount()) + " landmarks in " +
      std::to_string(env->map.headings.size()) + " heading group(s), learned in " +
      std::to_string(env->seconds_learning) + " s -> " + map_file.string());
}

}  // namespace

MappedEnvironment prepareMap(const ExperimentSpec& spec, const MappingOptions& options,
                             const MappingLog& log) {
  const MappingLog say = [&](const std::string& s) {
    if (log) log(s);
  };
  MappedEnvironment env;
  const fs::path dir(options.session_dir);
  const std::string bin = options.bin_dir.empty() ? executableDir() : options.bin_dir;
  if (!options.reuse_session) runMappingSession(spec, options, bin, say, &env);
  env.session_summary = readJson(dir / "summary.json");
  warnIfStoppedEarly(&env);
  const std::string world_name = mappedWorldName(spec, env.session_summary);
  env.world = sim::loadWorld(world_name);
  sim::applySensorProfile(env.world, spec.profile);  // the test views' and the walk's sensors
  sim::switchOffErrorSources(env.world, spec.sensors_off);
  sim::applyScene(env.world, spec.scene);  // the mapping session saw the mapped scene
  loadTraining(dir, say, &env);
  if (options.reuse_map) {
    say("loading the map " + options.map_file);
    env.map = landmarks::loadMap(options.map_file);
    return env;
  }
  learnAndSaveMap(spec, options, world_name, bin, say, &env);
  return env;
}

}  // namespace tether::experiments
